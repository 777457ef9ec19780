"""The per-node minima that ``medial.walk`` keeps for many sides measured against the same per-edge values.

:func:`~medialedit.core.medial.walk.fragment_minimum` given :func:`~medialedit.core.medial.walk.node_minima` made
once, against the same call without them and against the minimum over the walk's own edges, on random multigraphs
(loops, parallel edges, several components) and real skeletons with holes.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from medialedit.core.medial import Side, SkeletonPoint
from medialedit.core.medial.walk import fragment_minimum, node_minima, walk_fragment
from tests.core._skeletons import probe_points, random_skeleton
from tests.core.medial._graphs import Graph, graphs


def _node_sides(g: Graph) -> list[tuple[SkeletonPoint, Side]]:
    out = []
    en = g.edge_nodes
    for b in range(g.n_nodes):
        point = SkeletonPoint(0.0, 0.0, 1.0, b, None, None, 0.0, np.zeros((2, 2)), ())
        for e in np.flatnonzero((en[:, 0] == b) | (en[:, 1] == b)).tolist():
            forward = bool(en[e, 0] == b)
            far = int(en[e, 1] if forward else en[e, 0])
            out.append((point, Side(e, far, (0, 0), np.zeros((2, 2)), forward)))
    return out


@settings(max_examples=150, deadline=None)
@given(graphs(16), st.integers(0, 2**32 - 1))
def test_fragment_minimum_with_kept_minima_is_the_walks_minimum(g, seed):
    values = np.random.default_rng(seed).permutation(len(g.edge_nodes)).astype(float)  # distinct: a wrong edge shows
    minima = node_minima(g, values)
    assert minima is not None and minima.shape == (g.n_nodes,)
    for point, side in _node_sides(g):
        edges = walk_fragment(g, point, side).edges
        want = float(values[edges[edges != side.edge]].min(initial=np.inf))
        assert fragment_minimum(g, point, side, values, minima) == want, (point.node, side)
        assert fragment_minimum(g, point, side, values) == want


def test_node_minima_without_a_forest_is_none_and_the_walks_answer():
    g = Graph(np.array([[0, 1], [1, 2], [2, 0], [2, 3]]), 4)
    g.__dict__["_forest"] = None
    values = np.array([4.0, 3.0, 2.0, 1.0])
    assert node_minima(g, values) is None
    point = SkeletonPoint(0.0, 0.0, 1.0, 2, None, None, 0.0, np.zeros((2, 2)), ())
    side = Side(1, 1, (0, 0), np.zeros((2, 2)), False)
    # from node 2 along edge 1: nodes 1 and 0, so edges 0 and 2 (which comes back to 2); edge 1 is the side's
    assert fragment_minimum(g, point, side, values, None) == 2.0
    assert fragment_minimum(g, point, side, values, np.zeros(4)) == 2.0  # minima are not read without a forest


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(8, 26), st.integers(8, 26))
def test_kept_minima_answer_every_side_of_a_skeleton_as_the_walk(seed, h, w):
    rng = np.random.default_rng(seed)
    sk = random_skeleton(rng, h, w, 0.7)  # holes, and so loops
    values = rng.random(sk.n_edges)
    minima = node_minima(sk, values)
    for point in probe_points(sk):
        for side in sk.sides(point):
            edges = sk.walk(point, side).edges
            want = values[edges[edges != side.edge]].min(initial=np.inf)
            assert fragment_minimum(sk, point, side, values, minima) == want
