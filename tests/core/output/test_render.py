"""Rendering: binary sources in their polarity, colour sources with pixels moved with the shape.

Oracles: the source pixels themselves (an unedited document renders as its source), shapely point tests of
the figure, a texture whose colours encode the source coordinates (R = x, G = 2 y) so that a tear shows as a
jump in colour, gradient energy for sharpness, and a deliberately torn or blurred variant that each
measure must reject.
"""

from __future__ import annotations

import importlib
import math

import numpy as np
import pytest
import shapely
from PIL import Image
from scipy import ndimage
from skimage import data

from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.errors import MedialEditError
from medialedit.core.output import render, render_preview

# the module (the package exports the function render under the same name)
rendering = importlib.import_module("medialedit.core.output.render")

BG = (226, 214, 186)
H, W = 200, 260
YY, XX = np.mgrid[0:H, 0:W].astype(float)


def tee_mask() -> np.ndarray:
    mask = np.zeros((H, W), bool)
    mask[40:121, 20:101] = True  # body
    mask[68:93, 100:201] = True  # arm, axis y = 80, half-width 12
    return mask


def write_colour(path, kind: str = "ramp"):
    """A textured T on a plain background: 'ramp' encodes the coordinates, 'fine' is a sharp pattern."""
    mask = tee_mask()
    img = np.empty((H, W, 3), np.uint8)
    img[:] = BG
    if kind == "ramp":
        tex = np.stack([20 + XX, 2 * (YY - 30), np.full_like(XX, 40)], axis=-1)
    else:
        r = 128 + 90 * np.sin(XX * 1.3) * np.cos(YY * 1.1)
        tex = np.stack([r, 80 + 0 * XX, 255 - r], axis=-1)
    img[mask] = np.clip(tex[mask], 0, 255).astype(np.uint8)
    Image.fromarray(img).save(path)
    return img, mask


def screen_rotate(p, centre, angle_deg):
    t = math.radians(angle_deg)
    dx, dy = p[0] - centre[0], p[1] - centre[1]
    return (centre[0] + dx * math.cos(t) + dy * math.sin(t), centre[1] - dx * math.sin(t) + dy * math.cos(t))


@pytest.fixture(scope="module")
def ramp_png(tmp_path_factory):
    path = tmp_path_factory.mktemp("ramp") / "ramp.png"
    img, mask = write_colour(path, "ramp")
    return path, img, mask


@pytest.fixture(scope="module")
def fine_png(tmp_path_factory):
    path = tmp_path_factory.mktemp("fine") / "fine.png"
    img, mask = write_colour(path, "fine")
    return path, img, mask


@pytest.fixture(scope="module")
def horse_png(tmp_path_factory):
    folder = tmp_path_factory.mktemp("horse")
    black = folder / "horse.png"
    white = folder / "horse-white.png"
    h = data.horse().astype(np.uint8) * 255  # figure black (0) on white
    Image.fromarray(h).save(black)
    Image.fromarray(255 - h).save(white)
    return black, white


# ------------------------------------------------------------------------------------------------ binary


@pytest.mark.parametrize("which", [0, 1])
def test_unedited_binary_renders_as_its_source(horse_png, which):
    path = horse_png[which]
    doc = EditDocument.from_image(path)
    out = render(doc)
    grey = np.asarray(Image.open(path).convert("L"))
    assert out.shape == (328, 400, 4) and out.dtype == np.uint8 and np.all(out[..., 3] == 255)
    # issue 10: no edit renders exactly the source, even where the boundary stage filled (the horse's tail
    # slit) or dropped pixels (the figure there is unchanged, so the picture is too)
    assert doc.filled_pixels + doc.dropped_pixels > 0
    assert np.array_equal(out[..., 0], grey)


def test_binary_after_a_rotation_sets_the_pixel_centres_inside_the_figure(horse_png):
    doc = EditDocument.from_image(horse_png[1])  # white horse on black
    unedited = render(doc)[..., 0] == 255
    doc.apply(Rotation(268, 164, 269, 250, 30))
    out = render(doc)[..., 0]
    assert set(np.unique(out)) <= {0, 255}
    inside = shapely.intersects_xy(doc.figure, *np.meshgrid(np.arange(400.0), np.arange(328.0)))
    boundary = doc.figure.boundary
    ys, xs = np.mgrid[0:328, 0:400]
    far = shapely.distance(boundary, shapely.points(xs.ravel(), ys.ravel())).reshape(328, 400) > 0.5
    # away from the turned part and the joint the picture is untouched, pixel for pixel
    cut = doc.steps[0].cut
    touched = shapely.intersects_xy(cut.moving.buffer(2), xs, ys) | shapely.intersects_xy(
        shapely.union(rendering.Motion.from_cut(cut, 30).moved, cut.disk).buffer(2), xs, ys
    )
    # issue 10: inside the changed region the pixel centres in the figure are set; outside it the source stays
    # (where the boundary stage filled the tail's slit the figure and the source differ, and the source wins)
    assert np.array_equal((out == 255)[far & touched], inside[far & touched])
    assert np.array_equal((out == 255)[~touched], unedited[~touched])


def test_drawn_polygon_renders_black_on_white():
    doc = EditDocument.from_polygon([(20, 20), (100, 20), (100, 50), (180, 50), (180, 70), (20, 70)])
    out = render(doc)
    assert out.shape == (doc.size[1], doc.size[0], 4)
    assert np.all(out[40, 50, :3] == 0) and np.all(out[150, 150, :3] == 255)


def test_antialiased_coverage_matches_the_area():
    doc = EditDocument.from_polygon([(20.3, 20.1), (140.7, 30.2), (90.2, 120.9)])
    out = render(doc, antialias=True)
    darkness = (255.0 - out[..., 0].astype(float)) / 255.0
    assert darkness.sum() == pytest.approx(doc.figure.area, rel=0.01)
    assert np.any((out[..., 0] > 0) & (out[..., 0] < 255))  # grey edge pixels


# ------------------------------------------------------------------------------------------------ colour


def test_unedited_colour_renders_as_its_source(ramp_png):
    path, img, _ = ramp_png
    out = render(EditDocument.from_image(path))
    assert np.array_equal(out[..., :3], img)


def test_turn_and_turn_back_gives_the_texture_back(ramp_png):
    """Bound: mean absolute error <= 0.5 (of 255) over the object's pixels 2 px inside its outline and
    outside the joint disk (there the composed motion is the identity), <= 3 over all of them."""
    path, img, mask = ramp_png
    doc = EditDocument.from_image(path)
    doc.apply(Rotation(150, 80, 195, 80, 30))
    tip = screen_rotate((195, 80), (150, 80), 30)
    doc.apply(Rotation(150, 80, tip[0], tip[1], -30))
    out = render(doc)[..., :3].astype(float)
    inner = ndimage.binary_erosion(mask, iterations=2)
    err = np.abs(out - img).mean(axis=2)
    away = np.hypot(XX - 150, YY - 80) > 14
    assert err[inner & away].mean() <= 0.5
    assert err[inner].mean() <= 3.0


def _coordinate_jumps(out: np.ndarray, doc: EditDocument, centre, radius: float, angle: float) -> float:
    """Largest jump of the encoded source coordinates between neighbouring pixels near the joint, on its
    convex side (on the concave side the turned part overlaps the rest and lies on top of it: an occlusion
    edge, not a tear), inside the figure 2 px away from its outline."""
    inside = rendering.figure_raster(doc.figure, out.shape[:2])
    inner = ndimage.binary_erosion(inside, iterations=2)
    near = np.hypot(XX - centre[0], YY - centre[1]) <= 1.6 * radius
    convex = YY >= centre[1] - 1 if angle > 0 else YY <= centre[1] + 1
    sel = inner & near & convex
    src = np.stack([out[..., 0].astype(float), out[..., 1].astype(float) / 2.0], axis=-1)
    dx = np.abs(np.diff(src, axis=1)).max(axis=-1)[sel[:, 1:] & sel[:, :-1]]
    dy = np.abs(np.diff(src, axis=0)).max(axis=-1)[sel[1:] & sel[:-1]]
    return float(max(dx.max(), dy.max()))


@pytest.mark.parametrize("angle", [45.0, -45.0, 30.0])
def test_no_seam_at_the_joint(ramp_png, angle, monkeypatch):
    """Neighbouring pixels come from source points at most 3 px apart (the disk stretches the texture on
    the convex side at most twofold); a disk split at mid-gap (a tear) or left unturned jumps further."""
    path, _, _ = ramp_png
    doc = EditDocument.from_image(path)
    doc.apply(Rotation(150, 80, 195, 80, angle))
    cut = doc.steps[0].cut
    assert _coordinate_jumps(render(doc), doc, cut.centre, cut.radius, angle) <= 3.0
    smooth = rendering.disk_fraction
    for torn in (lambda t, a, b: (smooth(t, a, b) > 0.5).astype(float), lambda t, a, b: np.zeros_like(t)):
        monkeypatch.setattr(rendering, "disk_fraction", torn)
        doc.render_cache.clear()
        assert _coordinate_jumps(render(doc), doc, cut.centre, cut.radius, angle) > 3.0


def _energy(rgb: np.ndarray, region: np.ndarray) -> float:
    """Mean squared difference between neighbouring pixels (all colour channels) inside ``region``."""
    c = rgb[..., :3].astype(float)
    gx = np.diff(c, axis=1)[region[:, 1:] & region[:, :-1]]
    gy = np.diff(c, axis=0)[region[1:] & region[:-1]]
    return float(np.mean(np.concatenate([gx, gy]) ** 2))


def _arm_region(angle: float, centre=(150.0, 80.0)) -> np.ndarray:
    """Pixels of the turned arm (beyond the joint disk, 3 px inside its sides), by the inverse rotation."""
    t = math.radians(angle)
    dx, dy = XX - centre[0], YY - centre[1]
    u = dx * math.cos(t) - dy * math.sin(t)
    v = dx * math.sin(t) + dy * math.cos(t)
    return (u >= 20) & (u <= 47) & (np.abs(v) <= 9)


def test_twenty_rotations_are_as_sharp_as_one(fine_png):
    """The arm turned by 5 degrees twenty times has the gradient energy of the arm turned by 100 degrees
    once (within 10 %: the joint is snapped again each time and drifts by about a pixel, which moves the
    bilinear sampling phase); resampling the previous picture each time instead loses over 20 %."""
    path, img, _ = fine_png
    once = EditDocument.from_image(path)
    once.apply(Rotation(150, 80, 195, 80, 100.0))
    many = EditDocument.from_image(path)
    tip = (195.0, 80.0)
    for _ in range(20):
        many.apply(Rotation(150, 80, tip[0], tip[1], 5.0))
        tip = screen_rotate(tip, (150, 80), 5.0)
    region = _arm_region(100.0)
    e1, e20 = _energy(render(once), region), _energy(render(many), region)
    assert e20 >= 0.9 * e1
    # the measure sees blur: twenty bilinear re-samplings of the picture (turned by +5 and -5 degrees in
    # turn, so it ends where it started) lose much of the energy
    pic = img.astype(float)
    for k in range(20):
        turn = 5.0 if k % 2 == 0 else -5.0
        pic = np.stack([ndimage.rotate(pic[..., c], turn, reshape=False, order=1, mode="nearest")
                        for c in range(3)], axis=-1)
    arm = _arm_region(0.0) & ndimage.binary_erosion(tee_mask(), iterations=3)
    assert _energy(pic, arm) < 0.8 * _energy(img, arm)


def test_uncovered_place_gets_the_background(ramp_png):
    path, img, mask = ramp_png
    doc = EditDocument.from_image(path)
    doc.apply(Rotation(150, 80, 195, 80, 90))
    out = render(doc)
    # the arm's old place beyond the joint is background now, in the border colour
    assert np.all(out[75:86, 170:200, :3] == BG)
    assert np.all(out[0:5, :, :3] == BG)  # the background elsewhere is the source's own


def test_inpainting_fills_with_the_surroundings(tmp_path):
    small = np.empty((60, 80, 3), np.uint8)
    small[:] = BG
    small[20:40, 10:70] = (40, 90, 160)
    small[20:40:2, 10:70:3] = (60, 70, 150)  # a little texture: a colour source, not a two-colour one
    Image.fromarray(small).save(tmp_path / "bar.png")
    doc = EditDocument.from_image(tmp_path / "bar.png")
    doc.apply(Rotation(40, 29.5, 68, 29.5, 90))
    out = render(doc, background="inpaint")
    assert np.abs(out[26:33, 60:68, :3].astype(int) - BG).max() <= 3
    with pytest.raises(MedialEditError, match="background"):
        render(doc, background="plaid")


def test_preview_picture_matches_the_applied_one(ramp_png):
    path, _, _ = ramp_png
    doc = EditDocument.from_image(path)
    cut = doc.begin_preview(150, 80, 195, 80)
    preview = render_preview(doc, cut, 40.0)
    doc.apply(Rotation(150, 80, 195, 80, 40.0))
    final = render(doc)
    differ = np.any(preview != final, axis=2)
    assert differ.mean() < 0.002  # only where the normalized outline differs by a hair


def test_disk_fraction_is_continuous_and_bounded():
    rest, moving = (math.radians(90), math.radians(180)), (math.radians(300), math.radians(150))
    theta = np.linspace(0, 2 * math.pi, 3601)
    f = rendering.disk_fraction(theta, rest, moving)
    assert f.min() >= 0 and f.max() <= 1
    assert np.all(f[(theta > math.radians(95)) & (theta < math.radians(265))] == 0)  # rest only
    assert np.all(f[(theta > math.radians(305)) | (theta < math.radians(85))] == 1)  # moving arc
    # the gap (270 -> 300 degrees) ramps linearly from 0 to 1
    gap = (theta > math.radians(271)) & (theta < math.radians(299))
    assert np.all(np.diff(f[gap]) > 0)


def test_figure_raster_is_the_exact_closed_figure():
    """The scanline fill with exact tests near the outline gives the same pixels as shapely on every pixel."""
    ring = shapely.Polygon([(10.5, 10), (90, 12.25), (85, 90), (12, 80)], [[(30, 30), (60, 32), (50, 60)]])
    island = shapely.Polygon([(40, 40), (48, 41), (44, 47)])  # inside the hole: drawn after its surroundings
    bar = shapely.box(95, 5, 97, 95)  # its long sides run through pixel centres
    figure = shapely.MultiPolygon([ring, island, bar])
    ys, xs = np.mgrid[0:100, 0:120]
    exact = shapely.intersects_xy(figure, xs.astype(float), ys.astype(float))
    assert np.array_equal(rendering.figure_raster(figure, (100, 120)), exact)


def test_ring_with_a_hole_renders_as_its_source(tmp_path):
    img = np.full((120, 120), 255, np.uint8)
    img[10:110, 10:110] = 0
    img[35:85, 35:85] = 255
    Image.fromarray(img).save(tmp_path / "ring.png")
    out = render(EditDocument.from_image(tmp_path / "ring.png"))
    assert np.array_equal(out[..., 0], img)


def test_antialiased_colour_blends_only_the_outline(ramp_png):
    path, img, mask = ramp_png
    doc = EditDocument.from_image(path)
    doc.apply(Rotation(150, 80, 195, 80, 30))
    sharp, soft = render(doc), render(doc, antialias=True)
    inside = rendering.figure_raster(doc.figure, (H, W))
    deep = ndimage.binary_erosion(inside, iterations=2)
    far = ~ndimage.binary_dilation(inside, iterations=2)
    assert np.array_equal(sharp[deep], soft[deep]) and np.array_equal(sharp[far], soft[far])
    edge = ~deep & ~far
    assert np.any(sharp[edge] != soft[edge])
