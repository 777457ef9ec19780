"""Building the skeleton (medialedit.core.medial.build), pinned down for the mutation run of docs/testing.md: the
result is immutable and timed, on both paths (the native core when built, and the pure Python steps).
"""

from __future__ import annotations

import time

import numpy as np
import pytest
import shapely

from medialedit import _native
from medialedit.core.errors import SkeletonError
from medialedit.core.medial import build_skeleton
from medialedit.core.medial.build import _skeleton
from medialedit.core.medial.segments import prepare_input

ARRAYS = ("nodes", "node_radius", "node_degree", "edge_nodes", "edge_offsets", "points", "sites", "site_is_point",
          "piece_edge", "piece_sites", "piece_offsets", "piece_curved")


@pytest.mark.parametrize("pure", [False, True])
def test_the_skeleton_is_read_only_and_timed(monkeypatch, pure):
    if pure:
        monkeypatch.setattr(_native, "core", None)
    t0 = time.perf_counter()
    sk = build_skeleton(shapely.box(0, 0, 30, 10).union(shapely.box(10, 10, 20, 30)))
    wall = time.perf_counter() - t0
    for name in ARRAYS:
        a = getattr(sk, name)
        assert not a.flags.writeable, name
        with pytest.raises(ValueError, match="read-only"):
            a[(0,) * a.ndim] = a[(0,) * a.ndim]
    assert set(sk.timings) == {"voronoi", "graph"} and all(0 <= t <= wall for t in sk.timings.values())
    assert sk.timings["voronoi"] + sk.timings["graph"] <= wall
    assert sk.scale == 1.0 and sk.figure.equals(shapely.box(0, 0, 30, 10).union(shapely.box(10, 10, 20, 30)))


def test_an_empty_graph_is_refused():
    inp = prepare_input(shapely.box(0, 0, 4, 4))
    empty = {k: np.zeros((0, 2)) for k in ("nodes", "edge_nodes")}
    with pytest.raises(SkeletonError, match="^the figure has no skeleton$"):
        _skeleton(inp, dict(empty, points=np.zeros((0, 3))), 0.0, 0.0)
    with pytest.raises(SkeletonError, match="^the figure has no skeleton$"):
        _skeleton(inp, {"nodes": np.zeros((1, 2)), "edge_nodes": np.zeros((0, 2))}, 0.0, 0.0)


_TOUCHING = [
    # two parts touching at a corner: two components, none through the corner
    (shapely.MultiPolygon([shapely.box(0, 0, 10, 10), shapely.box(10, 10, 30, 20)]), 2, 0, True),
    # three parts in a diagonal chain: two shared corners, so two extra nodes
    (shapely.MultiPolygon([shapely.box(0, 0, 10, 10), shapely.box(10, 10, 20, 20), shapely.box(20, 20, 36, 30)]), 3, 0,
     True),
    # a hole touching the exterior at a vertex of both: no loop around it
    (shapely.Polygon([(0, 0), (30, 0), (30, 30), (0, 30)], [[(0, 0), (15, 8), (8, 15)]]), 1, 0, True),
    # a hole touching another at a (reflex) vertex of both, and one free hole: two loops
    (shapely.Polygon([(0, 0), (60, 0), (60, 30), (0, 30)],
                     [[(5, 5), (20, 5), (20, 25)], [(20, 25), (35, 25), (35, 5)], [(45, 10), (55, 10), (50, 20)]]),
     1, 2, False),
]


@pytest.mark.parametrize(("fig", "parts", "loops", "convex"), _TOUCHING)
@pytest.mark.parametrize("pure", [False, True])
def test_corners_shared_by_rings_get_a_node_per_piece(monkeypatch, fig, parts, loops, convex, pure):
    assert fig.is_valid
    if pure:
        monkeypatch.setattr(_native, "core", None)
    sk = build_skeleton(fig)
    sk.check()
    assert int(sk.components().max()) + 1 == parts and sk.cycle_count() == loops
    # every node of radius 0 is a corner with exactly one edge: the skeleton never runs through a corner
    corners = np.flatnonzero(sk.node_radius == 0)
    assert len(corners) and np.all(sk.node_degree[corners] == 1)
    shared = [p for p in shapely.get_coordinates(fig.boundary).tolist()
              if sum(np.hypot(*(sk.nodes[corners] - p).T) == 0) > 1]
    # a shared convex corner is the end of several edges, each at its own node (a reflex one ends none)
    assert bool(shared) == convex
