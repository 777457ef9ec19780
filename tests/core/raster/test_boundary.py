"""The minimal-perimeter boundary (method.md step 1): separation, minimality, topology, zero-width parts.

Oracles are independent of the code: shapely point-in-polygon on every pixel centre, scipy's ConvexHull,
scikit-image's marching squares, scipy.ndimage labels, and the symmetries of the pixel lattice.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial import ConvexHull
from skimage import data

from medialedit.core.errors import FigureError
from medialedit.core.raster import trace_boundary
from medialedit.core.shape import normalize_figure
from tests.core._masks import (
    centres,
    clean_mask,
    components8,
    contour_length,
    ellipse_mask,
    holes4,
    letter_masks,
    rectangle_mask,
    topology_oracle,
)

# ---------------------------------------------------------------------------------------------- helpers


def assert_separates(mask: np.ndarray, b) -> None:
    """Every figure centre in the closed figure (bar the dropped ones), no background centre in the open
    interior (bar the filled ones), and the counts reported match exactly."""
    fig = b.figure
    assert fig.is_valid, shapely.is_valid_reason(fig)
    xs, ys = centres(mask.shape)
    covered = shapely.intersects_xy(fig, xs[mask], ys[mask])
    assert np.count_nonzero(~covered) == b.dropped_pixels
    inside = shapely.contains_xy(fig, xs[~mask], ys[~mask])
    assert np.count_nonzero(inside) == b.filled_pixels


def assert_well_formed(b) -> None:
    """Integer vertices, exteriors counter-clockwise and holes clockwise in (x, y) numbers, no repeated
    or collinear vertices, counts matching the geometry."""
    fig = b.figure
    assert fig.geom_type in ("Polygon", "MultiPolygon")
    parts = shapely.get_parts(fig)
    assert b.components == len(parts)
    assert b.holes == sum(len(p.interiors) for p in parts)
    for part in parts:
        for k, ring in enumerate([part.exterior, *part.interiors]):
            pts = np.asarray(ring.coords)[:-1]
            assert np.array_equal(pts, np.round(pts))
            area2 = np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1])
            assert (area2 > 0) if k == 0 else (area2 < 0)
            d1 = np.roll(pts, -1, axis=0) - pts
            d0 = pts - np.roll(pts, 1, axis=0)
            assert np.all(np.abs(d1).sum(axis=1) > 0)
            assert np.all(d0[:, 0] * d1[:, 1] - d0[:, 1] * d1[:, 0] != 0)
    assert shapely.equals(shapely.orient_polygons(fig), fig)


def assert_taut(mask: np.ndarray, b) -> None:
    """Local minimality: the polygon bends only around a point of the right colour, i.e. it turns towards
    the figure (convex) only at figure pixel centres and away from it (concave) only at background centres
    (those outside the image count as background). With separation, this makes it the shortest polygon
    in its corridor."""
    padded = np.pad(mask, 1)
    for part in shapely.get_parts(b.figure):
        for ring in [part.exterior, *part.interiors]:  # the figure lies on the left of each ring
            pts = np.asarray(ring.coords)[:-1].astype(int)
            d0 = pts - np.roll(pts, 1, axis=0)
            d1 = np.roll(pts, -1, axis=0) - pts
            turn = d0[:, 0] * d1[:, 1] - d0[:, 1] * d1[:, 0]
            black = padded[pts[:, 1] + 1, pts[:, 0] + 1]
            assert np.all(black[turn > 0]) and not np.any(black[turn < 0])


def hull_vertices(mask: np.ndarray) -> set[tuple[int, int]]:
    pts = np.argwhere(mask)[:, ::-1]
    return {tuple(p) for p in pts[ConvexHull(pts).vertices].tolist()}


def ring_vertices(ring) -> set[tuple[int, int]]:
    return {tuple(p) for p in np.asarray(ring.coords)[:-1].astype(int).tolist()}


def horse() -> np.ndarray:
    return ~data.horse().astype(bool)


# ---------------------------------------------------------------------------------------------- shapes


def _shapes() -> dict[str, np.ndarray]:
    shapes = {}
    for i, (cx, cy, r) in enumerate([(20, 20, 3.2), (30.3, 29.6, 17.5), (25, 26, 9.99)]):
        shapes[f"disc{i}"] = ellipse_mask((60, 60), cx, cy, r, r)
    for i, (a, b, ang) in enumerate([(22, 7, 0), (20, 9, 33), (15.5, 4.2, 71), (25, 12, 135)]):
        shapes[f"ellipse{i}"] = ellipse_mask((60, 60), 30.2, 29.7, a, b, ang)
    for i, (hw, hh, ang) in enumerate([(18, 6, 17), (12, 12, 45), (20, 3, 80), (14, 9, 121)]):
        shapes[f"rect{i}"] = rectangle_mask((60, 60), 30, 30.4, hw, hh, ang)
    for name, m in letter_masks(48).items():
        shapes[f"letter{name}"] = m
    shapes["blobs"] = data.binary_blobs(96, blob_size_fraction=0.2, volume_fraction=0.4, rng=3)
    shapes["horse"] = horse()
    several = np.zeros((64, 80), bool)
    several |= ellipse_mask(several.shape, 15, 15, 10, 6, 20)
    several |= rectangle_mask(several.shape, 55, 20, 12, 5, -30)
    several |= ellipse_mask(several.shape, 40, 48, 30, 12, 0) & ~ellipse_mask(several.shape, 40, 48, 20, 6, 0)
    several |= ellipse_mask(several.shape, 40, 48, 4, 3, 0)  # an island in the hole
    shapes["several"] = several
    return shapes


SHAPES = _shapes()


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_separation_and_form_on_shapes(name):
    mask = SHAPES[name]
    b = trace_boundary(mask)
    assert_separates(mask, b)
    assert_well_formed(b)
    assert_taut(mask, b)


@pytest.mark.parametrize("name", sorted(n for n in SHAPES if n != "blobs" and n != "horse"))
def test_nothing_dropped_or_filled_on_plain_shapes(name):
    b = trace_boundary(SHAPES[name])
    assert b.dropped_pixels == 0 and b.filled_pixels == 0


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_topology_matches_labels(name):
    mask = SHAPES[name]
    b = trace_boundary(mask)
    assert (b.components, b.holes, b.dropped_pixels, b.filled_pixels) == topology_oracle(mask)
    if name == "horse":
        # The horse has a one-pixel-wide straight crack of background (a zero-width hole): filled.
        assert b.filled_pixels > 0 and b.holes == holes4(mask) - 1
    else:
        assert b.components == components8(mask) and b.holes == holes4(mask)


def test_several_components_and_island():
    b = trace_boundary(SHAPES["several"])
    assert b.components == 4 and b.holes == 1
    assert b.figure.geom_type == "MultiPolygon"


def test_holes_go_to_their_own_components():
    """Two rings side by side, an island in the left ring's hole with a hole of its own: every hole must
    sit in the polygon of the component around it."""
    shape = (50, 90)
    m = np.zeros(shape, bool)
    for cx in (22, 66):
        m |= ellipse_mask(shape, cx, 25, 19, 19) & ~ellipse_mask(shape, cx, 25, 13, 13)
    m |= ellipse_mask(shape, 22, 25, 9, 9) & ~ellipse_mask(shape, 22, 25, 4, 4)
    b = trace_boundary(m)
    assert_separates(m, b)
    assert b.components == 3 and b.holes == 3
    assert sorted(len(p.interiors) for p in shapely.get_parts(b.figure)) == [1, 1, 1]
    assert normalize_figure(b.figure).equals(b.figure)


def test_horse_scaled_has_its_thin_hole():
    """Upsampled, the horse's one-pixel crack becomes a real hole; the figure scales with the mask."""
    m = horse()
    big = np.repeat(np.repeat(m, 3, axis=0), 3, axis=1)
    b = trace_boundary(big)
    assert_separates(big, b)
    assert b.filled_pixels == 0 and b.dropped_pixels == 0
    assert b.holes == holes4(big) >= 1
    assert b.components == components8(big)


# ---------------------------------------------------------------------------------------------- minimality


@pytest.mark.parametrize(
    "mask",
    [
        ellipse_mask((50, 50), 25, 25, 20, 20),
        ellipse_mask((50, 50), 24.3, 25.8, 3.1, 3.1),
        ellipse_mask((50, 50), 25, 25, 22, 6, 27),
        rectangle_mask((50, 50), 25, 25, 15, 4, 13),
        rectangle_mask((50, 50), 25.5, 24.5, 10, 10, 45),
        rectangle_mask((50, 50), 25, 25, 1.2, 15, 30),
    ],
)
def test_digitally_convex_object_is_its_hull(mask):
    b = trace_boundary(mask)
    assert b.figure.geom_type == "Polygon" and not b.figure.interiors
    assert ring_vertices(b.figure.exterior) == hull_vertices(mask)


def test_convex_hole_is_hull_of_hole_centres():
    outer = rectangle_mask((60, 60), 30, 30, 26, 26, 0)
    hole = ellipse_mask((60, 60), 29.6, 30.3, 14, 9, 35)
    b = trace_boundary(outer & ~hole)
    assert b.holes == 1
    assert ring_vertices(b.figure.interiors[0]) == hull_vertices(hole)
    assert ring_vertices(b.figure.exterior) == hull_vertices(outer)


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_perimeter_not_longer_than_marching_squares(name):
    mask = SHAPES[name]
    assert trace_boundary(mask).figure.length <= contour_length(mask) + 1e-9


# ---------------------------------------------------------------------------------------------- zero width


def test_isolated_pixels_and_lines_only_are_refused():
    m = np.zeros((10, 12), bool)
    m[2, 3] = True
    m[5, 2:10] = True  # horizontal line
    m[1:9, 11] = True  # vertical line
    with pytest.raises(FigureError, match="non-zero width"):
        trace_boundary(m)
    d = np.eye(9, dtype=bool)  # a diagonal line
    with pytest.raises(FigureError):
        trace_boundary(d)


def test_empty_and_bad_masks_are_refused():
    with pytest.raises(FigureError):
        trace_boundary(np.zeros((5, 5), bool))
    with pytest.raises(FigureError):
        trace_boundary(np.zeros((5, 5, 2), bool))


def test_zero_width_parts_are_dropped_and_counted():
    m = np.zeros((24, 30), bool)
    m[5:12, 3:10] = True
    m[2, 20] = True  # an isolated pixel
    m[6, 20:26] = True  # a free one-pixel line
    for i in range(5):
        m[14 + i, 20 + i] = True  # a free diagonal line
    b = trace_boundary(m)
    assert b.dropped_pixels == 1 + 6 + 5
    assert ring_vertices(b.figure.exterior) == {(3, 5), (9, 5), (9, 11), (3, 11)}
    assert_separates(m, b)


def test_line_sticking_out_sideways_keeps_a_sliver():
    """A one-pixel line leaving a side is not of zero width for the MPP: the white points beside its root
    are concave vertices, so the line stays as a thin triangle (nothing dropped)."""
    m = np.zeros((20, 30), bool)
    m[5:12, 3:10] = True
    m[8, 10:25] = True
    for i in range(6):
        m[12 + i, 10 + i] = True  # a diagonal spur, straight on from the square's corner
    b = trace_boundary(m)
    assert b.dropped_pixels == 0
    assert {(10, 7), (24, 8), (10, 9), (15, 17)} <= ring_vertices(b.figure.exterior)
    assert_separates(m, b)


def test_diagonal_link_is_a_neck_through_the_white_corners():
    """Two squares touching at a corner: the figure is 8-connected, and the minimal-perimeter polygon
    crosses the link at the two white points beside it (a neck of width sqrt(2), not zero)."""
    m = np.zeros((12, 12), bool)
    m[1:5, 1:5] = True
    m[5:9, 5:9] = True
    b = trace_boundary(m)
    assert b.components == 1 and b.dropped_pixels == 0
    assert ring_vertices(b.figure.exterior) == {(1, 1), (4, 1), (5, 4), (8, 5), (8, 8), (5, 8), (4, 5), (1, 4)}
    assert_separates(m, b)


def test_ring_closed_by_a_diagonal_link_opens_there():
    m = np.zeros((14, 14), bool)
    m[2:12, 2:12] = True
    m[5:9, 5:9] = False
    m[2:7, 2:7] = False  # opens the frame at its top-left corner ...
    m[2:6, 2:6] = False
    m[6, 6] = True  # ... and a single pixel closes it diagonally
    m[5, 6:9] = False
    m[6:9, 5] = False
    b = trace_boundary(m)
    assert_separates(m, b)
    assert_well_formed(b)


def test_pinhole_and_crack_are_filled_and_counted():
    m = rectangle_mask((30, 30), 15, 15, 10, 10, 0)
    m[10, 12] = False  # a pinhole
    m[15:21, 18] = False  # a vertical one-pixel crack (a zero-width hole)
    m[20, 5:9] = False  # a crack from the outside: its root's black neighbours make it a thin notch
    b = trace_boundary(m)
    assert b.holes == 0 and b.filled_pixels == 1 + 6
    assert ring_vertices(b.figure.exterior) == {(5, 5), (25, 5), (25, 25), (5, 25), (5, 21), (8, 20), (5, 19)}
    assert_separates(m, b)


def test_hole_of_real_width_is_kept():
    m = rectangle_mask((30, 30), 15, 15, 10, 10, 0)
    m[12:14, 12:16] = False  # two pixels high: not of zero width
    b = trace_boundary(m)
    assert b.holes == 1 and b.filled_pixels == 0
    assert ring_vertices(b.figure.interiors[0]) == {(12, 12), (15, 12), (15, 13), (12, 13)}


def test_one_pixel_image_border_figure():
    """A figure touching the image border all round still has its own ring (the border is background)."""
    m = np.ones((6, 7), bool)
    b = trace_boundary(m)
    assert ring_vertices(b.figure.exterior) == {(0, 0), (6, 0), (6, 5), (0, 5)}


# ---------------------------------------------------------------------------------------------- properties

_small = arrays(np.bool_, st.tuples(st.integers(1, 14), st.integers(1, 14)))


@given(_small)
def test_property_separation_on_any_mask(mask):
    try:
        b = trace_boundary(mask)
    except FigureError:
        # Nothing of non-zero width: no 2 x 2 block of figure, nothing of area.
        assert not (mask[:-1, :-1] & mask[1:, 1:] & (mask[:-1, 1:] | mask[1:, :-1])).any()
        return
    assert_separates(mask, b)
    assert_well_formed(b)
    assert_taut(mask, b)
    assert b.figure.length <= contour_length(mask) + 1e-9


@given(_small)
def test_property_topology_on_any_mask(mask):
    """Components, holes, dropped and filled pixels all follow from scipy's labels: only components (or
    holes) whose pixel centres are collinear have zero width."""
    components, holes, dropped, filled = topology_oracle(mask)
    if components == 0:
        with pytest.raises(FigureError):
            trace_boundary(mask)
        return
    b = trace_boundary(mask)
    assert (b.components, b.holes, b.dropped_pixels, b.filled_pixels) == (components, holes, dropped, filled)


@given(_small, st.integers(0, 7))
def test_property_lattice_symmetries(mask, k):
    """The rule is symmetric under the lattice's flips and quarter turns: so must the polygon be."""
    try:
        b = trace_boundary(mask)
    except FigureError:
        return
    h, w = mask.shape
    m2 = np.rot90(mask, k % 4)
    if k >= 4:
        m2 = m2[:, ::-1]
    b2 = trace_boundary(m2)

    def to_new(x, y):  # where a centre of `mask` lands in `m2`
        hh, ww = h, w
        for _ in range(k % 4):  # np.rot90: (row, col) -> (W - 1 - col, row)
            x, y = y, ww - 1 - x
            hh, ww = ww, hh
        if k >= 4:
            x = ww - 1 - x
        return x, y

    moved = shapely.transform(b.figure, lambda c: np.column_stack(to_new(c[:, 0], c[:, 1])))
    assert moved.symmetric_difference(b2.figure).area < 1e-9
    assert b2.dropped_pixels == b.dropped_pixels and b2.filled_pixels == b.filled_pixels


@given(arrays(np.bool_, st.tuples(st.integers(1, 8), st.integers(1, 8))), st.integers(2, 3))
def test_property_topology_on_clean_masks(small, factor):
    mask = clean_mask(small, factor)
    if not mask.any():
        return
    b = trace_boundary(mask)
    assert b.dropped_pixels == 0 and b.filled_pixels == 0
    assert b.components == components8(mask)
    assert b.holes == holes4(mask)
    assert_separates(mask, b)


@given(
    st.floats(8, 22), st.floats(8, 22), st.floats(1.0, 12), st.floats(1.0, 12), st.floats(0, 180),
    st.booleans(),
)
def test_property_convex_objects_are_hulls(cx, cy, a, b, angle, rect):
    shape = (31, 31)
    mask = rectangle_mask(shape, cx, cy, a, b, angle) if rect else ellipse_mask(shape, cx, cy, a, b, angle)
    pts = np.argwhere(mask)
    if len(pts) < 3 or np.linalg.matrix_rank(pts - pts[0]) < 2:
        return  # no area: nothing to compare
    result = trace_boundary(mask)
    if result.dropped_pixels:
        # A thin convex set (a digital segment with a spur) may lose its zero-width ends.
        assert_separates(mask, result)
        return
    assert ring_vertices(result.figure.exterior) == hull_vertices(mask)
