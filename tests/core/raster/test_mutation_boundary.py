"""Mutation-run tests of the boundary's Python glue (medialedit.core.raster.traced and .boundary).

With the native core built, the fused call answers for nearly every mask, and the Python steps after it (the
exact counts inside the boxes of what a path lost, the repair of touching rings, the pure path's arrays) are
reached by no test mask: these tests call them directly. Oracles: scipy's labels (``topology_oracle``),
shapely's point-in-polygon on every pixel centre, and areas known by construction.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from shapely.geometry import GeometryCollection, MultiPolygon, Polygon

from medialedit import _native
from medialedit.core.errors import FigureError
from medialedit.core.raster import boundary, lattice, trace_boundary
from medialedit.core.raster.traced import TracedLoops, trace_mask, traced_loops
from tests.core._masks import centres, topology_oracle

NO_AREA = (
    "the figure has no part of non-zero width (only isolated pixels or one-pixel lines); "
    "upsample the image to keep thin parts"
)
TIDY_NO_AREA = "the figure has no part of non-zero width; upsample the image to keep thin parts"


def _pure(fn, *args, **kwargs):
    """``fn`` on the pure path, the native core put back afterwards."""
    saved = _native.core
    _native.core = None
    try:
        return fn(*args, **kwargs)
    finally:
        _native.core = saved


def _lines_only() -> np.ndarray:
    m = np.zeros((9, 12), bool)
    m[1, 1] = True  # an isolated pixel
    m[4, 2:9] = True  # a free horizontal line
    m[6:9, 11] = True  # a free vertical line
    return m


def _specks() -> np.ndarray:
    """A square with two pinholes, three isolated pixels and a free four-pixel line."""
    m = np.zeros((30, 40), bool)
    m[3:20, 3:20] = True
    m[8, 8] = m[14, 15] = False  # pinholes
    m[25, 5] = m[2, 30] = m[27, 37] = True  # isolated pixels
    m[10, 26:30] = True  # a free line
    return m


def _corridors(mask: np.ndarray):
    pixels = np.ascontiguousarray(mask.astype(np.uint8))
    bflat, wflat, table = lattice.mask_corridor_table(pixels)
    return pixels, bflat, wflat, table, mask.shape[1] + 2


def _brute_counts(mask: np.ndarray, figure) -> tuple[int, int]:
    """(figure centres the closed figure misses, background centres in its open interior), pixel by pixel."""
    xs, ys = centres(mask.shape)
    dropped = int(np.count_nonzero(~shapely.intersects_xy(figure, xs[mask], ys[mask])))
    filled = int(np.count_nonzero(shapely.contains_xy(figure, xs[~mask], ys[~mask])))
    return dropped, filled


# ------------------------------------------------------------------------------------ traced.py


def test_pure_loops_are_int64_arrays_even_without_loops_or_boxes():
    """The documented dtypes and shapes of TracedLoops on the pure path, including the empty cases."""
    pixels, bflat, wflat, table, wp = _corridors(_lines_only())
    traced = _pure(boundary._corridor_rings, bflat, wflat, wp, table)[0]
    assert traced.owner is None
    assert traced.points.shape == (0, 2) and traced.points.dtype == np.int64
    assert traced.sign.shape == (0,) and traced.sign.dtype == np.int64
    assert traced.offsets.tolist() == [0]
    assert traced.boxes.dtype == np.int64 and traced.boxes.shape[1:] == (4,) and len(traced.boxes) >= 1
    square = np.zeros((6, 6), bool)
    square[1:5, 1:5] = True
    pixels, bflat, wflat, table, wp = _corridors(square)
    traced = _pure(boundary._corridor_rings, bflat, wflat, wp, table)[0]
    assert traced.points.dtype == np.int64 and traced.sign.dtype == np.int64 and traced.sign.tolist() == [1]
    assert {tuple(p) for p in traced.points.tolist()} == {(1, 1), (4, 1), (4, 4), (1, 4)}
    assert traced.boxes.shape == (0, 4) and traced.boxes.dtype == np.int64


def test_loops_with_an_ownerless_hole_are_not_certified():
    """A hole whose white point lies in no outer loop has no owner: the loops get no certificate, so that GEOS
    and the overlays decide instead."""
    if _native.core is None:
        pytest.skip("only the native core certifies")
    rings = [[(0, 0), (20, 0), (20, 20), (0, 20)], [(2, 2), (2, 18), (18, 18), (18, 2)],
             [(5, 5), (15, 5), (15, 15), (5, 15)], [(7, 7), (7, 13), (13, 13), (13, 7)]]
    pts = np.array([p for r in rings for p in r], dtype=np.int64)
    offsets = np.array([0, 4, 8, 12, 16], dtype=np.int64)
    white = np.array([(-1, 0), (3, 3), (4, 4), (8, 8)], dtype=np.int64)
    assert traced_loops((pts, offsets), white).owner.tolist() == [-1, 0, -1, 2]
    white[3] = (30, 30)
    assert traced_loops((pts, offsets), white).owner is None


def test_figure_of_uncertified_loops_is_refused():
    square = np.array([(0, 0), (4, 0), (4, 4), (0, 4)], dtype=np.int64)
    one = np.ones(1, dtype=np.int64)
    uncertified = TracedLoops(square, np.array([0, 4]), one * 0, one, np.zeros((0, 4), np.int64), one[:0], None)
    with pytest.raises(ValueError, match="^only certified loops make polygons as they are$"):
        uncertified.figure()
    certified = TracedLoops(square, np.array([0, 4]), one * 0, one, np.zeros((0, 4), np.int64), one[:0], -one)
    with pytest.raises(ValueError, match="^only certified loops make polygons as they are$"):
        _pure(certified.figure)


def test_fused_call_hands_over_its_loops_when_it_cannot_answer():
    """Nothing of area: no QuickFigure, and the loops traced (none of area) come
    along (boxes of what was lost), so that the Python steps need not trace again."""
    if _native.core is None:
        pytest.skip("no fused call on the pure path")
    answer = trace_mask(np.ascontiguousarray(_lines_only().astype(np.uint8)), 1000)
    assert isinstance(answer, tuple) and len(answer) == 4
    loops = answer[3]
    assert isinstance(loops, TracedLoops)
    assert loops.sign.size == 0 and loops.boxes.shape[1:] == (4,) and len(loops.boxes) >= 1


# ------------------------------------------------------------------------------------ messages


def test_refusals_say_exactly_what_is_wrong():
    with pytest.raises(FigureError, match=r"^a figure mask must be two-dimensional, not of shape \(2, 2, 2\)$"):
        trace_boundary(np.ones((2, 2, 2), bool))
    for run in (trace_boundary, lambda m: _pure(trace_boundary, m)):
        with pytest.raises(FigureError) as err:
            run(_lines_only())
        assert str(err.value) == NO_AREA


# ------------------------------------------------------------------------------------ exact counts


def test_exact_counts_over_every_corridor_point_match_the_labels():
    mask = _specks()
    figure = trace_boundary(mask).figure
    _, bflat, wflat, table, wp = _corridors(mask)
    _, _, dropped, filled = topology_oracle(mask)
    assert (dropped, filled) == (3 + 4, 2)
    assert boundary._count_exact(figure, bflat, wflat, [(0, len(bflat), None)], wp) == (dropped, filled)
    half = len(bflat) // 2  # two ranges overlapping nowhere give the same distinct points
    ranges = [(0, half, None), (half, len(bflat), None)]
    assert boundary._count_exact(figure, bflat, wflat, ranges, wp) == (dropped, filled)
    assert boundary._count_exact(figure, bflat, wflat, [], wp) == (0, 0)


def test_exact_counts_look_only_inside_the_boxes_up_to_64_of_them():
    """Boxes are closed and in image coordinates: a box of one pixel counts that pixel alone; with more than
    64 boxes every point of the range is counted (filtering would cost more)."""
    mask = _specks()
    figure = trace_boundary(mask).figure
    _, bflat, wflat, table, wp = _corridors(mask)
    far = [(100 + i, 100, 100 + i, 100) for i in range(62)]
    one_each = [(5, 25, 5, 25), (8, 8, 8, 8)]  # the isolated pixel at (5, 25), the pinhole at (8, 8)
    for boxes in (one_each, one_each + far, far + one_each, [one_each[0], *far, one_each[1]]):
        assert boundary._count_exact(figure, bflat, wflat, [(0, len(bflat), boxes)], wp) == (1, 1)
    line = [(26, 10, 29, 10)]  # the free line's four pixels
    assert boundary._count_exact(figure, bflat, wflat, [(0, len(bflat), line)], wp) == (4, 0)
    end = [(26, 10, 26, 10)]  # its first pixel alone, not its row
    assert boundary._count_exact(figure, bflat, wflat, [(0, len(bflat), end)], wp) == (1, 0)
    many = one_each + far + [(100, 101, 100, 101)]
    assert len(many) == 65
    assert boundary._count_exact(figure, bflat, wflat, [(0, len(bflat), many)], wp) == (7, 2)


def _cut_corner(traced: TracedLoops, corner: tuple[int, int]) -> TracedLoops:
    """The loops with one outer loop's vertex ``corner`` cut off (one lattice step along each side), and a box
    of that pixel and its right neighbour on its path: as if the path had lost that pixel, the certificate
    dropped."""
    loops = [traced.loop(i).tolist() for i in range(len(traced.sign))]
    i = next(k for k, q in enumerate(loops) if list(corner) in q)
    q = loops[i]
    j = q.index(list(corner))
    p, prev, nxt = np.array(corner), np.array(q[j - 1]), np.array(q[(j + 1) % len(q)])
    q[j : j + 1] = [(p + np.sign(prev - p)).tolist(), (p + np.sign(nxt - p)).tolist()]
    points = np.array([v for r in loops for v in r], dtype=np.int64)
    offsets = np.concatenate(([0], np.cumsum([len(r) for r in loops]))).astype(np.int64)
    box_path = np.append(traced.box_path, traced.path[i])
    box = [corner[0], corner[1], corner[0] + 1, corner[1]]  # with a neighbour on the lattice
    boxes = np.vstack([traced.boxes, [box]]).astype(np.int64)
    order = np.argsort(box_path, kind="stable")
    return TracedLoops(points, offsets, traced.path, traced.sign, boxes[order], box_path[order], None)


def test_a_pixel_lost_beside_a_loop_is_counted_with_the_whole_ones():
    """A path that kept a loop but lost a pixel (its box on that path) adds that pixel to the dropped count of
    the zero-width paths: the count checked pixel by pixel against the figure."""
    mask = np.zeros((12, 16), bool)
    mask[2:10, 2:10] = True
    mask[5, 13] = True  # an isolated pixel: a whole path dropped
    mask[5, 5] = False  # a pinhole: a whole hole filled
    pixels, bflat, wflat, table, wp = _corridors(mask)
    traced = boundary._corridor_rings(bflat, wflat, wp, table)[0]
    got = boundary._stepwise_boundary(pixels, bflat, wflat, table, _cut_corner(traced, (2, 2)), 1000)
    assert not got.figure.covers(shapely.Point(2, 2)) and got.figure.covers(shapely.Point(3, 2))
    assert (got.dropped_pixels, got.filled_pixels) == _brute_counts(mask, got.figure) == (2, 1)
    assert (got.components, got.holes, got.holes_filled) == (1, 0, 0)


# ------------------------------------------------------------------------------------ repairs


def _loop(points) -> tuple[np.ndarray, int, int]:
    return np.array(points, dtype=np.int64), 0, 0


def test_a_hole_along_its_outer_ring_is_cut_out_by_an_overlay():
    """A hole sharing a stretch of side with its outer loop: not valid as it is, so the figure is the outer
    polygon minus the hole, back on the lattice, oriented, without collinear vertices."""
    shell = _loop([(0, 0), (6, 0), (6, 6), (0, 6)])
    hole = _loop([(0, 1), (0, 4), (3, 4), (3, 1)][::-1])
    assert not Polygon(shell[0], [hole[0]]).is_valid
    figure, repaired = boundary._assemble([shell], [hole], np.zeros((9, 9), np.uint8), split=False)
    assert repaired and figure.geom_type == "Polygon" and figure.is_valid and not figure.interiors
    expected = Polygon([(0, 0), (6, 0), (6, 6), (0, 6), (0, 4), (3, 4), (3, 1), (0, 1)])
    assert figure.area == 36 - 9 and figure.symmetric_difference(expected).area == 0
    assert len(figure.exterior.coords) - 1 == 8 and figure.exterior.is_ccw


def test_outer_loops_sharing_a_side_are_joined():
    """Two valid polygons along one segment make an invalid MultiPolygon: their union, tidied, is one
    rectangle (the two vertices in the middle of its sides removed)."""
    left = _loop([(0, 0), (3, 0), (3, 3), (0, 3)])
    right = _loop([(3, 0), (6, 0), (6, 3), (3, 3)])
    figure, repaired = boundary._assemble([left, right], [], np.zeros((6, 9), np.uint8), split=False)
    assert repaired and figure.geom_type == "Polygon"
    assert sorted(map(tuple, np.asarray(figure.exterior.coords)[:-1].tolist())) == [
        (0.0, 0.0), (0.0, 3.0), (6.0, 0.0), (6.0, 3.0)
    ]


def test_valid_loops_are_left_as_they_are():
    shell = _loop([(0, 0), (6, 0), (6, 6), (0, 6)])
    hole = _loop([(2, 2), (2, 4), (4, 4), (4, 2)])
    figure, repaired = boundary._assemble([shell], [hole], np.zeros((9, 9), np.uint8), split=False)
    assert not repaired and figure.equals_exact(Polygon(shell[0], [hole[0]]), 0.0)


def test_tidy_rounds_cleans_orients_and_drops_what_has_no_area():
    sliver = Polygon([(20, 0), (25, 0), (25, 1e-7)])  # no area once on the lattice
    square_cw = Polygon([(0, 0), (0, 4), (2, 4.0000001), (4, 4), (4, 0)], [[(1, 1), (2, 1), (1, 2)],
                                                                           [(3, 3), (3.2, 3), (3.1, 3)]])
    other = Polygon([(10, 0), (13, 0), (13, 3), (10, 3)])
    triangle = Polygon([(30, 0), (33, 0), (30, 3)])
    tidy = boundary._tidy(GeometryCollection([sliver, square_cw, other, triangle]))
    assert tidy.geom_type == "MultiPolygon" and len(tidy.geoms) == 3
    first, second, third = tidy.geoms
    assert third.equals_exact(triangle, 0.0)
    assert np.asarray(first.exterior.coords).tolist() == [[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]]
    assert len(first.interiors) == 1 and len(first.interiors[0].coords) == 4  # the triangle kept, clockwise
    assert not first.interiors[0].is_ccw and first.exterior.is_ccw
    assert second.equals_exact(other, 0.0)
    alone = boundary._tidy(MultiPolygon([Polygon([(0, 0), (1e-7, 3), (0, 3)]), other]))
    assert alone.geom_type == "Polygon" and alone.equals_exact(other, 0.0)
    with pytest.raises(FigureError) as err:
        boundary._tidy(MultiPolygon([sliver]))
    assert str(err.value) == TIDY_NO_AREA


def test_pixels_lost_beside_two_loops_are_counted_in_their_own_corridors():
    """Boxes on two paths: each range of portals is checked against its own path's boxes."""
    mask = np.zeros((12, 24), bool)
    mask[2:10, 2:10] = True
    mask[2:10, 13:21] = True
    pixels, bflat, wflat, table, wp = _corridors(mask)
    traced = boundary._corridor_rings(bflat, wflat, wp, table)[0]
    cut = _cut_corner(_cut_corner(_cut_corner(traced, (2, 2)), (20, 9)), (9, 9))  # boxes 2 + 1 on the paths
    got = boundary._stepwise_boundary(pixels, bflat, wflat, table, cut, 1000)
    assert (got.dropped_pixels, got.filled_pixels) == _brute_counts(mask, got.figure) == (3, 0)
    assert (got.components, got.holes) == (2, 0)


def test_a_repaired_figure_is_counted_over_every_corridor_point():
    """A hole loop laid along the outer loop's one-pixel wall (as a path touching another would give): the
    overlay cuts the wall open there, and the black point left outside is counted, pixel by pixel."""
    mask = np.zeros((10, 10), bool)
    mask[1:9, 1:9] = True
    mask[3:6, 2:7] = False  # the left wall is one pixel wide
    pixels, bflat, wflat, table, wp = _corridors(mask)
    traced = boundary._corridor_rings(bflat, wflat, wp, table)[0]
    hole = next(i for i in range(len(traced.sign)) if traced.sign[i] < 0)
    loops = [traced.loop(i) for i in range(len(traced.sign))]
    moved = loops[hole].copy()
    moved[moved[:, 0] == 2, 0] = 1
    loops[hole] = moved
    fake = TracedLoops(np.vstack(loops), traced.offsets, traced.path, traced.sign, traced.boxes, traced.box_path,
                       None)
    got = boundary._stepwise_boundary(pixels, bflat, wflat, table, fake, 1000)
    assert got.figure.is_valid and not got.figure.covers(shapely.Point(1, 4))
    assert (got.dropped_pixels, got.filled_pixels) == _brute_counts(mask, got.figure) == (1, 0)


def test_thin_walled_holes_are_certified_by_their_own_white_point():
    """A 2 x 2 hole in a ring of one-pixel walls: its white point (image coordinates) lies strictly inside the
    outer loop, while a point one or two pixels off would lie on it (no certificate)."""
    if _native.core is None:
        pytest.skip("only the native core certifies")
    mask = np.zeros((6, 6), bool)
    mask[1:5, 1:5] = True
    mask[2:4, 2:4] = False
    _, bflat, wflat, table, wp = _corridors(mask)
    traced = boundary._corridor_rings(bflat, wflat, wp, table)[0]
    assert traced.owner is not None and traced.owner.tolist() == [-1, 0]
