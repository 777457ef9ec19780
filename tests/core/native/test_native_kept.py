"""The native classification, checks and sampling (kept_diagram, locate, skeleton_graph) against the pure
path's Python steps and shapely: identical diagrams and skeletons bit for bit on random masks and polygons
(hypothesis), the exact inside test never wrong where it answers, and the hand-back to the pure checks."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from medialedit.core.errors import FigureError, SkeletonError
from medialedit.core.medial import build_skeleton, prepare_input, voronoi
from medialedit.core.raster import trace_boundary
from tests.core.native.test_native_voronoi import SKELETON_ARRAYS, _assert_same_arrays, _assert_same_diagram, _star

_masks = st.tuples(st.integers(0, 2**32 - 1), st.integers(4, 40), st.integers(4, 40), st.floats(0.2, 0.8))


def _mask_figure(seed: int, h: int, w: int, density: float):
    mask = np.random.default_rng(seed).random((h, w)) < density
    try:
        return trace_boundary(mask).figure
    except FigureError:
        assume(False)


def _same_skeletons(sn, sp) -> None:
    _assert_same_arrays([getattr(sn, k) for k in SKELETON_ARRAYS], [getattr(sp, k) for k in SKELETON_ARRAYS])


@given(_masks)
def test_random_masks_give_identical_diagrams_and_skeletons(switch, args):
    """Holes, touching rings and split corners included (random masks have them all)."""
    figure = _mask_figure(*args)
    dn, dp = switch(voronoi.voronoi_diagram, figure)
    _assert_same_diagram(dn, dp)
    sn, sp = switch(build_skeleton, figure)
    _same_skeletons(sn, sp)


@given(st.data())
def test_random_polygons_give_identical_skeletons(switch, data):
    """Integer and 1/1024 px figures (scale 1 and 1024), with many parabolic pieces."""
    polygon = _star(data.draw)
    assume(polygon.is_valid and polygon.area > 1)
    try:
        sn, sp = switch(build_skeleton, polygon)
    except (FigureError, SkeletonError):
        assume(False)
    _same_skeletons(sn, sp)


@settings(max_examples=60)
@given(_masks, st.integers(0, 2**32 - 1))
def test_locate_agrees_with_shapely_where_it_answers(native, args, seed):
    """Random points, the vertices and the sides' middles: certain answers are shapely's, boundary points are
    never answered."""
    figure = _mask_figure(*args)
    inp = prepare_input(figure)
    a, b = inp.segments()
    rng = np.random.default_rng(seed)
    lo, hi = a.min(axis=0) - 2, a.max(axis=0) + 2
    inner = rng.random((200, 2)) * (hi - lo) + lo
    on_boundary = np.vstack([a, 0.5 * (a + b)]).astype(np.float64)
    got = native.locate(a, b, np.vstack([inner, np.rint(inner), on_boundary]))
    pts = np.vstack([inner, np.rint(inner)])
    truth = shapely.contains_xy(figure, pts[:, 0], pts[:, 1])
    near = shapely.distance(figure.boundary, shapely.points(pts)) == 0
    head = got[: len(pts)]
    assert np.all(head[head >= 0] == truth[head >= 0])
    assert np.all(head[near] == -1)
    assert np.all(got[len(pts) :] == -1)
    assert np.mean(head >= 0) > 0.5  # it answers most


def test_unsettled_diagrams_go_back_to_the_pure_checks(native):
    """A negative tolerance fails the equidistance check: the call hands back the raw diagram, the same as
    voronoi()'s, and diagram_of's Python steps then give the pure path's result (here: the refusal)."""
    square = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], dtype=np.int64)
    nxt = np.array([1, 2, 3, 0], dtype=np.int64)
    ok, raw, bare, timing = native.kept_diagram(square, square[nxt], nxt, -1.0)
    assert ok is False
    _assert_same_arrays(raw, native.voronoi(square, square[nxt])[:4])
    assert tuple(bare) == (len(raw[0]), len(raw[1]), len(raw[3])) and set(timing) == {"construct", "classify"}
    inp = prepare_input(shapely.Polygon(square))
    with pytest.raises(SkeletonError, match="equidistant"):
        voronoi._classify(inp, *raw, -1.0)
    with pytest.raises(SkeletonError, match="^the Voronoi diagram is broken: "):  # a moved diagram is refused
        voronoi._classify(inp, raw[0] + 0.25, *raw[1:], 1e-9)
    ok, *out = native.kept_diagram(square, square[nxt], nxt, 1e-9)
    assert ok is True
    _assert_same_diagram(voronoi.Diagram(inp, *out[:4], bare_counts=tuple(out[4])), voronoi._classify(inp, *raw, 1e-9))


def test_bad_arrays_are_refused(native):
    square = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], dtype=np.int64)
    with pytest.raises(ValueError, match="next"):
        native.kept_diagram(square, square, np.array([1, 2, 3, 4]), 1e-9)
    v = np.zeros((2, 2))
    with pytest.raises(ValueError, match="out of range"):
        native.skeleton_graph(v, np.array([[0, 2]]), np.array([[0, 1]]), np.array([False]), square, square, 1.0, 0.04)
    with pytest.raises(ValueError, match="shapes"):
        native.skeleton_graph(v, np.array([[0, 1]]), np.array([[0, 1]]), np.array([False, True]), square, square,
                              1.0, 0.04)
