"""The input of the Voronoi stage (medialedit.core.medial.segments): exact segment checks against Boost's rules,
the scaling rule, ring cleaning and orientation, and the split where a hole touches the exterior.

Oracles: shapely intersections for crossings, hand-made integer cases near 2**57 where float64 would round.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from medialedit.core.errors import FigureError
from medialedit.core.medial import prepare_input, segment_problems
from medialedit.core.medial.segment_checks import MAX_SCALED
from medialedit.core.medial.segments import SCALE


def _segs(*pairs):
    a = np.array([p[0] for p in pairs], dtype=np.int64)
    b = np.array([p[1] for p in pairs], dtype=np.int64)
    return a, b


def _ring(*pts):
    return _segs(*[(pts[i], pts[(i + 1) % len(pts)]) for i in range(len(pts))])


def test_a_square_ring_is_fine():
    assert segment_problems(*_ring((0, 0), (4, 0), (4, 4), (0, 4))) == []


def test_parallel_axis_aligned_segments_are_not_flagged():
    # a comb of parallel horizontal and vertical segments, close to each other, touching only at ends
    a, b = _segs(
        ((0, 0), (10, 0)), ((0, 1), (10, 1)), ((0, 2), (10, 2)),
        ((20, 0), (20, 10)), ((21, 0), (21, 10)), ((22, 5), (22, 10)),
        ((10, 0), (10, -5)),  # shares an endpoint only
        ((11, 0), (19, 0)),  # collinear with the first, disjoint
    )
    assert segment_problems(a, b) == []


def test_crossing_segments_are_flagged():
    a, b = _segs(((0, 0), (10, 10)), ((0, 10), (10, 0)))
    problems = segment_problems(a, b)
    assert problems and "cross" in problems[0]


def test_t_junction_is_flagged():
    # the second segment ends in the middle of the first
    a, b = _segs(((0, 0), (10, 0)), ((5, 0), (5, 5)))
    problems = segment_problems(a, b)
    assert problems and "inside" in problems[0]


def test_collinear_overlap_is_flagged():
    a, b = _segs(((0, 0), (10, 0)), ((4, 0), (14, 0)))
    assert segment_problems(a, b)
    a, b = _segs(((0, 0), (10, 0)), ((0, 0), (4, 0)))  # sharing an end, one inside the other
    assert segment_problems(a, b)


def test_duplicates_and_zero_length_are_flagged():
    a, b = _segs(((0, 0), (10, 0)), ((10, 0), (0, 0)))
    assert any("duplicate" in p for p in segment_problems(a, b))
    a, b = _segs(((3, 3), (3, 3)), ((0, 0), (1, 0)))
    assert any("zero-length" in p for p in segment_problems(a, b))


def test_touching_and_near_miss_with_large_coordinates_are_exact():
    # products of coordinates near 2**57: float64 would round the orientation tests
    h = 2**28
    line = ((0, 0), (2 * h, 2 * h - 2))  # passes exactly through (h, h - 1)
    assert segment_problems(*_segs(line, ((h, h - 1), (h, h + 5))))  # a T junction
    assert segment_problems(*_segs(line, ((h, h - 7), (h, h + 5))))  # a crossing
    assert segment_problems(*_segs(line, ((h, h), (h, h + 5)))) == []  # one unit above the line: clear
    assert segment_problems(*_segs(line, ((h + 1, h - 1), (h + 1, h - 3)))) == []  # a hair below, clear


def test_random_segments_agree_with_shapely_on_crossings():
    rng = np.random.default_rng(1)
    for _ in range(30):
        a = rng.integers(0, 20, size=(6, 2))
        b = rng.integers(0, 20, size=(6, 2))
        ok = ~np.all(a == b, axis=1)
        a, b = a[ok], b[ok]
        lines = shapely.linestrings(np.stack([a, b], axis=1))
        bad = False
        for i in range(len(a)):
            for j in range(i + 1, len(a)):
                inter = shapely.intersection(lines[i], lines[j])
                if inter.is_empty:
                    continue
                shared = {tuple(a[i]), tuple(b[i])} & {tuple(a[j]), tuple(b[j])}
                if inter.geom_type == "Point" and (inter.x, inter.y) in shared:
                    continue
                bad = True
        assert bool(segment_problems(a, b)) == bad


def test_integer_figure_goes_in_as_it_is():
    fig = shapely.Polygon([(0, 0), (7, 0), (7, 3), (5, 3), (5, 9), (0, 9)])
    inp = prepare_input(fig)
    assert inp.scale == 1.0
    assert shapely.equals(inp.figure, fig)
    # exterior counter-clockwise: the figure on the left of every side
    a, b = inp.segments()
    mid = (a + b) / 2
    d = b - a
    probe = mid + 0.01 * np.column_stack([-d[:, 1], d[:, 0]])
    assert shapely.contains_xy(fig, probe[:, 0], probe[:, 1]).all()


def test_collinear_and_repeated_points_removed():
    fig = shapely.Polygon([(0, 0), (3, 0), (3, 0), (6, 0), (6, 6), (0, 6), (0, 3)])
    inp = prepare_input(fig)
    assert inp.n == 4


def test_other_figures_are_scaled_by_1024():
    assert SCALE == 1024
    fig = shapely.Polygon([(0.1, 0.2), (5.3, 0.0), (4.9, 4.4)])
    inp = prepare_input(fig)
    assert inp.scale == SCALE
    assert np.all(inp.vertices == np.rint(inp.vertices))
    assert shapely.hausdorff_distance(inp.figure, fig) <= 0.5 / SCALE * np.sqrt(2) + 1e-12


def test_too_large_coordinates_are_refused():
    with pytest.raises(FigureError):
        prepare_input(shapely.box(0, 0, MAX_SCALED + 10, 5))
    with pytest.raises(FigureError):
        prepare_input(shapely.box(0.5, 0, 2e6, 5))  # fine as integers, too large once scaled


def test_a_broken_integer_figure_is_repaired():
    bowtie = shapely.Polygon([(0, 0), (10, 10), (10, 0), (0, 10)])  # self-crossing
    inp = prepare_input(bowtie)
    a, b = inp.segments()
    assert segment_problems(a, b) == []
    assert inp.figure.is_valid and inp.figure.area == pytest.approx(50.0)


def test_a_hole_touching_the_exterior_splits_the_side():
    fig = shapely.Polygon([(0, 0), (20, 0), (20, 20), (0, 20)], [[(0, 10), (10, 5), (10, 15)]])
    inp = prepare_input(fig)
    a, b = inp.segments()
    assert segment_problems(a, b) == []
    # the exterior's left side is cut at (0, 10), where the hole touches it
    assert inp.n == 3 + 5
    assert sum(1 for p in inp.vertices.tolist() if p == [0, 10]) == 2
    assert shapely.equals(inp.figure, fig)


@pytest.mark.filterwarnings("ignore:invalid value")
def test_nan_coordinates_are_refused():
    with pytest.raises(FigureError):
        prepare_input(shapely.Polygon([(0, 0), (np.nan, 0), (1, 1)]))
