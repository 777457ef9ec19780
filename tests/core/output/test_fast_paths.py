"""The fast paths of rendering (issue 10, item 6) against the general ones and independent oracles.

- One rotation is mapped on whole rasters of the box (:func:`~medialedit.core.output.mapping.map_region`): the
  same pixels and source points as the point-by-point map (:func:`~medialedit.core.output.mapping.map_back_grid`),
  and, away from the joint disk, the analytic inverse rotation.
- The outline band of the exact raster holds every pixel centre on the outline (shapely decides), so the binary
  renderer may look for the unmoved outline there only.
- The matte is computed only where it is needed: the same values as the whole-window formula written out here.
- The changed box is known without rendering, and drawing into a full-size copy gives the same pixels.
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
from medialedit.core.output.mapping import Grids, map_back_grid, map_region
from medialedit.core.output.motion import document_motions, effective_motions
from medialedit.core.output.region import changed_region, figure_raster_band
from medialedit.core.output.render import changed_box, render_native, render_patch
from medialedit.core.raster.matte import EDGE_BAND, background_distance, erode_cross, estimate_matte
from medialedit.core.raster.source import SourceImage

H, W = 160, 220


def _tee(path, colour: bool = True):
    """A textured T on a plain background (RGB, or grey with a soft edge); (path, pixels, mask)."""
    yy, xx = np.mgrid[0:H, 0:W].astype(float)
    mask = np.zeros((H, W), bool)
    mask[30:111, 20:91] = True
    mask[58:83, 90:190] = True
    if colour:
        img = np.empty((H, W, 3), np.uint8)
        img[:] = (226, 214, 186)
        tex = np.stack([20 + xx, 2 * (yy - 20), 40 + 0 * xx], axis=-1)
        img[mask] = np.clip(tex[mask], 0, 255).astype(np.uint8)
    else:
        big = np.roll(np.kron(mask, np.ones((4, 4), bool)), (2, 1), axis=(0, 1))  # edges inside pixels: soft
        img = np.asarray(Image.fromarray(np.where(big, 30, 220).astype(np.uint8)).resize((W, H), Image.BOX))
    Image.fromarray(img).save(path)
    return path, img, mask


def _one_motion(doc):
    eff = effective_motions(document_motions(doc))
    assert len(eff) == 1
    m = eff[0]
    return m, Box.around(m.bounds(), GROW + 1, doc.size)


@pytest.mark.parametrize("angle", [35.0, -50.0, 120.0])
def test_one_rotation_maps_as_the_point_by_point_map(tmp_path, angle):
    path, _, _ = _tee(tmp_path / "tee.png")
    doc = EditDocument.from_image(path)
    assert doc.apply(Rotation(100, 70, 180, 70, angle))
    m, box = _one_motion(doc)
    region = changed_region([([m.moved, m.moving], m.centre, m.radius)], box)
    index, src, rest = map_region([m], box, region)
    flat = np.flatnonzero(region)
    rows, cols = np.divmod(flat, box.width)
    pts = np.column_stack([cols + box.x0, rows + box.y0]).astype(float)
    want, touched = map_back_grid(pts, [m], [Grids.of(m, box)])
    order = np.argsort(index)
    assert np.array_equal(index[order], flat[touched])
    assert np.allclose(src[order], want[touched], atol=1e-9, rtol=0)
    assert np.array_equal(rest, Grids.of(m, box).rest)
    # away from the disk, a moved pixel comes from the pixel turned back analytically (screen CCW -> +phi)
    r, c = np.divmod(index, box.width)
    x, y = c + box.x0 - m.centre[0], r + box.y0 - m.centre[1]
    far = np.hypot(x, y) > m.radius + GROW + 1
    t = math.radians(angle)
    expect = np.column_stack([m.centre[0] + math.cos(t) * x - math.sin(t) * y,
                              m.centre[1] + math.sin(t) * x + math.cos(t) * y])
    assert far.sum() > 100 and np.allclose(src[far], expect[far], atol=1e-9)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.sampled_from([0.0, 17.0, 45.0, 90.0]))
def test_the_outline_band_holds_every_centre_on_the_outline(seed, angle):
    """Lattice polygons (vertices at pixel corners and centres, as traced outlines have them), turned or not:
    every pixel centre that lies on the outline (in the closed figure, not in its interior) is in the band."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 9))
    pts = np.round(rng.uniform(4.0, 36.0, (n, 2)) * 2.0) / 2.0
    poly = shapely.convex_hull(shapely.multipoints(pts))
    if poly.geom_type != "Polygon" or poly.area < 4.0:
        return
    if rng.random() < 0.5:
        cx, cy = np.round(pts.mean(axis=0))
        poly = poly.difference(shapely.box(cx - 1.5, cy - 1.5, cx + 1.5, cy + 1.5))  # a hole, or a notch
    poly = shapely.affinity.rotate(poly, angle, origin=(20.0, 20.0))
    box = Box(-2, -1, 44, 43)
    inside, band = figure_raster_band(poly, (43, 44), box)
    yy, xx = np.mgrid[box.y0 : box.y1, box.x0 : box.x1].astype(float)
    on = shapely.intersects_xy(poly, xx, yy) & ~shapely.contains_xy(poly, xx, yy)
    held = np.zeros(inside.size, bool)
    held[band] = True
    assert not np.any(on.ravel() & ~held)
    assert np.array_equal(inside, shapely.intersects_xy(poly, xx, yy))


def _dense_matte(source, mask, window, background):
    """The whole-window matte formula (the distance ramp across the band between the levels), written out."""
    y0, y1, x0, x1 = window
    m = mask[y0:y1, x0:x1]
    out = m.astype(np.float32)
    inner = erode_cross(m, EDGE_BAND)
    outer = ~erode_cross(~m, EDGE_BAND)
    band = outer & ~inner
    d = background_distance(source.values_window(y0, y1, x0, x1), background)
    if not source.is_colour and np.median(d[m]) < 0:
        d = -d
    far_out = ~erode_cross(~outer, 2) & ~outer
    deep = inner & ~erode_cross(inner, 2)
    lo, hi = float(np.median(d[far_out])), float(np.median(d[deep]))
    out[band] = np.clip((d[band] - lo) / (hi - lo), 0.0, 1.0)
    return out


@pytest.mark.parametrize("colour", [True, False])
def test_the_matte_is_the_whole_window_formula(tmp_path, colour):
    path, img, mask = _tee(tmp_path / "tee.png", colour)
    if not colour:
        mask = img < 125
    source = SourceImage.from_array(img)
    window = (20, 130, 10, 200)
    background = np.median(source.border_values(), axis=0)
    got = estimate_matte(source, mask, window)
    want = _dense_matte(source, mask, window, background)
    assert np.array_equal(got, want)
    soft = (got > 0) & (got < 1)
    assert soft.sum() > (50 if not colour else 0)


def test_changed_box_is_the_patch_box_without_rendering(tmp_path, monkeypatch):
    path, _, _ = _tee(tmp_path / "tee.png")
    doc = EditDocument.from_image(path)
    assert changed_box(doc) is None and render_patch(doc) is None
    doc.apply(Rotation(100, 70, 180, 70, 30))
    patch = render_patch(doc)
    rendering = importlib.import_module("medialedit.core.output.render")  # (the package's render is a function)
    monkeypatch.setattr(rendering, "changed_region", lambda *a: pytest.fail("rendered"))
    assert changed_box(doc) == patch.box.as_tuple()


@pytest.mark.parametrize("colour", [True, False])
def test_drawing_into_a_full_copy_gives_the_patch(tmp_path, colour):
    """render_native draws into a full-size copy; its window is the patch drawn on its own, and outside the
    window the picture is the source (two rotations: the point-by-point path)."""
    path, img, _ = _tee(tmp_path / "tee.png", colour)
    doc = EditDocument.from_image(path)
    doc.apply(Rotation(100, 70, 180, 70, 30))
    doc.apply(Rotation(100, 70, 150, 110, -20))
    patch = render_patch(doc)
    full = render_native(doc).array
    assert np.array_equal(full[patch.box.slices], patch.pixels)
    outside = np.ones(img.shape[:2], bool)
    outside[patch.box.slices] = False
    assert np.array_equal(full[outside], img[outside]) and not np.array_equal(full, img)
