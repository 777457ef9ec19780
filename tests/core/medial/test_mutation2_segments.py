"""The segment input (medialedit.core.medial.segments), second round of the mutation run of docs/testing.md.

Oracles: shapely (geometry kinds, equality, validity) and the input figures themselves.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from medialedit import _native
from medialedit.core.errors import FigureError
from medialedit.core.medial import prepare_input, segment_problems, segments
from medialedit.core.medial.segment_checks import MAX_SCALED, _pair_orientations
from medialedit.core.medial.segments import (
    SegmentInput,
    _from_integer_polygons,
    _polygons,
    _split_and_check,
    _split_at_touches,
)


def test_a_one_polygon_figure_comes_back_a_polygon_and_several_a_multipolygon():
    box = shapely.box(0, 0, 8, 5)
    inp = prepare_input(box)
    assert inp.figure.geom_type == "Polygon" and inp.figure.equals(box)
    scaled = prepare_input(shapely.box(0.5, 0, 8, 5))
    assert scaled.scale == 1024.0 and scaled.figure.geom_type == "Polygon"
    two = shapely.MultiPolygon([box, shapely.box(10, 0, 12, 2)])
    inp2 = prepare_input(two)
    assert inp2.figure.geom_type == "MultiPolygon" and inp2.figure.equals(two)
    assert np.array_equal(np.unique(inp2.polygon), [0, 1])


def _touching_hole() -> shapely.Polygon:
    """A hole whose corner (0, 6) lies inside the exterior's left side (a valid polygon)."""
    fig = shapely.Polygon([(0, 0), (20, 0), (20, 20), (0, 20)], [[(0, 6), (8, 3), (8, 9)]])
    assert fig.is_valid
    return fig


def test_splitting_finds_its_own_pairs_when_none_are_given():
    fig = _touching_hole()
    unsplit = _from_integer_polygons(_polygons(fig), 1.0)
    assert unsplit.n == 7
    given_pairs = _split_at_touches(unsplit, _pair_orientations(*unsplit.segments()))
    own = _split_at_touches(unsplit)
    assert own.n == given_pairs.n == 8  # the left side split at (0, 6)
    for name in ("vertices", "next", "ring", "polygon"):
        assert np.array_equal(getattr(own, name), getattr(given_pairs, name)), name
    a, b = own.segments()
    assert segment_problems(a, b) == []
    # the left side runs (0, 20) -> (0, 6) -> (0, 0) after the split (exterior counter-clockwise)
    left = [tuple(p) for p, q in zip(a.tolist(), b.tolist(), strict=True) if p[0] == 0 and q[0] == 0]
    assert sorted(left) == [(0, 6), (0, 20)]


def test_an_input_without_segments_is_reported_by_name():
    empty = SegmentInput(
        figure=shapely.Polygon(), scale=1.0, vertices=np.zeros((0, 2), np.int64), next=np.zeros(0, np.int64),
        ring=np.zeros(0, np.int64), polygon=np.zeros(0, np.int64),
    )
    got, problems = _split_and_check(empty)
    assert got is empty and problems == ["no segments"]


def test_a_scaled_figure_keeps_all_its_parts():
    parts = [shapely.box(0.5, 0, 4, 3), shapely.box(6.25, 0, 9, 3), shapely.box(0, 5.5, 3, 8)]
    for k in (2, 3):
        fig = shapely.MultiPolygon(parts[:k])
        inp = prepare_input(fig)
        assert inp.scale == 1024.0 and int(inp.polygon.max()) == k - 1
        assert inp.figure.equals(fig)  # every corner is on the 1/1024 px grid: nothing moves


def test_an_integer_figure_that_fails_its_checks_is_repaired_on_the_integer_grid(monkeypatch):
    # no valid integer figure is known to fail the exact checks; an integer input refused once stands in
    monkeypatch.setattr(segments, "_integer_input", lambda polys, coords: None)
    box = shapely.box(0, 0, MAX_SCALED, 5)  # the integer limit itself is fine on the integer grid
    inp = prepare_input(box)
    assert inp.scale == 1.0 and inp.figure.equals(box) and inp.vertices.max() == MAX_SCALED


@pytest.mark.parametrize("pure", [False, True], ids=["native", "pure"])
def test_the_integer_input_is_refused_when_its_checks_fail_or_it_loses_its_area(pure, monkeypatch):
    if pure:
        monkeypatch.setattr(_native, "core", None)
    box = shapely.box(0, 0, 8, 5)
    coords = shapely.get_coordinates(box)
    good = segments._integer_input([box], coords)
    assert good is not None and good.scale == 1.0 and good.figure.equals(box) and good.n == 4
    monkeypatch.setattr(segments, "_native_input", lambda *args: None)  # the Python steps decide
    assert segments._integer_input([box], coords).n == 4
    monkeypatch.setattr(segments, "_split_and_check", lambda inp: (inp, ["stand-in problem"]))
    assert segments._integer_input([box], coords) is None

    def refuse(polys, scale):
        raise FigureError("stand-in refusal")

    monkeypatch.setattr(segments, "_from_integer_polygons", refuse)
    assert segments._integer_input([box], coords) is None
