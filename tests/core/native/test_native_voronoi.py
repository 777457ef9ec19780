"""The native Voronoi diagram (medialedit._native._core.voronoi) against pyvoronoi, the pure path's oracle:
the same Boost.Polygon algorithm, so the read-back arrays must be identical bit for bit, and so must every
diagram and skeleton built on them, on random polygons (hypothesis) and on every real image."""

from __future__ import annotations

import time

import numpy as np
import pytest
import shapely
from hypothesis import assume, given
from hypothesis import strategies as st

from medialedit.core.errors import FigureError, SkeletonError
from medialedit.core.medial import build_skeleton, graph, prepare_input, voronoi
from medialedit.core.raster import trace_boundary
from tests.core.native._images import IMAGE_PARAMS, image_id, image_mask

SKELETON_ARRAYS = (
    "nodes", "node_radius", "node_degree", "edge_nodes", "edge_offsets", "points", "sites", "site_is_point",
    "piece_edge", "piece_sites", "piece_offsets", "piece_curved",
)


def _assert_same_arrays(got, expected) -> None:
    assert len(got) == len(expected)
    for g, e in zip(got, expected, strict=True):
        assert g.dtype == e.dtype and g.shape == e.shape
        assert np.array_equal(g, e)


def _assert_same_diagram(dn: voronoi.Diagram, dp: voronoi.Diagram) -> None:
    _assert_same_arrays(
        (dn.vertices, dn.pieces, dn.piece_sites, dn.curved), (dp.vertices, dp.pieces, dp.piece_sites, dp.curved)
    )
    assert dn.bare_counts == dp.bare_counts


def test_square_read_back_is_pyvoronoi_s(native):
    a = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], dtype=np.int64)
    b = np.roll(a, -1, axis=0)
    vxy, edges, flags, cells, timing = native.voronoi(a, b)
    _assert_same_arrays((vxy, edges, flags, cells), voronoi.run_pyvoronoi(a, b))
    # 4 segment cells and 4 corner cells; twins paired; the centre (5, 5) is a vertex of the diagram
    assert len(cells) == 8 and sorted(np.unique(cells[:, 1]).tolist()) == [1, 2, 3, 4]
    assert np.array_equal(edges[edges[:, 3], 3], np.arange(len(edges)))
    assert np.any(np.all(vxy == [5.0, 5.0], axis=1))
    assert set(timing) == {"construct", "read_back"}


def _star(draw) -> shapely.Polygon:
    k = draw(st.integers(3, 40))
    angles = np.sort(np.array(draw(st.lists(st.floats(0, 2 * np.pi, exclude_max=True), min_size=k, max_size=k,
                                            unique=True))))
    radii = np.array(draw(st.lists(st.floats(2, 200), min_size=k, max_size=k)))
    integer = draw(st.booleans())
    xy = np.column_stack([300 + radii * np.cos(angles), 300 + radii * np.sin(angles)])
    return shapely.Polygon(np.rint(xy) if integer else xy)


@given(st.data())
def test_random_polygons_give_identical_diagrams(switch, data):
    polygon = _star(data.draw)
    assume(polygon.is_valid and polygon.area > 1)
    try:
        inp = prepare_input(polygon)
    except (FigureError, SkeletonError):
        assume(False)
    got, expected = switch(voronoi.run_boost, *inp.segments())
    _assert_same_arrays(got, expected)
    dn, dp = switch(voronoi.diagram_of, inp)
    _assert_same_diagram(dn, dp)


@given(st.integers(0, 2**32 - 1), st.integers(4, 40), st.integers(4, 40), st.floats(0.2, 0.8))
def test_random_masks_give_identical_diagrams(switch, seed, h, w, density):
    mask = np.random.default_rng(seed).random((h, w)) < density
    try:
        figure = trace_boundary(mask).figure
    except FigureError:
        assume(False)
    inp = prepare_input(figure)
    got, expected = switch(voronoi.run_boost, *inp.segments())
    _assert_same_arrays(got, expected)


@pytest.mark.parametrize("name", IMAGE_PARAMS, ids=image_id)
def test_real_images_give_identical_diagrams_and_skeletons(switch, name):
    figure = trace_boundary(image_mask(name)).figure
    inp = prepare_input(figure)
    got, expected = switch(voronoi.run_boost, *inp.segments())
    _assert_same_arrays(got, expected)
    sn, sp = switch(build_skeleton, figure)
    _assert_same_arrays([getattr(sn, k) for k in SKELETON_ARRAYS], [getattr(sp, k) for k in SKELETON_ARRAYS])
    sn.check()


def test_construction_is_timed_inside_the_call(native):
    inp = prepare_input(trace_boundary(image_mask("horse")).figure)
    a, b = inp.segments()
    t0 = time.perf_counter()
    *_, timing = native.voronoi(a, b)
    wall = time.perf_counter() - t0
    assert 0 < timing["construct"] <= wall
    assert 0 <= timing["read_back"] <= wall - timing["construct"]


def test_bad_input_is_refused_and_no_input_is_an_empty_diagram(native):
    square = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], dtype=np.int64)
    with pytest.raises(ValueError, match=r"\(n, 2\)"):
        native.voronoi(square, square[:3])
    with pytest.raises(ValueError, match="32 bits"):
        native.voronoi(square * 2**31, np.roll(square, -1, axis=0))
    vxy, edges, flags, cells, _ = native.voronoi(np.zeros((0, 2), np.int64), np.zeros((0, 2), np.int64))
    assert vxy.shape == (0, 2) and edges.shape == (0, 4) and flags.shape == (0, 2) and cells.shape == (0, 3)


@given(st.integers(0, 2**32 - 1), st.integers(1, 30), st.integers(0, 60))
def test_random_graphs_give_identical_chains(switch, seed, n_vertices, n_pieces):
    """Any multigraph (loops, repeated pieces, paths and cycles of degree-2 vertices) chains alike."""
    rng = np.random.default_rng(seed)
    pieces = rng.integers(0, n_vertices, size=(n_pieces, 2)).astype(np.int64)
    if n_pieces and rng.random() < 0.5:  # add a cycle of degree-2 vertices only, away from the rest
        ring = np.arange(n_vertices, n_vertices + 5)
        pieces = np.vstack([pieces, np.column_stack([ring, np.roll(ring, -1)])])
        n_vertices += 5
    got, expected = switch(graph.chains, n_vertices, pieces)
    for k in ("node_vertex", "edge_nodes", "piece_order", "piece_flip", "edge_piece_offsets"):
        g, e = getattr(got, k), getattr(expected, k)
        assert g.dtype == e.dtype and g.shape == e.shape and np.array_equal(g, e), k
    # every piece in exactly one chain
    assert sorted(got.piece_order.tolist()) == list(range(len(pieces)))


def test_chains_refuse_vertices_out_of_range(native):
    with pytest.raises(ValueError, match="out of range"):
        native.chains(3, np.array([[0, 3]], dtype=np.int64))
