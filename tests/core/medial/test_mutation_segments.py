"""The segment input (medialedit.core.medial.segments), pinned down for the mutation run of docs/testing.md.

Oracles: exact shoelace sums in Python integers, shapely (ring orientation, figure equality, segment
intersections), and brute force over every pair of segments. The pure path (shapely's STRtree for the candidate
pairs) runs here as well as the native one.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from medialedit import _native
from medialedit.core.errors import FigureError
from medialedit.core.medial import prepare_input, segment_problems
from medialedit.core.medial.segment_checks import MAX_SCALED
from medialedit.core.medial.segments import _ring_area2, _rings_orientation


@pytest.fixture(params=["native", "pure"])
def path(request, monkeypatch):
    """Both paths of the candidate pairs: the native core when built, and shapely's STRtree."""
    if request.param == "pure":
        monkeypatch.setattr(_native, "core", None)
    elif _native.core is None:
        pytest.skip("the native core is not built")
    return request.param


def _exact_area2(ring: list[tuple[int, int]]) -> int:
    """Twice the signed area of an integer ring, in Python integers (the oracle)."""
    return sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(ring, ring[1:] + ring[:1], strict=True))


def _sign(v: int) -> int:
    return (v > 0) - (v < 0)


_big = st.integers(-MAX_SCALED, MAX_SCALED)
_small = st.integers(-6, 6)
_rings = st.lists(
    st.one_of(st.lists(st.tuples(_big, _big), max_size=7), st.lists(st.tuples(_small, _small), max_size=7)),
    min_size=1, max_size=5,
)


@given(_rings, st.lists(st.tuples(_big, _big), min_size=1, max_size=4))
def test_ring_orientations_are_the_exact_shoelace_signs(rings, last):
    rings = [*rings, last]  # a trailing empty ring would index past the points (unreachable from prepare_input)
    pts = np.array([p for r in rings for p in r], dtype=np.int64).reshape(-1, 2)
    offsets = np.concatenate(([0], np.cumsum([len(r) for r in rings]))).astype(np.int64)
    got = _rings_orientation(pts, offsets)
    assert got.tolist() == [_sign(_exact_area2(r)) if len(r) else 0 for r in rings]
    for r in rings:
        if len(r):
            assert _ring_area2(np.array(r, dtype=np.int64)) == _exact_area2(r)


def test_orientation_of_rings_too_large_for_int64_sums():
    m = MAX_SCALED
    square = [(-m, -m), (m, -m), (m, m), (-m, m)]  # twice its area is about 2**63: int64 would wrap
    assert _exact_area2(square) > 2**63 - 2**40
    rings = [square, square[::-1], [(0, 0), (1, 0), (0, 1)], [], [(5, 5)], [(0, 0), (3, 3)]]
    pts = np.array([p for r in rings for p in r], dtype=np.int64)
    offsets = np.concatenate(([0], np.cumsum([len(r) for r in rings])))
    assert _rings_orientation(pts, offsets).tolist() == [1, -1, 1, 0, 0, 0]
    # the smallest area first (twice the area 1), and no points at all
    assert _rings_orientation(np.array([[0, 0], [1, 0], [0, 1]]), np.array([0, 3])).tolist() == [1]
    assert _rings_orientation(np.zeros((0, 2), np.int64), np.array([0, 0])).tolist() == [0]


def _ring_coords(inp, r: int) -> list[tuple[int, int]]:
    """The ring's vertices in segment order (following ``next``)."""
    first = int(np.flatnonzero(inp.ring == r)[0])
    out, k = [], first
    while True:
        out.append(tuple(int(c) for c in inp.vertices[k]))
        k = int(inp.next[k])
        if k == first:
            return out


def _check_rings(inp, figure) -> None:
    """Exteriors counter-clockwise and holes clockwise (in (x, y) numbers), each ring closed by ``next``, its
    polygon number shared, and the figure rebuilt from the rings equal to ``figure``."""
    polys = []
    for k in range(int(inp.polygon.max()) + 1):
        rings = sorted(set(inp.ring[inp.polygon == k].tolist()))
        assert rings == list(range(rings[0], rings[0] + len(rings)))  # the rings of a polygon are consecutive
        coords = [_ring_coords(inp, r) for r in rings]
        assert _exact_area2(coords[0]) > 0 and all(_exact_area2(c) < 0 for c in coords[1:])
        polys.append(shapely.Polygon(np.array(coords[0]) / inp.scale, [np.array(c) / inp.scale for c in coords[1:]]))
    rebuilt = shapely.union_all(polys)
    assert shapely.symmetric_difference(rebuilt, figure).area == 0
    assert len(set(map(int, inp.next))) == inp.n  # next is a permutation


def test_huge_integer_figure_keeps_its_orientation(path):
    m = MAX_SCALED
    hole = [(-m // 2, -m // 2), (-m // 2, m // 2), (m // 2, m // 2), (m // 2, -m // 2)]
    fig = shapely.Polygon([(-m, -m), (m, -m), (m, m), (-m, m)], [hole])
    inp = prepare_input(fig)
    assert inp.scale == 1.0 and inp.n == 8
    _check_rings(inp, fig)
    a, b = inp.segments()
    assert segment_problems(a, b) == []


def test_rings_are_reoriented_renumbered_and_closed(path):
    cw_exterior = [(0, 0), (0, 20), (20, 20), (20, 0)]
    ccw_hole = [(5, 5), (10, 5), (10, 10), (5, 10)]
    second = shapely.Polygon([(30, 0), (40, 0), (40, 10), (30, 10)])
    fig = shapely.MultiPolygon([shapely.Polygon(cw_exterior, [ccw_hole]), second])
    inp = prepare_input(fig)
    assert all(getattr(inp, k).dtype == np.int64 for k in ("vertices", "next", "ring", "polygon"))
    assert inp.polygon.tolist() == [0] * 8 + [1] * 4
    assert inp.ring.tolist() == [0] * 4 + [1] * 4 + [2] * 4
    _check_rings(inp, fig)
    # sites: the segments, then the point sites at their starts
    sites = inp.sites()
    a, b = inp.segments()
    assert sites.dtype == np.float64 and sites.shape == (2 * inp.n, 4)
    assert np.array_equal(sites[: inp.n], np.hstack([a, b])) and np.array_equal(sites[inp.n :], np.hstack([a, a]))


def test_sides_touched_twice_are_split_in_order(path):
    # two holes touch the exterior's left side, and a third touches the first hole's corner-free side
    holes = [[(0, 4), (5, 2), (5, 6)], [(0, 12), (5, 10), (5, 14)]]
    fig = shapely.Polygon([(0, 0), (20, 0), (20, 20), (0, 20)], holes)
    assert fig.is_valid
    inp = prepare_input(fig)
    a, b = inp.segments()
    assert segment_problems(a, b) == []
    _check_rings(inp, fig)
    assert inp.n == 4 + 2 + 6
    # the left side now runs (0, 20) -> (0, 12) -> (0, 4) -> (0, 0): no vertex inside any segment
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    verts = shapely.points(inp.vertices)
    for k in range(inp.n):
        assert not shapely.contains(lines[k], verts).any()


def test_a_hole_touching_another_hole_splits_its_side(path):
    h1 = [(2, 2), (10, 2), (10, 10), (2, 10)]
    h2 = [(10, 6), (16, 3), (16, 9)]  # its corner (10, 6) is inside h1's right side
    fig = shapely.Polygon([(0, 0), (20, 0), (20, 20), (0, 20)], [h1, h2])
    assert fig.is_valid
    inp = prepare_input(fig)
    assert segment_problems(*inp.segments()) == [] and inp.n == 4 + 5 + 3
    _check_rings(inp, fig)


def test_figure_kinds_and_their_refusals():
    box = shapely.box(0, 0, 4, 4)
    collection = shapely.GeometryCollection([box, shapely.LineString([(10, 10), (12, 12)]).buffer(0)])
    assert prepare_input(collection).n == 4
    nested = shapely.GeometryCollection([shapely.MultiPolygon([box, shapely.box(6, 0, 9, 3)])])
    assert prepare_input(nested).polygon.max() == 1
    with_empty = shapely.MultiPolygon([box, shapely.Polygon()])
    assert prepare_input(with_empty).n == 4
    with pytest.raises(FigureError, match=r"^a figure must be a polygon, not a LineString$"):
        prepare_input(shapely.LineString([(0, 0), (1, 1)]))
    with pytest.raises(FigureError, match=r"^the figure is empty$"):
        prepare_input(shapely.Polygon())
    with pytest.raises(FigureError, match=r"^the figure is empty$"):
        prepare_input(shapely.GeometryCollection([shapely.Polygon()]))
    with pytest.raises(FigureError, match=r"^a figure must be a polygon, not a Point$"):
        prepare_input(shapely.GeometryCollection([box, shapely.Point(1, 1)]))
    with pytest.raises(FigureError, match=r"^the figure has no area left after snapping it to the integer grid$"):
        prepare_input(shapely.Polygon([(0, 0), (1e-4, 0), (0, 1e-4)]))
    # an integer figure beyond the integer limit takes the scaled path, so the scaled limit is named
    with pytest.raises(FigureError, match=r"^the figure's coordinates exceed 1048576 px, too large"):
        prepare_input(shapely.box(0, 0, MAX_SCALED + 1, 5))
    with pytest.raises(FigureError, match=r"^the figure's coordinates exceed 1048576 px, too large"):
        prepare_input(shapely.box(0.5, 0, 1048577, 5))
    assert prepare_input(shapely.box(0, 0, MAX_SCALED, 5)).scale == 1.0  # the limit itself is fine
    assert prepare_input(shapely.box(0.5, 0, 1048575, 5)).scale == 1024.0


@pytest.mark.filterwarnings("ignore:invalid value")
def test_non_finite_coordinates_are_refused_by_name():
    for bad in (np.nan, np.inf, -np.inf):
        with pytest.raises(FigureError, match=r"^the figure has NaN or infinite coordinates$"):
            prepare_input(shapely.Polygon([(0, 0), (bad, 0), (1, 1)]))


def _segs(*pairs):
    a = np.array([p[0] for p in pairs], dtype=np.int64).reshape(-1, 2)
    b = np.array([p[1] for p in pairs], dtype=np.int64).reshape(-1, 2)
    return a, b


def test_problems_are_described_and_limited(path):
    zeros = _segs(*[((k, 2 * k), (k, 2 * k)) for k in range(7)])
    problems = segment_problems(*zeros)
    assert problems == [f"zero-length segment at ({k}, {2 * k})" for k in range(5)]
    assert segment_problems(*zeros, limit=2) == problems[:2]
    dup = _segs(((0, 0), (0, 10)), ((0, 10), (0, 0)), ((3, 1), (3, 9)))  # a vertical pair, reversed
    assert segment_problems(*dup) == ["duplicate segment (0, 0)-(0, 10)"]
    assert segment_problems(*_segs(((0, 3), (4, 3)), ((4, 3), (0, 3)))) == ["duplicate segment (0, 3)-(4, 3)"]
    # six crossings of one long segment, then a T junction: five problems, the crossings first
    long = ((0, 0), (100, 0))
    crossing = [((10 * k + 5, -5), (10 * k + 5, 5)) for k in range(6)]
    a, b = _segs(long, *crossing, ((50, 10), (50, 0)))
    problems = segment_problems(a, b)
    assert problems == ["segments cross near (0, 0)"] * 5
    a, b = _segs(long, crossing[0], ((50, 10), (50, 0)), ((60, 20), (60, 0)))
    assert segment_problems(a, b) == [
        "segments cross near (0, 0)",
        "a segment end lies inside another segment near (0, 0)",
        "a segment end lies inside another segment near (0, 0)",
    ]
    assert segment_problems(a, b, limit=1) == ["segments cross near (0, 0)"]
    assert segment_problems(*_segs(((0, 0), (MAX_SCALED + 1, 0)))) == ["coordinates beyond 2**30"]
    assert segment_problems(*_segs(((0, 0), (-MAX_SCALED, 0)), ((0, 1), (0, 2)))) == []
    assert segment_problems(*_segs()) == ["no segments"]


def _oracle_bad(a: np.ndarray, b: np.ndarray) -> bool:
    """Brute force: a zero-length segment, or two segments meeting anywhere but at an endpoint of both."""
    if np.any(np.all(a == b, axis=1)):
        return True
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    for i in range(len(a)):
        for j in range(i + 1, len(a)):
            inter = shapely.intersection(lines[i], lines[j])
            if inter.is_empty:
                continue
            shared = {tuple(a[i]), tuple(b[i])} & {tuple(a[j]), tuple(b[j])}
            if inter.geom_type == "Point" and (round(inter.x), round(inter.y)) in shared:
                continue
            return True
    return False


_pt = st.tuples(st.integers(0, 4), st.integers(0, 4))


@given(st.lists(st.tuples(_pt, _pt), min_size=1, max_size=6), st.booleans())
def test_problems_agree_with_brute_force_on_a_small_grid(segs, pure):
    a, b = _segs(*segs)
    saved = _native.core
    try:
        if pure:
            _native.core = None
        assert bool(segment_problems(a, b)) == _oracle_bad(a, b)
    finally:
        _native.core = saved
