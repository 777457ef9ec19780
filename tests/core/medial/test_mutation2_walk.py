"""The fallback walks of ``medial.walk`` (the depth-first walk and the components pass), pinned down for the
mutation run of docs/testing.md.

Since the forest path answers every walk, the fallbacks run only when the forest is refused; here they are called
directly (and through :func:`reached_nodes` with the forest withheld) and compared with a breadth-first search
written here, on seeded random multigraphs with loops, parallel edges and several components, below and above
:data:`~medialedit.core.medial.walk.WALK_DEPTH_FIRST` nodes.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from scipy.sparse.csgraph import breadth_first_order

from medialedit.core.medial import Side, Skeleton, walk
from medialedit.core.medial.walk import (
    _CACHED_NODES,
    WALK_DEPTH_FIRST,
    _components,
    _depth_first,
    _labels_without,
    fragment_minimum,
    reached_nodes,
    walk_fragment,
)
from tests.core.medial._graphs import Graph, node_point, oracle, point_inside


def _random_graph(seed: int, n: int) -> Graph:
    """A random spanning path cut in two, a few chords, loops and repeated edges."""
    rng = np.random.default_rng(seed)
    cut = int(rng.integers(1, n))
    pairs = [(k, k + 1) for k in range(n - 1) if k != cut - 1]
    extra = rng.integers(0, n, size=(int(rng.integers(0, 6)), 2)).tolist()
    pairs += [tuple(p) for p in extra]
    if rng.random() < 0.5:
        pairs += [pairs[int(rng.integers(len(pairs)))]]  # a parallel edge
    if rng.random() < 0.5:
        k = int(rng.integers(n))
        pairs += [(k, k)]  # a loop edge
    return Graph(np.array(pairs, dtype=np.int64).reshape(-1, 2), n)


def _cases(g: Graph):
    """Every (edge, far, blocked) of a non-loop edge, both ways."""
    en = g.edge_nodes
    for e, (u, v) in enumerate(en.tolist()):
        if u != v:
            yield e, v, u
            yield e, u, v


_GRAPHS = [_random_graph(s, n) for s, n in enumerate([3, 5, 8, 12, 20, WALK_DEPTH_FIRST - 2, WALK_DEPTH_FIRST + 9])]


@pytest.mark.parametrize("g", _GRAPHS, ids=lambda g: f"n{g.n_nodes}")
def test_the_components_pass_is_the_breadth_first_walk(g):
    for e, far, blocked in _cases(g):
        seen, returned = _components(g, e, far, blocked)
        want_seen, want_returned = oracle(g.edge_nodes, g.n_nodes, e, far, blocked)
        assert seen.dtype == bool and np.array_equal(seen, want_seen), (e, far, blocked)
        assert returned is want_returned, (e, far, blocked)


@pytest.mark.parametrize("g", _GRAPHS, ids=lambda g: f"n{g.n_nodes}")
def test_the_depth_first_walk_is_the_breadth_first_walk_or_gives_up_past_its_size(g):
    for e, far, blocked in _cases(g):
        got = _depth_first(g, e, far, blocked)
        want_seen, want_returned = oracle(g.edge_nodes, g.n_nodes, e, far, blocked)
        if int(want_seen.sum()) > WALK_DEPTH_FIRST:
            assert got is None, (e, far, blocked)
            continue
        assert got is not None, (e, far, blocked)
        seen, returned = got
        assert np.array_equal(seen, want_seen) and returned is want_returned, (e, far, blocked)


@pytest.mark.parametrize("size", [WALK_DEPTH_FIRST - 1, WALK_DEPTH_FIRST, WALK_DEPTH_FIRST + 1])
def test_the_depth_first_walk_gives_up_exactly_past_walk_depth_first_nodes(size):
    # a path 0 - 1 - ... - size: leaving node 0 along edge 0 reaches exactly `size` nodes
    g = Graph(np.array([(k, k + 1) for k in range(size)], dtype=np.int64), size + 1)
    got = _depth_first(g, 0, 1, 0)
    if size > WALK_DEPTH_FIRST:
        assert got is None
    else:
        assert got is not None
        assert np.flatnonzero(got[0]).tolist() == list(range(1, size + 1)) and got[1] is False


@pytest.mark.parametrize("g", _GRAPHS, ids=lambda g: f"n{g.n_nodes}")
def test_reached_nodes_without_a_forest_falls_back_to_the_same_walks(g):
    g.__dict__["_forest"] = None  # as if the traversal had been refused
    for e, far, blocked in _cases(g):
        seen, returned = reached_nodes(g, e, far, blocked)
        want_seen, want_returned = oracle(g.edge_nodes, g.n_nodes, e, far, blocked)
        assert np.array_equal(seen, want_seen) and returned is want_returned, (e, far, blocked)


def test_component_labels_are_cached_per_blocked_node_and_the_cache_stays_bounded():
    n = 3 * _CACHED_NODES
    en = np.array([(k, k + 1) for k in range(n - 1)], dtype=np.int64)
    g = Graph(en, n)
    for b in range(1, n - 1):
        off = (en[:, 0] != b) & (en[:, 1] != b)
        labels = _labels_without(g, b, off)
        # a path cut at b: the nodes before b, b alone, the nodes after b
        assert len(set(labels[:b].tolist())) == 1 and len(set(labels[b + 1 :].tolist())) == 1
        assert len({int(labels[0]), int(labels[b]), int(labels[-1])}) == 3
        cache = g.__dict__["_labels_without"]
        assert cache[b] is labels and len(cache) <= _CACHED_NODES
        assert _labels_without(g, b, off) is labels  # read back, not recomputed
    # the cache is emptied when full, before the next entry: after k entries it holds (k - 1) % size + 1
    assert len(g.__dict__["_labels_without"]) == (n - 3) % _CACHED_NODES + 1


def _skeleton(g: Graph) -> Skeleton:
    """A skeleton with only the graph of ``g`` filled in (two samples per edge, one straight piece each)."""
    en, n = g.edge_nodes, g.n_nodes
    E = len(en)
    return Skeleton(
        figure=shapely.box(0, 0, 1, 1), nodes=np.column_stack([np.arange(n, dtype=float), np.zeros(n)]),
        node_radius=np.ones(n), node_degree=np.bincount(en.ravel(), minlength=n), edge_nodes=en,
        edge_offsets=np.arange(0, 2 * E + 1, 2), points=np.zeros((2 * E, 3)), sites=np.zeros((2, 4)),
        site_is_point=np.array([False, True]), piece_edge=np.arange(E), piece_sites=np.zeros((E, 2), np.int64),
        piece_offsets=np.arange(0, 2 * E + 1, 2), piece_curved=np.zeros(E, bool),
    )


def _joints(g: Graph):
    """(point, side, blocked, far) for both ends of every edge and both directions inside it (loops too)."""
    for e, (u, v) in enumerate(g.edge_nodes.tolist()):
        for forward in (True, False):
            near, far = (u, v) if forward else (v, u)
            side = Side(e, far, (0, 0), np.zeros((2, 2)), forward)
            yield node_point(near), side, near, far
            yield point_inside(e), side, near, far


def _want_edges(g: Graph, e: int, far: int, blocked: int, partial: bool) -> np.ndarray:
    """The walk's edges from the oracle: every edge at a reached node, ``e`` itself only at a node joint."""
    en = g.edge_nodes
    if en[e, 0] == en[e, 1]:
        return np.array([] if partial else [e], dtype=np.int64)
    seen, _ = oracle(en, g.n_nodes, e, far, blocked)
    edges = seen[en[:, 0]] | seen[en[:, 1]]
    edges[e] = not partial
    return np.flatnonzero(edges)


# graphs whose last node has no edge (an empty incidence range at the end) and with loop edges
_LOOPY = [
    Graph(np.array([[0, 0]]), 2),
    Graph(np.array([[0, 1], [1, 1], [1, 2], [2, 0], [0, 0]]), 4),
    Graph(np.array([[0, 1], [1, 2], [2, 3], [3, 3], [1, 4], [4, 5], [5, 1], [2, 6]]), 8),
]


@pytest.mark.parametrize("g", _GRAPHS + _LOOPY, ids=lambda g: f"n{g.n_nodes}e{len(g.edge_nodes)}")
@pytest.mark.parametrize("withheld", [False, True], ids=["forest", "fallback"])
def test_walks_and_fragment_minima_match_the_breadth_first_walk(g, withheld):
    sk = _skeleton(g)
    if withheld:
        sk.__dict__["_forest"] = None  # the fallback walks, from walk_fragment on
    rng = np.random.default_rng(len(g.edge_nodes))
    for _ in range(2):
        values = rng.permutation(len(g.edge_nodes)).astype(float)  # distinct values: any wrong edge shows
        for point, side, blocked, far in _joints(g):
            partial = point.node is None
            walk = walk_fragment(sk, point, side)
            want = _want_edges(g, side.edge, far, blocked, partial)
            assert walk.edges.dtype == np.int64 and walk.nodes.dtype == np.int64
            assert walk.edges.tolist() == want.tolist(), (point.node, point.edge, side)
            assert walk.partial_edge == (side.edge if partial else None)
            loop = g.edge_nodes[side.edge, 0] == g.edge_nodes[side.edge, 1]
            assert walk.returned is (True if loop else oracle(g.edge_nodes, g.n_nodes, side.edge, far, blocked)[1])
            rest = want[want != side.edge]
            expected = float(values[rest].min()) if len(rest) else np.inf
            assert fragment_minimum(sk, point, side, values) == expected, (point.node, point.edge, side)


def test_a_loop_edge_walk_inside_the_loop_has_no_whole_edge():
    sk = _skeleton(Graph(np.array([[0, 1], [1, 1]]), 2))
    for forward in (True, False):
        side = Side(1, 1, (0, 0), np.zeros((2, 2)), forward)
        walk = walk_fragment(sk, point_inside(1), side)
        assert walk.edges.dtype == np.int64 and walk.edges.tolist() == [] and walk.returned
        assert walk.nodes.tolist() == [1] and walk.partial_edge == 1
        assert fragment_minimum(sk, point_inside(1), side, np.array([5.0, 7.0])) == np.inf
        at_node = walk_fragment(sk, node_point(1), side)
        assert at_node.edges.tolist() == [1] and at_node.partial_edge is None
        assert fragment_minimum(sk, node_point(1), side, np.array([5.0, 7.0])) == np.inf


def test_fragment_minimum_refuses_a_side_of_another_edge_with_the_walks_message():
    sk = _skeleton(Graph(np.array([[0, 1], [1, 2]]), 3))
    side = Side(1, 2, (0, 0), np.zeros((2, 2)), True)
    with pytest.raises(ValueError, match="^the side does not belong to the point's edge$"):
        fragment_minimum(sk, point_inside(0), side, np.zeros(2))


def _breadth_first(graph, start, directed=True, return_predecessors=True):
    return breadth_first_order(graph, start, directed=directed, return_predecessors=return_predecessors)


@pytest.mark.parametrize(
    "pairs",
    [[(0, 1)], [(0, 1), (1, 2), (2, 0)], [(0, 1), (1, 2), (2, 3), (3, 1)], [(0, 1), (0, 1), (1, 2)]],
    ids=["edge", "triangle", "lollipop", "parallel"],
)
def test_a_traversal_that_is_not_depth_first_is_refused_and_the_walks_fall_back(pairs, monkeypatch):
    # a breadth-first traversal from the virtual root makes every node a tree of its own: every edge then joins
    # two subtrees, which a depth-first forest never does; the forest is refused, never trusted
    g = Graph(np.array(pairs, dtype=np.int64), 1 + int(np.max(pairs)))
    assert walk._make_forest(g) is not None
    monkeypatch.setattr(walk, "depth_first_order", _breadth_first)
    assert walk._make_forest(g) is None
    for e, far, blocked in _cases(g):
        seen, returned = reached_nodes(g, e, far, blocked)
        want_seen, want_returned = oracle(g.edge_nodes, g.n_nodes, e, far, blocked)
        assert np.array_equal(seen, want_seen) and returned is want_returned, (e, far, blocked)
