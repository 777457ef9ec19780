"""``normalize_figure`` cleans all rings of a figure at once: the same figures, bit for bit, as part by part.

The oracle is the part-by-part normalization that came before (each part through
:func:`~medialedit.core.shape.figure._clean_polygon`, one ring at a time, then the validity test of the whole),
written out here. Inputs: random polygons with repeated, collinear and nearly collinear vertices, holes (some of
them slivers), self-intersections, several parts, collections with lines and points; each normalized with the
validity left to test and, when valid, declared valid.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import MultiPolygon, Polygon

from medialedit.core.errors import FigureError
from medialedit.core.shape import figure as figure_module
from medialedit.core.shape import normalize_figure


def _part_by_part(geom):
    """The normalization of one part at a time (the oracle)."""
    if geom is None or geom.is_empty:
        raise FigureError("the figure is empty")
    if not geom.is_valid:
        geom = shapely.make_valid(geom)
    polygons = []
    for part in shapely.get_parts(figure_module.polygonal_part(geom)):
        cleaned = figure_module._clean_polygon(part)
        if cleaned is not None:
            polygons.append(cleaned)
    if not polygons:
        raise FigureError("the figure has zero area")
    result = polygons[0] if len(polygons) == 1 else MultiPolygon(polygons)
    if not result.is_valid:
        result = figure_module.polygonal_part(shapely.make_valid(result))
        parts = [p for p in shapely.get_parts(result) if p.area >= figure_module.SLIVER_AREA]
        if not parts:
            raise FigureError("the figure has zero area")
        result = parts[0] if len(parts) == 1 else MultiPolygon(parts)
    return shapely.orient_polygons(result)


def _outcome(f, geom, **kwargs):
    try:
        out = f(geom, **kwargs)
    except FigureError as err:
        return ("refused", str(err))
    return (out.geom_type, shapely.to_wkb(out))


def _same_both_ways(geom):
    want = _outcome(_part_by_part, geom)
    assert _outcome(normalize_figure, geom) == want, geom.wkt
    if geom is not None and not geom.is_empty and geom.is_valid:
        assert _outcome(normalize_figure, geom, valid=True) == want, geom.wkt


@st.composite
def _rings(draw, lo=0, hi=12):
    n = draw(st.integers(3, 10))
    pts = np.array(draw(st.lists(st.tuples(st.integers(lo, hi), st.integers(lo, hi)), min_size=n, max_size=n)), float)
    if draw(st.booleans()):  # nearly collinear and repeated vertices
        k = draw(st.integers(0, n - 1))
        pts = np.insert(pts, k, pts[k] + draw(st.sampled_from([0.0, 1e-13, 1e-9, 0.5])), axis=0)
    if draw(st.booleans()):
        pts = pts * draw(st.sampled_from([0.1, 1.0 / 3.0, 7.25]))
    return pts


@st.composite
def _geometries(draw):
    kind = draw(st.sampled_from(["polygon", "holes", "union", "collection", "multi"]))
    shell = draw(_rings())
    if kind == "polygon":
        return Polygon(shell)
    if kind == "holes":
        big = np.array([[0.0, 0.0], [40.0, 0.0], [40.0, 40.0], [0.0, 40.0]])
        holes = [draw(_rings(2, 38)) * 0.9 + 2 for _ in range(draw(st.integers(1, 4)))]
        holes.append(np.array([[20.0, 20.0], [20.0 + 1e-4, 20.0], [20.0, 20.0 + 1e-3]]))  # a sliver hole
        return Polygon(big, holes)
    other = Polygon(draw(_rings()) + draw(st.sampled_from([0.0, 6.0, 20.0])))
    if kind == "union":
        return shapely.union(shapely.make_valid(Polygon(shell)), shapely.make_valid(other))
    if kind == "multi":
        return MultiPolygon([Polygon(shell), other])  # maybe overlapping: invalid, repaired
    line, point = shapely.LineString([(0, 0), (30, 30)]), shapely.Point(1, 2)
    return shapely.GeometryCollection([Polygon(shell), line, other, point])


@settings(max_examples=400, deadline=None)
@given(_geometries())
def test_all_rings_at_once_give_the_part_by_part_figure(geom):
    _same_both_ways(geom)


def test_a_figure_of_many_parts_and_holes_from_disks():
    rng = np.random.default_rng(5)
    for _ in range(60):
        disks = [shapely.Point(rng.uniform(0, 30, 2)).buffer(rng.uniform(1, 8), quad_segs=int(rng.integers(1, 12)))
                 for _ in range(int(rng.integers(1, 6)))]
        geom = shapely.union_all(disks).difference(shapely.Point(rng.uniform(0, 30, 2)).buffer(rng.uniform(0.5, 4)))
        geom = shapely.affinity.rotate(geom, float(rng.uniform(0, 90)), origin=(0, 0))
        _same_both_ways(geom)
        _same_both_ways(shapely.set_precision(geom, 0.5))


@pytest.mark.parametrize("geom", [None, Polygon(), Polygon([(0, 0), (1, 0), (2, 0)]),
                                  Polygon([(0, 0), (1e-3, 0), (0, 1e-3)])])
def test_empty_and_zero_area_figures_are_refused_alike(geom):
    assert _outcome(normalize_figure, geom) == _outcome(_part_by_part, geom)
    assert _outcome(normalize_figure, geom)[0] == "refused"


def test_a_part_left_as_it_was_is_the_part_itself():
    square = Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], [[(1, 1), (1, 2), (2, 2), (2, 1)]])
    out = normalize_figure(square)
    assert out.equals_exact(_part_by_part(square), 0.0)
    assert len(out.interiors) == 1


def test_a_part_that_cleaning_takes_below_the_sliver_area_goes():
    # a triangle of area just under SLIVER_AREA with a vertex 2e-13 px off its base (straight at 1e-12): the part
    # has the area before cleaning and not after
    h = 0.0019999999999999996
    bump = Polygon([(0, 0), (0.5, -2e-13), (1, 0), (0, h)])
    assert Polygon([(0, 0), (1, 0), (0, h)]).area < figure_module.SLIVER_AREA <= bump.area
    square = Polygon([(5, 5), (6, 5), (6, 6), (5, 6)])
    for geom in (bump, MultiPolygon([bump, square]), Polygon(square.exterior.coords, [bump.exterior.coords])):
        _same_both_ways(geom)
    assert _outcome(normalize_figure, bump) == ("refused", "the figure has zero area")
    assert normalize_figure(MultiPolygon([bump, square])).equals_exact(shapely.orient_polygons(square), 0.0)
