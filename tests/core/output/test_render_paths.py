"""The quick paths of the colour render (issue 10: one bend of a 2 MP photo in under 40 ms) against plain oracles.

- The pixel centres within 2 px of a polygon's outline are listed segment by segment (``near_outline``): the
  changed region is exactly the centres at shapely distance <= 2 px, ties at exactly 2 px included (lattice
  outlines have them).
- The disk's law skips the gaps' arithmetic on the arcs and the remainder for angles within 2 pi: the same
  numbers as the law written out with ``%``; the turn's cosines and sines are numpy's.
- The taps of a window interpolate as :func:`~medialedit.core.output.sampling.gather` does, bit for bit, on
  flat lanes too, for every channel count, and for windows one pixel wide or high.
- The moved pixels are sampled a chunk at a time: the size of a chunk changes no pixel, in any mode.
- The matte of a source whose values are not its 8-bit pixels (read at flat indices) is the whole-window formula.
"""

from __future__ import annotations

import importlib
import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.output.box import GROW, Box
from medialedit.core.output.disk import TWO_PI, cos_sin, disk_fraction
from medialedit.core.output.region import changed_region
from medialedit.core.output.render import render_native, render_patch
from medialedit.core.output.sampling import PixelWindow, Taps, corners, gather
from medialedit.core.raster.matte import EDGE_BAND, background_distance, erode_cross, estimate_matte
from medialedit.core.raster.pixels import NativePixels
from medialedit.core.raster.source import SourceImage

colour = importlib.import_module("medialedit.core.output.colour")


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**31 - 1), st.sampled_from([0.0, 0.0, 30.0, 45.0, 90.0, 117.3]), st.booleans())
def test_the_changed_region_is_exactly_shapely_distance(seed, angle, hole):
    """Lattice polygons (vertices at pixel centres and corners, as traced outlines have them, so that many
    centres lie at exactly 2 px), turned or not, with a hole or not: the region is the centres whose shapely
    distance is at most 2 px, exactly (``dwithin`` may say no at exactly 2 px: not the closed region)."""
    rng = np.random.default_rng(seed)
    pts = np.round(rng.uniform(3.0, 37.0, (int(rng.integers(3, 10)), 2)) * 2.0) / 2.0
    poly = shapely.convex_hull(shapely.multipoints(pts))
    if poly.geom_type != "Polygon" or poly.area < 2.0:
        return
    if hole:
        cx, cy = np.round(pts.mean(axis=0))
        poly = poly.difference(shapely.box(cx - 2.5, cy - 1.5, cx + 1.5, cy + 2.0))
    poly = shapely.affinity.rotate(poly, angle, origin=(20.0, 20.0))
    sliver = shapely.LineString(np.round(rng.uniform(0.0, 40.0, (2, 2)))).buffer(0.1, quad_segs=1)
    box = Box(-3, -2, 44, 43)
    region = changed_region([([poly, sliver], (-100.0, -100.0), 0.0)], box)
    yy, xx = np.mgrid[box.y0 : box.y1, box.x0 : box.x1].astype(float)
    want = shapely.distance(shapely.union(poly, sliver), shapely.points(xx.ravel(), yy.ravel())) <= GROW
    assert np.array_equal(region.ravel(), want)


@pytest.mark.parametrize("poly", [
    shapely.box(10.0, 8.0, 30.0, 25.0),
    shapely.Polygon([(8.0, 8.0), (30.0, 8.0), (30.0, 16.0), (18.0, 16.0), (18.0, 30.0), (8.0, 30.0)]),
    shapely.box(6.0, 6.0, 34.0, 34.0).difference(shapely.box(15.0, 15.0, 25.0, 24.0)),
])
def test_centres_at_exactly_two_pixels_are_in(poly):
    """Outlines along pixel centres put many centres at exactly 2 px (a tie both ways of rounding would see):
    they are in, as shapely has it, and the centres just beyond are out."""
    box = Box(0, 0, 40, 40)
    region = changed_region([([poly], (-100.0, -100.0), 0.0)], box)
    yy, xx = np.mgrid[0:40, 0:40].astype(float)
    d = shapely.distance(poly, shapely.points(xx.ravel(), yy.ravel())).reshape(40, 40)
    assert (d == GROW).sum() >= 20
    assert np.all(region[d <= GROW]) and not np.any(region[d > GROW])


def _written_out_law(theta, rest_arc, moving_arc):
    """The disk's law as its docstring states it, every angle through every step."""
    theta = np.asarray(theta, dtype=float) % TWO_PI
    r0, rw = rest_arc
    m0, mw = moving_arc
    r0, m0, r1, m1 = r0 % TWO_PI, m0 % TWO_PI, (r0 + rw) % TWO_PI, (m0 + mw) % TWO_PI
    in_m = (theta - m0) % TWO_PI <= mw
    in_r = (theta - r0) % TWO_PI <= rw
    back_r, back_m = (theta - r1) % TWO_PI, (theta - m1) % TWO_PI
    fwd_r, fwd_m = (r0 - theta) % TWO_PI, (m0 - theta) % TWO_PI
    v0 = np.where(back_m < back_r, 1.0, 0.0)
    db = np.minimum(back_r, back_m)
    v1 = np.where(fwd_m < fwd_r, 1.0, 0.0)
    df = np.minimum(fwd_r, fwd_m)
    total = db + df
    gap = v0 + (v1 - v0) * np.divide(db, total, out=np.zeros_like(db), where=total > 0)
    return np.where(in_m, 1.0, np.where(in_r, 0.0, gap))


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**31 - 1), st.floats(0.0, 7.0), st.floats(0.05, 3.0), st.floats(-7.0, 7.0),
       st.floats(0.05, 3.0), st.sampled_from([math.pi, 3 * math.pi]))
def test_the_disk_law_is_the_law_written_out(seed, r0, rw, m0, mw, spread):
    rng = np.random.default_rng(seed)
    theta = np.concatenate([rng.uniform(-spread, spread, 500), [0.0, -0.0, math.pi, -math.pi, r0, r0 + rw, m0]])
    theta = np.concatenate([theta, np.arctan2(rng.normal(size=200), rng.normal(size=200))])
    got = disk_fraction(theta.reshape(-1, 7), (r0, rw), (m0, mw))
    assert got.shape == (len(theta) // 7, 7)
    assert np.array_equal(got.ravel(), _written_out_law(theta, (r0, rw), (m0, mw)))


@pytest.mark.parametrize("phi", [0.7, -2.9, math.pi, 1e-3])
def test_the_turns_cosines_and_sines_are_numpys(phi):
    rng = np.random.default_rng(7)
    t = phi * np.concatenate([np.zeros(50), np.ones(80), rng.uniform(0, 1, 40)])
    t[:5] = -0.0
    rng.shuffle(t)
    c, s = cos_sin(t, phi)
    assert np.array_equal(c, np.cos(t)) and np.array_equal(s, np.sin(t))
    assert np.array_equal(np.signbit(s), np.signbit(np.sin(t)))


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 9), st.integers(1, 9), st.sampled_from([1, 2, 3, 4]), st.integers(0, 2**31 - 1))
def test_taps_interpolate_as_gather_does(h, w, channels, seed):
    """Windows of every size from one pixel, points inside and beyond them, 1 to 4 channels (2 and 4 with
    alpha): the taps' samples, by readers and on flat lanes, are gather's, bit for bit."""
    rng = np.random.default_rng(seed)
    shape = (h + 4, w + 5) if channels == 1 else (h + 4, w + 5, channels)
    array = rng.integers(0, 256, shape, dtype=np.uint8)
    mode = {1: "L", 2: "LA", 3: "RGB", 4: "RGBA"}[channels]
    box = Box(2, 3, 2 + w, 3 + h)
    window = PixelWindow.of(NativePixels(array, mode), box)
    pts = np.column_stack([rng.uniform(box.x0 - 2, box.x1 + 1, 300), rng.uniform(box.y0 - 2, box.y1 + 1, 300)])
    pts[:20] = np.round(pts[:20])  # on pixel centres
    taps = Taps.of(box, pts[:, 0], pts[:, 1])
    image = window.everything()
    want = gather(image, corners((h, w), pts - (box.x0, box.y0)))
    assert np.array_equal(taps.sample(window.at), want)
    assert np.array_equal(taps.lerp(window)[:, :channels], want)


def _modes_source(path, mode: str) -> None:
    """A textured tee with a soft edge in ``mode`` (L, LA, RGB, RGBA or I;16) on a plain background."""
    h, w = 150, 210
    yy, xx = np.mgrid[0:h, 0:w]
    inside = ((yy >= 30) & (yy < 111) & (xx >= 20) & (xx < 91)) | ((yy >= 58) & (yy < 83) & (xx >= 90) & (xx < 190))
    soft = np.clip(np.asarray(Image.fromarray(inside.astype(np.uint8) * 255).resize((w // 2, h // 2),
                                                                                    Image.BOX).resize((w, h))), 0, 255)
    a = soft.astype(float) / 255.0
    tex = 40 + (xx * 3 + yy * 5) % 90
    if mode == "I;16":
        Image.fromarray(np.round(60000 * (1 - a) + a * 257 * tex).astype(np.uint16)).save(path)
        return
    grey = np.round(220 * (1 - a) + a * tex).astype(np.uint8)
    rgb = np.stack([grey, np.round(200 * (1 - a) + a * (tex // 2)).astype(np.uint8), np.full_like(grey, 90)], -1)
    arrays = {"L": grey, "LA": np.stack([grey, soft.astype(np.uint8)], -1), "RGB": rgb,
              "RGBA": np.concatenate([rgb, soft.astype(np.uint8)[..., None]], -1)}
    Image.fromarray(arrays[mode], mode).save(path)


@pytest.mark.parametrize("mode", ["L", "LA", "RGB", "RGBA", "I;16"])
@pytest.mark.parametrize("antialias", [False, True])
def test_the_size_of_a_chunk_changes_no_pixel(tmp_path, monkeypatch, mode, antialias):
    _modes_source(tmp_path / "tee.png", mode)
    doc = EditDocument.from_image(tmp_path / "tee.png")
    assert doc.apply(Rotation(100, 70, 180, 70, 35))
    whole = render_patch(doc, antialias=antialias)
    monkeypatch.setattr(colour, "CHUNK", 7)
    chunked = render_patch(doc, antialias=antialias)
    assert whole is not None and chunked is not None and whole.box == chunked.box
    assert whole.pixels.dtype == chunked.pixels.dtype and np.array_equal(whole.pixels, chunked.pixels)
    assert not np.array_equal(whole.pixels, render_native(EditDocument.from_image(tmp_path / "tee.png")).array[
        whole.box.slices])
    full = render_native(doc, antialias=antialias).array  # drawn into a full-size copy: the same window
    assert np.array_equal(full[whole.box.slices], whole.pixels)
    source = render_native(EditDocument.from_image(tmp_path / "tee.png")).array
    into = source.copy()
    drawn = render_patch(doc, antialias=antialias, out=into)  # drawn into the caller's copy: a view of it
    assert drawn is not None and np.shares_memory(drawn.pixels, into) and np.array_equal(into, full)


def test_the_matte_of_float_values_is_the_whole_window_formula():
    """A source whose values are given (not its 8-bit pixels / 255): read at the needed pixels only, the matte is
    the distance ramp of the whole window, written out here."""
    rng = np.random.default_rng(5)
    h, w = 90, 120
    mask = np.zeros((h, w), bool)
    mask[20:70, 15:100] = True
    values = np.where(mask[..., None], rng.uniform(0.1, 0.4, (h, w, 3)), (0.9, 0.85, 0.7))
    values[19:71, 14] = values[19:71, 100] = (0.6, 0.55, 0.5)  # a soft column either side
    pixels = np.round(values * 255).astype(np.uint8)
    source = SourceImage(rgba=np.concatenate([pixels, np.full((h, w, 1), 255, np.uint8)], -1), values=values,
                         mode="RGB")
    window = (5, 85, 3, 117)
    background = np.median(source.border_values(), axis=0)
    got = estimate_matte(source, mask, window)
    y0, y1, x0, x1 = window
    m = mask[y0:y1, x0:x1]
    inner, outer = erode_cross(m, EDGE_BAND), ~erode_cross(~m, EDGE_BAND)
    band = outer & ~inner
    d = background_distance(np.asarray(values[y0:y1, x0:x1], dtype=np.float32), background)
    far_out, deep = ~erode_cross(~outer, 2) & ~outer, inner & ~erode_cross(inner, 2)
    lo, hi = float(np.median(d[far_out])), float(np.median(d[deep]))
    want = m.astype(np.float32)
    want[band] = np.clip((d[band] - lo) / (hi - lo), 0.0, 1.0)
    assert np.array_equal(got, want) and ((got > 0) & (got < 1)).sum() > 50
