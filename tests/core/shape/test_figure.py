import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from medialedit.core.errors import FigureError
from medialedit.core.shape import MAX_COORDINATE, figure_covers, figure_from_points, figure_rings, normalize_figure


def test_square_with_collinear_and_repeated_points_is_cleaned():
    fig = figure_from_points([[0, 0], [5, 0], [10, 0], [10, 10], [10, 10], [0, 10]])
    assert fig.is_valid and fig.area == 100
    assert len(fig.exterior.coords) == 5


def test_bow_tie_is_repaired_into_two_triangles():
    fig = figure_from_points([[0, 0], [10, 10], [10, 0], [0, 10]])
    assert fig.is_valid and fig.geom_type == "MultiPolygon"
    assert len(fig.geoms) == 2 and fig.area == pytest.approx(50)


@pytest.mark.parametrize(
    "points, words",
    [
        ([[0, 0], [1, 1]], "three distinct"),
        ([[0, 0], [0, 0], [0, 0], [1, 1]], "three distinct"),
        ([[0, 0], [1, 1], [2, 2]], "zero area"),
        ([[0, 0], [np.nan, 1], [2, 0]], "NaN"),
        ([[0, 0], [np.inf, 1], [2, 0]], "infinite"),
        ([[0, 0], [MAX_COORDINATE * 2, 0], [0, 5]], "beyond"),
        ("not points", "points"),
    ],
)
def test_bad_polygons_are_refused_with_a_message(points, words):
    with pytest.raises(FigureError, match=words):
        figure_from_points(points)


def test_orientation_and_rings():
    poly = shapely.Polygon([[0, 0], [0, 10], [10, 10], [10, 0]], [[[2, 2], [4, 2], [4, 4], [2, 4]]])
    fig = normalize_figure(poly)
    outer, hole = figure_rings(fig)
    assert shapely.LinearRing(outer).is_ccw and not shapely.LinearRing(hole).is_ccw
    assert len(outer) == 4 and len(hole) == 4


def test_spike_and_sliver_are_dropped():
    spiky = shapely.Polygon([[0, 0], [10, 0], [10, 10], [5, 10], [5, 20], [5, 10], [0, 10]])
    assert normalize_figure(spiky).equals(shapely.box(0, 0, 10, 10))
    tiny = shapely.MultiPolygon([shapely.box(0, 0, 10, 10), shapely.box(20, 20, 20.01, 20.01)])
    assert normalize_figure(tiny).equals(shapely.box(0, 0, 10, 10))


@given(st.lists(st.tuples(st.integers(-50, 50), st.integers(-50, 50)), min_size=3, max_size=12))
def test_random_outlines_give_valid_figures_or_a_clear_refusal(points):
    try:
        fig = figure_from_points(points)
    except FigureError as err:
        assert str(err)
        return
    assert fig.is_valid and fig.area > 0
    # Repair never invents area beyond the outline's own extent.
    assert fig.difference(shapely.MultiPoint(points).convex_hull.buffer(1e-9)).area < 1e-6


def test_figure_covers_is_a_closed_hit_test():
    ring = shapely.box(0, 0, 10, 10).difference(shapely.box(4, 4, 6, 6))
    assert figure_covers(ring, 1, 1) and figure_covers(ring, 0, 5) and figure_covers(ring, 4, 5)
    assert not figure_covers(ring, 5, 5) and not figure_covers(ring, 11, 5)
