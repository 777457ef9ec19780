"""The native segment input (medialedit._native._core.integer_input, through prepare_input) against the Python
steps (_from_integer_polygons + _split_and_check): the same vertices, order, rings, polygons and figure whenever
the native call accepts; a refusal (a side to split, a broken outline, nothing usable) leaves the decision to
the Python steps, with their results and errors. Also: the rounding of a valid float figure without GEOS's snap
rounding keeps a valid figure that covers the same region as ``set_precision`` does."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import MultiPolygon, Polygon

import medialedit.core.medial.segments as segments
from medialedit.core.errors import FigureError
from medialedit.core.medial.segments import SCALE, prepare_input
from medialedit.core.raster import trace_boundary
from tests.core.native._images import IMAGE_PARAMS, image_id, image_mask


def _python_steps(polys, scale):
    """What the Python steps make of integer-valued polygons: (input, problems)."""
    return segments._split_and_check(segments._from_integer_polygons(polys, scale))


def _same_input(a, b) -> None:
    assert a.scale == b.scale
    for name in ("vertices", "next", "ring", "polygon"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype == np.int64, name
        assert np.array_equal(x, y), name
    assert a.figure.equals_exact(b.figure, 0.0)


def _integer_rings(seed: int, count: int) -> list[Polygon]:
    """Random integer polygons: star-shaped rings with repeated, collinear and back-tracking vertices, some with
    a hole, some overlapping each other (so that crossings come up too)."""
    rng = np.random.default_rng(seed)
    polys = []
    for _ in range(count):
        n = int(rng.integers(3, 14))
        centre = rng.integers(-40, 40, 2)
        angles = np.sort(rng.uniform(0, 2 * np.pi, n))
        radii = rng.integers(3, 25, n)
        ring = np.rint(centre + np.c_[radii * np.cos(angles), radii * np.sin(angles)]).astype(int)
        if rng.random() < 0.3:  # a repeated vertex
            k = int(rng.integers(n))
            ring = np.insert(ring, k, ring[k], axis=0)
        if rng.random() < 0.3:  # a midpoint of an even side: a collinear vertex
            k = int(rng.integers(len(ring)))
            mid = ring[k] + ring[(k + 1) % len(ring)]
            if not (mid % 2).any():
                ring = np.insert(ring, k + 1, mid // 2, axis=0)
        if rng.random() < 0.5:
            ring = ring[::-1]  # either orientation
        holes = []
        if rng.random() < 0.4:
            holes.append(centre + np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]))
        polys.append(Polygon(ring, holes))
    return polys


@given(st.integers(0, 2**32 - 1), st.integers(1, 4))
@settings(deadline=None)
def test_native_input_equals_the_python_steps(native, seed, count):
    polys = [p for p in _integer_rings(seed, count) if not p.is_empty]
    coords = segments._coords_of(polys)
    fast = segments._native_input(polys, 1.0, coords)
    try:
        slow, problems = _python_steps(polys, 1.0)
    except FigureError:
        assert fast is None  # nothing usable: the native call refuses too, and Python raises
        return
    if problems or not _unsplit(polys):
        assert fast is None
        return
    assert fast is not None
    _same_input(fast, slow)


def _unsplit(polys) -> bool:
    """Whether the Python split finds nothing to split (its input comes back as it is)."""
    inp = segments._from_integer_polygons(polys, 1.0)
    return segments._split_at_touches(inp) is inp


def test_native_input_accepts_the_common_case_and_refuses_what_needs_python(native):
    square = Polygon([(0, 0), (10, 0), (10, 10), (0, 10)])
    fast = segments._native_input([square], 1.0)
    assert fast is not None
    _same_input(fast, _python_steps([square], 1.0)[0])
    # a hole whose corner touches the exterior's side: the side must be split, so Python decides
    touching = Polygon([(0, 0), (10, 0), (10, 10), (0, 10)], [[(0, 5), (4, 3), (4, 7)]])
    assert touching.is_valid
    assert segments._native_input([touching], 1.0) is None
    split, problems = _python_steps([touching], 1.0)
    assert not problems and split.n == 4 + 1 + 3
    _same_input(prepare_input(touching), split)
    # two squares that cross: refused natively, and Python reports the crossing
    crossing = [square, Polygon([(5, 5), (15, 5), (15, 15), (5, 15)])]
    assert segments._native_input(crossing, 1.0) is None
    assert any("cross" in p for p in _python_steps(crossing, 1.0)[1])
    # repeated segments (two polygons sharing a side exactly)
    shared = [square, Polygon([(10, 0), (20, 0), (20, 10), (10, 10)])]
    assert segments._native_input(shared, 1.0) is None
    assert any("duplicate" in p for p in _python_steps(shared, 1.0)[1])
    # nothing usable: a ring that cleans away to a line
    flat = Polygon([(0, 0), (5, 0), (10, 0), (5, 0)])
    assert segments._native_input([flat], 1.0) is None
    with pytest.raises(FigureError):
        _python_steps([flat], 1.0)
    # non-integer or too large coordinates are not the native call's to take
    assert segments._native_input([Polygon([(0, 0), (1.5, 0), (0, 1)])], 1.0) is None
    assert segments._native_input([Polygon([(0, 0), (2**30, 0), (0, 1)])], 1.0) is None


def test_a_dropped_exterior_drops_its_holes_and_the_numbering_skips_it(native):
    good = Polygon([(20, 0), (30, 0), (30, 10), (20, 10)], [[(22, 2), (22, 4), (24, 4), (24, 2)]])
    spike = Polygon([(0, 0), (4, 0), (8, 0), (4, 0)])  # no area after cleaning
    other = Polygon([(40, 0), (50, 0), (50, 10), (40, 10)])
    for polys in ([spike, good], [good, spike], [good, spike, other]):
        fast = segments._native_input(polys, 1.0)
        slow, problems = _python_steps(polys, 1.0)
        assert fast is not None and not problems
        _same_input(fast, slow)
        assert set(fast.polygon.tolist()) == set(range(int(fast.polygon.max()) + 1))


@pytest.mark.parametrize("name", IMAGE_PARAMS, ids=image_id)
def test_traced_images_go_through_the_native_input_unchanged(native, name):
    figure = trace_boundary(image_mask(name)).figure
    polys = segments._polygons(figure)
    fast = segments._native_input(polys, 1.0)
    slow, problems = _python_steps(polys, 1.0)
    assert not problems
    if _unsplit(polys):
        assert fast is not None
        _same_input(fast, slow)
    else:
        assert fast is None


@given(st.integers(0, 2**32 - 1), st.floats(-180.0, 180.0), st.floats(0.05, 3.0))
@settings(deadline=None, max_examples=60)
def test_rounding_a_rotated_figure_keeps_it_valid_and_in_place(seed, angle, scale):
    """A float figure (rotated, scaled integer polygons): prepare_input's rounding gives a valid figure within
    half a grid step of the input everywhere, covering what ``set_precision`` covers (to the grid's area)."""
    polys = [p for p in _integer_rings(seed, 2) if p.is_valid]
    if not polys:
        return
    union = shapely.union_all(polys)
    figure = shapely.affinity.rotate(shapely.affinity.scale(union, scale, scale), angle, origin=(0.3, 0.7))
    if figure.is_empty or figure.area < 1.0:
        return
    try:
        inp = prepare_input(figure)
    except FigureError:
        return
    xy = shapely.get_coordinates(figure)
    if np.all(xy == np.rint(xy)):  # no turn, no scale: an integer figure goes in as it is
        assert inp.scale == 1.0 and inp.figure.equals(figure)
        return
    assert inp.scale == SCALE
    out = inp.figure
    assert out.is_valid
    assert np.all(inp.vertices == np.rint(inp.vertices))
    step = 1.0 / SCALE
    assert shapely.hausdorff_distance(out, figure) <= step  # every vertex moved by at most half a diagonal step
    snapped = shapely.set_precision(shapely.affinity.scale(figure, SCALE, SCALE, origin=(0, 0)), 1.0)
    snapped = shapely.affinity.scale(snapped, step, step, origin=(0, 0))
    assert shapely.symmetric_difference(out, snapped).area <= figure.length * step + 1e-9


def test_a_rounding_that_breaks_validity_is_snapped_by_geos(native):
    """Two parts a hair apart (less than the grid step) merge when rounded: the rounded copy is invalid, so the
    figure goes through set_precision, and the result is a valid figure all the same."""
    eps = 0.2 / SCALE
    left = Polygon([(0, 0), (10.3, 0), (10.3, 10.1), (0, 10.1)])
    right = Polygon([(10.3 + eps, 0.5), (20.1, 0.5), (20.1, 9.7), (10.3 + eps, 9.7)])
    figure = MultiPolygon([left, right])
    assert figure.is_valid
    rounded = shapely.transform(figure, lambda xy: np.rint(xy * SCALE))
    assert not rounded.is_valid
    inp = prepare_input(figure)
    assert inp.figure.is_valid
    assert inp.figure.area == pytest.approx(figure.area, rel=1e-4)
