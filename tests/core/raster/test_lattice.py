"""The pixel lattice (medialedit.core.raster.lattice): portals, corridor walks and the funnel's shortest closed
path on tiny masks, and the ring clean-up that follows.

Oracles: brute-force portal lists, scipy's ConvexHull (the minimal-perimeter polygon of a digitally convex set
is the hull of its pixel centres), shapely areas, and the polylines through the corridor's own portal ends
(closed paths inside the corridor, so never shorter than the shortest one).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial import ConvexHull

from medialedit.core.raster import lattice
from medialedit.core.raster import loops as ring_loops_module


def _pad(mask: np.ndarray) -> np.ndarray:
    padded = np.zeros((mask.shape[0] + 2, mask.shape[1] + 2), dtype=np.uint8)
    padded[1:-1, 1:-1] = mask
    return padded


def _corridors(mask: np.ndarray):
    """Every corridor of the mask as (outer, black ends, white ends) in image (x, y), as the boundary stage walks
    them: from the first unseen horizontal portal in raster order."""
    padded = _pad(mask)
    wp = padded.shape[1]
    pix = memoryview(padded.reshape(-1))
    seen: set[int] = set()
    out = []
    for s in lattice.horizontal_portals(padded).tolist():
        if s in seen:
            continue
        outer = pix[s + 1] == 1
        b, w = (s + 1, s) if outer else (s, s + 1)
        bs: list[int] = []
        ws: list[int] = []
        lattice.walk_corridor(pix, wp, b, w, seen, bs, ws)
        by, bx = np.divmod(np.asarray(bs), wp)
        wy, wx = np.divmod(np.asarray(ws), wp)
        out.append((bool(outer), np.column_stack([bx - 1, by - 1]), np.column_stack([wx - 1, wy - 1]), bs, ws, pix))
    return out


def _path(outer, black, white) -> list[tuple[int, int]]:
    bx, by = black[:, 0].tolist(), black[:, 1].tolist()
    wx, wy = white[:, 0].tolist(), white[:, 1].tolist()
    return lattice.shortest_closed_path(bx, by, wx, wy, outer)


def _length(ring) -> float:
    r = np.asarray(ring, dtype=float)
    return float(np.hypot(*(np.roll(r, -1, axis=0) - r).T).sum()) if len(r) > 1 else 0.0


# ------------------------------------------------------------------------------------------ portals


@given(arrays(np.bool_, st.tuples(st.integers(1, 7), st.integers(1, 7))))
def test_horizontal_portals_are_the_two_coloured_edges_in_raster_order(mask):
    padded = _pad(mask)
    wp = padded.shape[1]
    expected = [r * wp + c for r in range(padded.shape[0]) for c in range(wp - 1) if padded[r, c] != padded[r, c + 1]]
    assert lattice.horizontal_portals(padded).tolist() == expected


@given(arrays(np.bool_, st.tuples(st.integers(1, 7), st.integers(1, 7))))
def test_corridor_walks_are_closed_chains_of_portals(mask):
    padded = _pad(mask)
    wp = padded.shape[1]
    steps = {1, -1, wp, -wp, wp + 1, -(wp + 1), wp - 1, -(wp - 1)}
    every = set()
    for _, _, _, bs, ws, pix in _corridors(mask):
        assert len(bs) == len(ws) >= 3
        for i, (b, w) in enumerate(zip(bs, ws, strict=True)):
            assert pix[b] == 1 and pix[w] == 0 and (w - b) in steps
            nb, nw = bs[(i + 1) % len(bs)], ws[(i + 1) % len(ws)]
            # the next portal shares one end with this one (they are two sides of one triangle)
            assert (nb == b) != (nw == w)
            assert (b, w) not in every  # each portal in one corridor, once
            every.add((b, w))
    # every two-coloured axis edge of the lattice is a portal of some corridor
    flat = padded.reshape(-1)
    for k in range(len(flat)):
        for d in (1, wp):
            if k + d < len(flat) and (d == wp or (k + 1) % wp) and flat[k] != flat[k + d]:
                pair = (k, k + d) if flat[k] else (k + d, k)
                assert pair in every


def test_a_single_pixel_has_one_corridor_of_six_portals_and_no_area():
    mask = np.zeros((3, 3), dtype=bool)
    mask[1, 1] = True
    (corridor,) = _corridors(mask)
    outer, black, white, *_ = corridor
    assert outer and len(black) == 6
    assert np.all(black == (1, 1))  # all portals leave the one black point
    # its axis neighbours and the two "\" diagonal neighbours
    assert {tuple(p) for p in white.tolist()} == {(0, 1), (2, 1), (1, 0), (1, 2), (0, 0), (2, 2)}
    assert _path(outer, black, white) == [(1, 1)]
    ((loops, lost),) = ring_loops_module.ring_loops([[(1, 1)]])
    assert loops == [] and lost == [(1, 1, 1, 1)]


def test_a_checkerboard_pair_is_joined_on_its_black_diagonal():
    # black on the "/" pair: the square is split by "/" so the figure stays 8-connected (one corridor)
    mask = np.array([[0, 1], [1, 0]], dtype=bool)
    outers = [c for c in _corridors(mask) if c[0]]
    assert len(outers) == 1 and len(_corridors(mask)) == 1
    assert {tuple(p) for p in outers[0][1].tolist()} == {(1, 0), (0, 1)}
    mask = np.array([[1, 0], [0, 1]], dtype=bool)  # on the "\" pair
    assert len(_corridors(mask)) == 1


# ------------------------------------------------------------------------------------- shortest paths


@pytest.mark.parametrize(
    "rows, cols, expected",
    [
        (3, 3, [(0, 0), (2, 0), (2, 2), (0, 2)]),
        (2, 5, [(0, 0), (4, 0), (4, 1), (0, 1)]),
    ],
)
def test_a_block_gives_the_rectangle_of_its_centres(rows, cols, expected):
    mask = np.ones((rows, cols), dtype=bool)
    ((outer, black, white, *_),) = _corridors(mask)
    path = _path(outer, black, white)
    ring = ring_loops_module.ring_loops([path])[0][0]
    assert len(ring) == 1
    assert sorted(ring[0]) == sorted(expected)
    assert ring_loops_module.signed_area2(ring[0]) == 2 * (rows - 1) * (cols - 1)


def _disk(n: int, cx: float, cy: float, a: float, b: float, angle: float) -> np.ndarray:
    yy, xx = np.mgrid[0:n, 0:n]
    c, s = math.cos(angle), math.sin(angle)
    u = (xx - cx) * c + (yy - cy) * s
    v = -(xx - cx) * s + (yy - cy) * c
    return (u / a) ** 2 + (v / b) ** 2 <= 1.0


@given(st.floats(6, 10), st.floats(6, 10), st.floats(1.5, 5), st.floats(1.5, 5), st.floats(0, math.pi))
def test_a_convex_blob_gives_the_hull_of_its_pixel_centres(cx, cy, a, b, angle):
    mask = _disk(17, cx, cy, a, b, angle)
    ys, xs = np.nonzero(mask)
    pts = np.column_stack([xs, ys])
    hull = ConvexHull(pts)
    corridors = _corridors(mask)
    outers = [c for c in corridors if c[0]]
    if len(outers) != 1 or len(corridors) != 1:
        return  # a sampled ellipse is not always digitally convex; the hull claim is for those that are
    outer, black, white, *_ = outers[0]
    loops = ring_loops_module.ring_loops([_path(outer, black, white)])[0][0]
    assert len(loops) == 1
    ring = loops[0]
    assert set(ring) == {tuple(p) for p in pts[hull.vertices].tolist()}
    assert ring_loops_module.signed_area2(ring) == pytest.approx(2 * hull.volume, abs=1e-9)  # counter-clockwise
    assert _length(ring) == pytest.approx(hull.area, rel=1e-12)


def test_a_convex_hole_gives_the_hull_of_its_white_centres_clockwise():
    mask = np.ones((9, 11), dtype=bool)
    mask[3:6, 2:8] = False  # a 3 x 6 hole
    corridors = _corridors(mask)
    (hole,) = [c for c in corridors if not c[0]]
    path = _path(*hole[:3])
    ring = ring_loops_module.ring_loops([path])[0][0][0]
    assert sorted(ring) == sorted([(2, 3), (7, 3), (7, 5), (2, 5)])
    assert ring_loops_module.signed_area2(ring) == -2 * 5 * 2


@given(arrays(np.bool_, st.tuples(st.integers(2, 7), st.integers(2, 7))))
def test_the_shortest_path_is_never_longer_than_either_side_of_its_corridor(mask):
    for outer, black, white, *_ in _corridors(mask):
        path = _path(outer, black, white)
        ends = {tuple(p) for p in np.vstack([black, white]).tolist()}
        assert set(path) <= ends  # the funnel turns only at portal ends
        start = tuple(black[0]) if outer else tuple(white[0])
        assert path[0] == start
        assert _length(path) <= _length(black) + 1e-9
        assert _length(path) <= _length(white) + 1e-9


def test_the_funnel_pulls_a_staircase_straight():
    # a diagonal staircase band: its minimal-perimeter polygon has the two long straight sides of the band
    mask = np.zeros((8, 8), dtype=bool)
    for i in range(8):
        mask[i, max(0, i - 1) : i + 2] = True
    ((outer, black, white, *_),) = _corridors(mask)
    path = _path(outer, black, white)
    (ring,), _ = ring_loops_module.ring_loops([path])[0]
    assert sorted(ring) == sorted([(0, 0), (1, 0), (7, 6), (7, 7), (6, 7), (0, 1)])
    assert _length(ring) <= _length(white) - 1.0
    poly = shapely.Polygon(ring)
    centres = shapely.points(np.column_stack(np.nonzero(mask)[::-1]))
    assert poly.is_valid and shapely.covers(poly, centres).all()


# ------------------------------------------------------------------------------------------- cleaning


def test_collinear_vertices_go_without_a_box():
    ((loops, lost),) = ring_loops_module.ring_loops([[(0, 0), (2, 0), (4, 0), (4, 4), (2, 4), (0, 4), (0, 2)]])
    assert [sorted(r) for r in loops] == [sorted([(0, 0), (4, 0), (4, 4), (0, 4)])]
    assert lost == []


def test_a_spike_goes_with_a_box_around_it():
    ((loops, lost),) = ring_loops_module.ring_loops([[(0, 0), (4, 0), (4, 4), (4, 7), (4, 4), (0, 4)]])
    assert [sorted(r) for r in loops] == [sorted([(0, 0), (4, 0), (4, 4), (0, 4)])]
    assert len(lost) >= 1 and all(b[0] <= 4 <= b[2] and b[1] <= 4 and b[3] >= 7 for b in lost)


def test_a_ring_without_area_has_no_loop():
    # (the boundary stage drops or fills such a corridor whole; any box given stays on the ring's line)
    ((loops, lost),) = ring_loops_module.ring_loops([[(1, 1), (3, 1), (5, 1), (3, 1)]])
    assert loops == []
    assert all(1 <= b[0] <= b[2] <= 5 and b[1] == b[3] == 1 for b in lost)


def test_a_ring_touching_itself_splits_into_two_loops_and_boxes_the_pinch():
    eight = [(0, 0), (2, 0), (2, 2), (4, 2), (4, 4), (2, 4), (2, 2), (0, 2)]
    parts = ring_loops_module.split_loops(eight)
    assert sorted(sorted(p) for p in parts) == [sorted([(0, 0), (2, 0), (2, 2), (0, 2)]),
                                                 sorted([(2, 2), (4, 2), (4, 4), (2, 4)])]
    ((loops, lost),) = ring_loops_module.ring_loops([eight])
    assert len(loops) == 2 and (2, 2, 2, 2) in lost
    assert sum(ring_loops_module.signed_area2(r) for r in loops) == 2 * 8


def test_split_loops_leaves_a_simple_ring_alone():
    ring = [(0, 0), (3, 0), (3, 3), (0, 3)]
    assert ring_loops_module.split_loops(ring) == [ring]


@given(st.lists(st.tuples(st.integers(-2**40, 2**40), st.integers(-2**40, 2**40)), min_size=3, max_size=9,
                unique=True))
def test_signed_area_is_exact_and_oriented(points):
    twice = ring_loops_module.signed_area2(points)
    assert isinstance(twice, int)
    assert ring_loops_module.signed_area2(points[::-1]) == -twice
    exact = sum(points[i - 1][0] * points[i][1] - points[i][0] * points[i - 1][1] for i in range(len(points)))
    assert twice == exact
    ring = shapely.LinearRing(points)
    if ring.is_valid:
        assert math.copysign(1, twice) == (1 if ring.is_ccw else -1) or twice == 0
