"""The pieces behind faithful pictures (issue 10): library-fill dilation, inpainting, native modes, the matte,
object picking, sessions storing the pick, the command line's --object and --background.

Oracles: scipy's binary_dilation, a plain colour inpainted from itself, Pillow reading what was written, the
analytic coverage of an antialiased edge, scipy's labelling.
"""

from __future__ import annotations

import json

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image
from scipy import ndimage
from skimage import data

from medialedit.cli import main
from medialedit.core.edit.document import EditDocument, Rotation
from medialedit.core.output.box import GROW, Box, disk_structure, grow
from medialedit.core.output.fill import pull_push
from medialedit.core.output.region import changed_region
from medialedit.core.raster.image import MaskOptions
from medialedit.core.raster.matte import estimate_matte
from medialedit.core.raster.objects import nearest_true, pick_object
from medialedit.core.raster.pixels import native_pixels, to_rgba
from medialedit.core.raster.source import SourceImage


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 40), st.integers(1, 40), st.integers(0, 3), st.integers(0, 2**31 - 1))
def test_grow_is_the_disk_dilation(h, w, radius, seed):
    mask = np.random.default_rng(seed).random((h, w)) < 0.08
    expected = ndimage.binary_dilation(mask, structure=disk_structure(radius)) if radius else mask
    assert np.array_equal(grow(mask, radius), expected)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(3, 9), st.floats(0.5, 9.0))
def test_changed_region_is_exactly_the_centres_within_two_pixels(seed, n, radius):
    """Pixel centres within 2 px of the polygons or the disk: shapely's distance to every centre of the box and
    the disk's analytic distance decide (1e-9 either side of 2 px for rounding)."""
    rng = np.random.default_rng(seed)
    pts = rng.uniform(5.0, 35.0, (n, 2))
    polygon = shapely.convex_hull(shapely.multipoints(pts)).buffer(rng.uniform(0.0, 1.5), quad_segs=3)
    thin = shapely.LineString(rng.uniform(0.0, 40.0, (2, 2))).buffer(0.2)  # a sliver no fill would catch
    centre = (float(rng.uniform(0, 40)), float(rng.uniform(0, 40)))
    box = Box(-3, 2, 44, 41)
    region = changed_region([([polygon, thin], centre, radius)], box)
    yy, xx = np.mgrid[box.y0 : box.y1, box.x0 : box.x1].astype(float)
    d = shapely.distance(shapely.union(polygon, thin), shapely.points(xx.ravel(), yy.ravel())).reshape(xx.shape)
    d = np.minimum(d, np.maximum(0.0, np.hypot(xx - centre[0], yy - centre[1]) - radius))
    assert np.all(region[d <= GROW - 1e-9]) and not np.any(region[d > GROW + 1e-9])


def test_pull_push_keeps_the_known_and_fills_a_plain_colour_exactly():
    img = np.zeros((37, 53, 3), np.float32)
    img[:] = (12.0, 200.0, 90.0)
    known = np.ones((37, 53), bool)
    known[5:30, 10:50] = False
    img[~known] = 0.0
    out = pull_push(img, known)
    assert np.allclose(out, (12.0, 200.0, 90.0), atol=1e-3)
    ramp = np.broadcast_to(np.linspace(0, 100, 53, dtype=np.float32)[None, :, None], (37, 53, 1)).copy()
    filled = pull_push(np.where(known[..., None], ramp, 0), known)
    assert np.array_equal(filled[known], ramp[known])
    assert filled[~known].min() >= 0 and filled[~known].max() <= 100  # between the known values


def test_native_pixels_round_trip_every_mode(tmp_path):
    from medialedit.core.raster.image import read_image

    rng = np.random.default_rng(3)
    cases = {
        "L": rng.integers(0, 256, (20, 30), dtype=np.uint8),
        "I;16": rng.integers(0, 65536, (20, 30), dtype=np.uint16),
        "RGB": rng.integers(0, 256, (20, 30, 3), dtype=np.uint8),
        "RGBA": rng.integers(0, 256, (20, 30, 4), dtype=np.uint8),
        "LA": rng.integers(0, 256, (20, 30, 2), dtype=np.uint8),
    }
    for mode, arr in cases.items():
        path = tmp_path / f"{mode.replace(';', '')}.png"
        Image.fromarray(arr).save(path)
        native = native_pixels(read_image(path))
        assert native.mode == mode and np.array_equal(native.array, arr)
    assert np.array_equal(to_rgba(cases["RGB"], "RGB")[..., :3], cases["RGB"])


def test_matte_recovers_an_antialiased_edge():
    """A disk antialiased at 8 x 8 sub-samples over a plain background: the matte across its edge is its
    coverage within 0.08 (the colour distance is linear in the opacity)."""
    h = w = 80
    n = 8
    yy, xx = (np.mgrid[0 : h * n, 0 : w * n] + 0.5) / n - 0.5
    cover = (np.hypot(xx - 40.3, yy - 39.6) <= 21.7).reshape(h, n, w, n).mean(axis=(1, 3))
    fg, bg = np.array([30.0, 120.0, 60.0]), np.array([230.0, 220.0, 200.0])
    rgb = np.round(cover[..., None] * fg + (1 - cover[..., None]) * bg).astype(np.uint8)
    source = SourceImage.from_array(rgb)
    mask = cover >= 0.5
    matte = estimate_matte(source, mask, (0, h, 0, w))
    edge = (cover > 0) & (cover < 1)
    assert np.abs(matte[edge] - cover[edge]).max() <= 0.08
    assert np.all(matte[cover == 1] == 1) and np.all(matte[cover == 0] == 0)


def test_pick_takes_the_component_under_the_point_or_the_nearest():
    mask = np.zeros((50, 60), bool)
    mask[5:15, 5:15] = True
    mask[30:45, 35:55] = True
    labels, _ = ndimage.label(mask)
    picked, others = pick_object(mask, 40, 37)
    assert others == 1 and np.array_equal(picked, labels == labels[37, 40])
    picked, _ = pick_object(mask, 20.0, 12.0)  # in the background, nearer the first square
    assert np.array_equal(picked, labels == labels[10, 10])
    assert nearest_true(mask, 59.0, 0.0) == (30, 54)


def test_sessions_store_the_pick_and_old_sessions_load(tmp_path):
    coins = data.coins()
    Image.fromarray(coins).save(tmp_path / "coins.png")
    options = MaskOptions(pick=(225.0, 40.0), min_speck=30)
    doc = EditDocument.from_image(tmp_path / "coins.png", options)
    doc.save_session(tmp_path / "s.json")
    stored = json.loads((tmp_path / "s.json").read_text())
    assert stored["mask_options"]["pick"] == [225.0, 40.0]
    again = EditDocument.load_session(tmp_path / "s.json")
    assert again.mask_options == options and np.array_equal(again.mask, doc.mask)
    del stored["mask_options"]["pick"]  # a session written before picks existed
    (tmp_path / "old.json").write_text(json.dumps(stored))
    assert EditDocument.load_session(tmp_path / "old.json").mask_options.pick is None


def test_object_on_a_photo_bends_only_the_coin_under_the_point(tmp_path, capsys):
    """``--object`` picks the coin under the point; every other coin stays identical, and the speck and
    object notes are printed."""
    coins = data.coins()
    Image.fromarray(coins).save(tmp_path / "coins.png")
    doc = EditDocument.from_image(tmp_path / "coins.png", MaskOptions(pick=(225.0, 40.0), min_speck=30))
    labels, _ = ndimage.label(MaskOptions(min_speck=30).apply(SourceImage.from_array(coins)), np.ones((3, 3)))
    coin = labels == labels[40, 225]
    assert np.array_equal(doc.mask, coin)
    rows, cols = np.nonzero(coin)
    joint = doc.skeleton.points[np.argmax(doc.skeleton.points[:, 2])]
    tip = (float(cols.max()), float(rows[np.argmax(cols)]))
    status = main(["deform", str(tmp_path / "coins.png"), "--object", "225,40", "--min-speck", "30",
                   "--rotate", f"{joint[0]},{joint[1]},{tip[0]},{tip[1]},0", "-o", str(tmp_path / "none.png")])
    assert status == 0 and np.array_equal(np.asarray(Image.open(tmp_path / "none.png")), coins)
    status = main(["deform", str(tmp_path / "coins.png"), "--object", "225,40", "--min-speck", "30",
                   "--background", "inpaint", "--rotate", f"{joint[0]},{joint[1]},{tip[0]},{tip[1]},30",
                   "-o", str(tmp_path / "out.png")])
    text = capsys.readouterr().out
    assert status == 0 and "object picked at (225, 40)" in text and "specks left out" in text
    with Image.open(tmp_path / "out.png") as im:
        assert im.mode == "L"
        out = np.asarray(im)
    near = ndimage.binary_dilation(coin, iterations=int(joint[2]) + 4)
    others = (labels > 0) & ~coin & ~near
    assert others.sum() > 10000 and np.array_equal(out[others], coins[others])
    assert not np.array_equal(out, coins)


def test_many_components_get_a_hint(tmp_path, capsys):
    Image.fromarray(data.coins()).save(tmp_path / "coins.png")
    assert main(["boundary", str(tmp_path / "coins.png")]) == 0
    assert "pick the one to edit with --object X,Y" in capsys.readouterr().out


def test_a_zero_turn_is_no_step():
    doc = EditDocument.from_polygon([(20, 20), (120, 20), (120, 40), (20, 40)])
    assert doc.apply(Rotation(40, 30, 110, 30, 0.0)) is False and not doc.can_undo
    assert doc.apply(Rotation(40, 30, 110, 30, -360.0)) is False and not doc.can_undo
