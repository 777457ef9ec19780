"""Faithful pictures from real images (issue 10): images nobody here drew, each bent once at a joint of its own
skeleton, written as PNG and read back.

Oracles, all independent of the renderer: shapely's exact distance to the moved part's old place and new place
and the analytic distance to the joint disk (every changed pixel within 2 px + 1e-6 of one of them); scipy's
``map_coordinates`` sampling the source turned analytically; edge profiles across the outline, measured on the
source around the part's old place and on the output around its new place; Pillow reading the written file.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from PIL import Image, ImageDraw, ImageFont
from scipy import ndimage
from skimage import data

from medialedit.core.deform import pick
from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.output import export_png
from medialedit.core.raster import MaskOptions, figure_mask, read_image
from medialedit.core.shape import disk

ROOT = Path(__file__).resolve().parent.parent
FONTS = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf",
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Bold.ttf",
]
#: Every changed pixel's centre lies within this of the moved part's old place, its new place or the joint disk
#: (the changed region is exactly those grown by 2 px; 1e-6 for rounding).
REGION_SLACK = 2.0 + 1e-6
ANGLE = 25.0


def _font_path() -> str | None:
    return next((f for f in FONTS if Path(f).is_file()), None)


def _glyphs(path: Path) -> None:
    """Antialiased dark glyphs over a light diagonal gradient, grey (L)."""
    font = ImageFont.truetype(_font_path(), 150)
    h, w = 220, 420
    yy, xx = np.mgrid[0:h, 0:w]
    grad = (205 + 50 * (xx + yy) / (w + h)).astype(np.uint8)
    img = Image.fromarray(grad)
    ImageDraw.Draw(img).text((20, 20), "Kx", fill=25, font=font)
    img.save(path)


def _make(name: str, folder: Path) -> Path:
    path = folder / f"{name}.png"
    if name == "lizard":
        return ROOT / "examples" / "lizard.png"
    if name == "glyphs":
        if _font_path() is None:
            pytest.skip("no system font (fonts-dejavu-core) to draw glyphs with")
        _glyphs(path)
        return path
    Image.fromarray(getattr(data, name)()).save(path)
    return path


def _largest_object(path: Path) -> tuple[float, float]:
    """A pixel of the mask's largest component (the object to edit in a photo's clutter)."""
    mask = figure_mask(read_image(path))
    labels, n = ndimage.label(mask, structure=np.ones((3, 3), bool))
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0
    rows, cols = np.nonzero(labels == int(np.argmax(sizes)))
    k = len(rows) // 2
    return float(cols[k]), float(rows[k])


def _bend_once(doc: EditDocument) -> Rotation:
    """Bend the document once at a joint of its own skeleton: the first skeleton sample (widest circles first,
    every side offered by :func:`~medialedit.core.deform.pick`) whose cut turns 3 to 35 % of the figure, with an
    inside away from its outline and the joint (:func:`_limb`)."""
    sk = doc.skeleton
    area = doc.figure.area
    points = sk.points[np.argsort(-sk.points[:, 2])]
    for x, y, r in points[:: max(1, len(points) // 300)][:300]:
        if r < 4:
            break
        sel = pick(sk, (float(x), float(y)))
        for i in range(len(sel.sides)):
            side = sel.with_side(i)
            cut = side.cut
            if cut is not None and 0.03 * area <= cut.moving.area <= 0.35 * area and _limb(cut).area > 30:
                tx, ty = side.targets[i]
                rotation = Rotation(float(x), float(y), float(tx), float(ty), ANGLE)
                assert doc.apply(rotation)
                return rotation
    raise AssertionError("no joint to bend")


def _limb(cut) -> shapely.Geometry:
    """The part of the cut's moving piece 3 px inside its outline and 3 px beyond the joint disk."""
    return cut.moving.buffer(-3.0).difference(disk(cut.centre, cut.radius + 3))


def _screen_rotate(xy: np.ndarray, centre, angle_deg: float) -> np.ndarray:
    t = math.radians(angle_deg)
    dx, dy = xy[..., 0] - centre[0], xy[..., 1] - centre[1]
    return np.stack([centre[0] + dx * math.cos(t) + dy * math.sin(t), centre[1] - dx * math.sin(t) + dy * math.cos(t)],
                    axis=-1)


def _changed_far(out: np.ndarray, source: np.ndarray, parts, centre, radius: float) -> np.ndarray:
    """The distances beyond :data:`REGION_SLACK` of the changed pixels' centres from ``parts`` (polygons) and
    the closed disk (``centre``, ``radius``), by shapely's exact distance and the disk's analytic one: empty
    when every changed pixel lies in the changed region."""
    diff = out != source
    changed = diff if diff.ndim == 2 else diff.any(axis=-1)
    rows, cols = np.nonzero(changed)
    x, y = cols.astype(float), rows.astype(float)
    to_disk = np.maximum(0.0, np.hypot(x - centre[0], y - centre[1]) - radius)
    to_parts = shapely.distance(shapely.union_all(parts), shapely.points(x, y))
    d = np.minimum(to_disk, to_parts)
    return d[d > REGION_SLACK]


def _read(path: Path) -> tuple[np.ndarray, str]:
    with Image.open(path) as im:
        im.load()
        return np.asarray(im), im.mode


def _sample(img: np.ndarray, xy: np.ndarray) -> np.ndarray:
    """Bilinear samples of (H, W[, C]) at points (..., 2) (x, y): (..., C)."""
    a = img.astype(float).reshape(img.shape[0], img.shape[1], -1)
    coords = [xy[..., 1].ravel(), xy[..., 0].ravel()]
    out = [ndimage.map_coordinates(a[..., c], coords, order=1, mode="nearest") for c in range(a.shape[2])]
    return np.stack(out, axis=-1).reshape(*xy.shape[:-1], a.shape[2])


def _edge_widths(img: np.ndarray, ring: np.ndarray, centre, radius: float, turn: float, at) -> list[float]:
    """10-90 % rise widths (px) of profiles across ``ring``'s sides (every 4 px, away from the joint), taken in
    ``img`` along the sides turned by ``turn`` degrees about ``centre`` (``at`` maps ring points there)."""
    widths = []
    t = np.linspace(-3.0, 3.0, 25)
    for a, b in zip(ring[:-1], ring[1:], strict=True):
        seg = b - a
        length = float(np.hypot(*seg))
        if length < 4:
            continue
        normal = np.array([seg[1], -seg[0]]) / length
        for s in np.arange(2.0, length - 1.0, 4.0):
            p = a + seg * (s / length)
            if math.dist(p, centre) < radius + 5:
                continue
            q, n = at(p), _screen_rotate(normal[None], (0.0, 0.0), turn)[0]
            prof = _sample(img, q[None, :] + t[:, None] * n[None, :]).mean(axis=-1)
            lo, hi = prof[0], prof[-1]
            if abs(hi - lo) < 60 or not (min(lo, hi) - 8 <= prof.min() and prof.max() <= max(lo, hi) + 8):
                continue  # low contrast, or texture across the edge: not a clean edge profile
            f = (prof - lo) / (hi - lo)
            widths.append(float(np.count_nonzero((f > 0.1) & (f < 0.9)) * (t[1] - t[0])))
    return widths


CASES = ["astronaut", "coffee", "chelsea", "rocket", "coins", "camera", "glyphs", "lizard", "logo"]


@pytest.mark.parametrize("name", CASES)
def test_one_bend_is_faithful(name, tmp_path):
    path = _make(name, tmp_path)
    source, mode = _read(path)
    options = MaskOptions(pick=_largest_object(path), min_speck=20)
    doc = EditDocument.from_image(path, options)
    _bend_once(doc)
    out_path = export_png(doc, tmp_path / "out.png")
    out, out_mode = _read(out_path)
    # the output has the source's mode and size
    assert out_mode == mode and out.shape == source.shape and out.dtype == source.dtype
    cut, angle = doc.steps[0].cut, doc.steps[0].angle
    moved = shapely.affinity.rotate(cut.moving, -angle, origin=cut.centre)  # screen-CCW = negative in (x, y)
    h, w = source.shape[:2]
    ys, xs = np.mgrid[0:h, 0:w]
    # every pixel outside the changed region (old place, new place, joint disk, grown by 2 px) is the source's
    assert _changed_far(out, source, [cut.moving, moved], cut.centre, cut.radius).size == 0
    assert not np.array_equal(out, source)
    # inside, the moved part matches the source turned analytically
    deep = shapely.intersects_xy(moved.buffer(-3.0), xs.astype(float), ys.astype(float))
    deep &= np.hypot(xs - cut.centre[0], ys - cut.centre[1]) > cut.radius + 3
    pts = np.column_stack([xs[deep], ys[deep]]).astype(float)
    expected = _sample(source, _screen_rotate(pts, cut.centre, -angle))
    got = out[deep].reshape(len(pts), -1).astype(float)
    err = np.abs(got - expected)
    assert err.mean() <= 1.0 and np.quantile(err, 0.99) <= 6.0
    # the moved edge is as wide as the source's: the same profiles before and after the turn
    ring = np.asarray(cut.moving.exterior.coords)
    before = _edge_widths(source, ring, cut.centre, cut.radius, 0.0, lambda p: p)
    after = _edge_widths(out, ring, cut.centre, cut.radius, angle,
                         lambda p: _screen_rotate(p[None], cut.centre, angle)[0])
    if len(before) >= 5 and len(after) >= 5:  # bilinear resampling: measured -0.5 to +0.5 px (0.25 px steps)
        assert abs(np.median(after) - np.median(before)) <= 0.5


@pytest.mark.parametrize("name", ["lizard", "camera", "logo"])
def test_round_trips_and_zero_turns_give_the_source_exactly(name, tmp_path):
    path = _make(name, tmp_path)
    source, _ = _read(path)
    doc = EditDocument.from_image(path, MaskOptions(pick=_largest_object(path), min_speck=20))
    assert not doc.apply(Rotation(10, 10, 20, 20, 0.0)) and not doc.steps  # a 0-degree turn is no step
    assert np.array_equal(_read(export_png(doc, tmp_path / "none.png"))[0], source)
    rotation = _bend_once(doc)
    cut = doc.steps[0].cut
    tip = _screen_rotate(np.array([rotation.tx, rotation.ty]), cut.centre, ANGLE)
    assert not doc.apply(Rotation(rotation.x, rotation.y, tip[0], tip[1], 360.0))
    assert doc.apply(Rotation(rotation.x, rotation.y, float(tip[0]), float(tip[1]), -ANGLE))
    assert len(doc.steps) == 2 and doc.figure is doc.initial_figure
    assert np.array_equal(_read(export_png(doc, tmp_path / "back.png"))[0], source)


def test_two_objects_only_the_picked_one_moves(tmp_path):
    """Two antialiased colour bars; the right one is picked and bent: the left one and its surroundings stay
    identical, pixel for pixel."""
    h, w = 200, 400
    img = Image.new("RGB", (w * 4, h * 4), (230, 220, 200))
    draw = ImageDraw.Draw(img)
    draw.rectangle((30 * 4, 40 * 4, 150 * 4, 70 * 4), fill=(40, 90, 160))
    draw.rectangle((220 * 4, 40 * 4, 380 * 4, 70 * 4), fill=(160, 60, 40))
    img = img.resize((w, h), Image.Resampling.BOX)
    img.save(tmp_path / "two.png")
    source = np.asarray(img)
    doc = EditDocument.from_image(tmp_path / "two.png", MaskOptions(pick=(300, 55)))
    assert doc.objects.others == 1 and len(getattr(doc.figure, "geoms", [doc.figure])) == 1
    doc.apply(Rotation(260, 55, 370, 55, 30))
    out = _read(export_png(doc, tmp_path / "out.png"))[0]
    assert np.array_equal(out[:, :200], source[:, :200])
    assert not np.array_equal(out[:, 200:], source[:, 200:])


def test_sixteen_bit_grey_stays_sixteen_bit(tmp_path):
    """A 16-bit grey disk with an arm keeps 16 bits, and every pixel outside the changed region its value."""
    h, w = 160, 240
    yy, xx = np.mgrid[0:h, 0:w]
    body = np.hypot(xx - 70, yy - 80) <= 40
    arm = (xx >= 100) & (xx <= 200) & (np.abs(yy - 80) <= 10)
    value = np.where(body | arm, 3000 + 7 * xx, 60000 - 11 * yy).astype(np.uint16)
    Image.fromarray(value).save(tmp_path / "g16.png")
    doc = EditDocument.from_image(tmp_path / "g16.png")
    doc.apply(Rotation(112, 80, 190, 80, 40))
    out, mode = _read(export_png(doc, tmp_path / "out.png"))
    assert mode == "I;16" and out.dtype == np.uint16
    cut = doc.steps[0].cut
    moved = shapely.affinity.rotate(cut.moving, -40, origin=cut.centre)
    assert _changed_far(out, value, [cut.moving, moved], cut.centre, cut.radius).size == 0
    assert not np.array_equal(out, value)
