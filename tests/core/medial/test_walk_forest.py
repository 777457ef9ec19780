"""Walks read off the depth-first forest (``medial.walk``) against a plain breadth-first search written here.

Random multigraphs (loops, parallel edges, several components, cycles) stand in for skeletons: every node, every
edge leaving it, the nodes reached with the node removed and whether an edge comes back. On real skeletons,
:func:`~medialedit.core.medial.walk.fragment_minimum` must equal the minimum over the walk's own edges.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from medialedit.core.medial import build_skeleton
from medialedit.core.medial.walk import _forest, fragment_minimum, reached_nodes
from medialedit.core.raster import trace_boundary
from tests.core._skeletons import probe_points, random_skeleton
from tests.core.medial._graphs import Graph, graphs, oracle


@settings(max_examples=300, deadline=None)
@given(graphs(14))
def test_forest_walks_are_the_breadth_first_walks(g):
    assert _forest(g) is not None  # scipy's traversal is a true depth-first one: the fast path is the one tested
    en = g.edge_nodes
    for b in range(g.n_nodes):
        for e in np.flatnonzero((en[:, 0] == b) | (en[:, 1] == b)).tolist():
            far = int(en[e, 1] if en[e, 0] == b else en[e, 0])
            if far == b:
                continue  # a loop edge: the walk settles it before searching
            seen, returned = reached_nodes(g, e, far, b)
            want_seen, want_returned = oracle(en, g.n_nodes, e, far, b)
            assert np.array_equal(seen, want_seen), (b, e)
            assert returned == want_returned, (b, e)


def test_a_parallel_edge_comes_back_and_a_bridge_does_not():
    g = Graph(np.array([[0, 1], [1, 2], [1, 2], [2, 3]]), 4)
    assert reached_nodes(g, 1, 2, 1)[1]  # the other edge 1-2 leads back to 1
    seen, returned = reached_nodes(g, 0, 0, 1)
    assert not returned and seen.tolist() == [True, False, False, False]
    seen, returned = reached_nodes(g, 3, 3, 2)
    assert not returned and seen.tolist() == [False, False, False, True]


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(6, 24), st.integers(6, 24))
def test_fragment_minimum_is_the_minimum_over_the_walk(seed, h, w):
    rng = np.random.default_rng(seed)
    sk = random_skeleton(rng, h, w, 0.6)
    values = rng.random(sk.n_edges)
    for point in probe_points(sk):
        for side in sk.sides(point):
            edges = sk.walk(point, side).edges
            want = values[edges[edges != side.edge]].min(initial=np.inf)
            assert fragment_minimum(sk, point, side, values) == want


def test_fragment_minimum_refuses_a_side_of_another_edge():
    mask = np.zeros((20, 30), dtype=bool)
    mask[5:15, 3:27] = True
    sk = build_skeleton(trace_boundary(mask).figure)
    pts = sk.edge_points(int(np.argmax([len(sk.edge_points(k)) for k in range(sk.n_edges)])))
    inside = sk.nearest_point(*(0.5 * (pts[0, :2] + pts[1, :2])))
    assert inside.node is None
    other = next(s for k in range(sk.n_nodes) for s in sk.sides(sk.node_point(k)) if s.edge != inside.edge)
    with pytest.raises(ValueError):
        fragment_minimum(sk, inside, other, np.zeros(sk.n_edges))
