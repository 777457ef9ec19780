"""The fragment walk (medialedit.core.medial.walk), pinned down for the mutation run of docs/testing.md: both of
its ways (depth-first below ``WALK_DEPTH_FIRST`` nodes, connected components above) against a plain
breadth-first oracle on random multigraphs with loop edges, repeated edges and several components, and the loop
edge's shortcut.

The graphs are bare skeletons: the walk reads only the node count and the edge table.
"""

from __future__ import annotations

from collections import deque

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from medialedit.core.medial import Side, Skeleton, SkeletonPoint
from medialedit.core.medial.walk import WALK_DEPTH_FIRST, reached_nodes, walk_fragment
from tests.core.medial._graphs import node_point, point_inside


def _graph(n: int, edges: list[tuple[int, int]]) -> Skeleton:
    """A skeleton with only its graph filled in (two samples per edge, one straight piece each)."""
    en = np.array(edges, dtype=np.int64).reshape(-1, 2)
    E = len(en)
    nodes = np.column_stack([np.arange(n, dtype=float), np.zeros(n)])
    points = np.zeros((2 * E, 3))
    return Skeleton(
        figure=shapely.box(0, 0, 1, 1), nodes=nodes, node_radius=np.ones(n),
        node_degree=np.bincount(en.ravel(), minlength=n), edge_nodes=en,
        edge_offsets=np.arange(0, 2 * E + 1, 2), points=points, sites=np.zeros((2, 4)),
        site_is_point=np.array([False, True]), piece_edge=np.arange(E), piece_sites=np.zeros((E, 2), np.int64),
        piece_offsets=np.arange(0, 2 * E + 1, 2), piece_curved=np.zeros(E, bool),
    )


def _oracle(edges: list[tuple[int, int]], n: int, e: int, far: int, blocked: int) -> tuple[list[int], bool]:
    """Breadth-first from ``far``, never entering ``blocked`` nor taking edge ``e``; came back when another edge
    joins a reached node to ``blocked``."""
    seen, queue = {far}, deque([far])
    while queue:
        a = queue.popleft()
        for f, (u, v) in enumerate(edges):
            if f == e or a not in (u, v):
                continue
            b = v if a == u else u
            if b != blocked and b not in seen:
                seen.add(b)
                queue.append(b)
    back = any(f != e and ((u in seen and v == blocked) or (v in seen and u == blocked))
               for f, (u, v) in enumerate(edges))
    return sorted(seen), back


def _side(e: int, towards: int, forward: bool) -> Side:
    return Side(e, towards, (0, 0), np.zeros((2, 2)), forward)


@st.composite
def _graphs(draw):
    n = draw(st.one_of(st.integers(2, 12), st.integers(WALK_DEPTH_FIRST - 5, WALK_DEPTH_FIRST + 40)))
    # a spanning path of a random part, then random extra edges (loops and repeats allowed)
    cut = draw(st.integers(1, n))
    edges = [(k, k + 1) for k in range(cut - 1)] + [(k, k + 1) for k in range(cut, n - 1)]
    m = draw(st.integers(0, 12))
    node = st.integers(0, n - 1)
    edges += draw(st.lists(st.tuples(node, node), min_size=m, max_size=m))
    if not edges:
        edges = [(0, 1)]
    return n, edges


@given(_graphs(), st.data())
def test_walks_from_nodes_are_the_breadth_first_walks(graph, data):
    n, edges = graph
    sk = _graph(n, edges)
    for _ in range(4):
        e = data.draw(st.integers(0, len(edges) - 1))
        u, v = edges[e]
        forward = data.draw(st.booleans())
        joint, far = (u, v) if forward else (v, u)
        walk = walk_fragment(sk, node_point(joint), _side(e, far, forward))
        assert walk.partial_edge is None
        if u == v:
            assert walk.returned and walk.edges.tolist() == [e] and walk.nodes.tolist() == [u]
            continue
        nodes, back = _oracle(edges, n, e, far, joint)
        assert walk.nodes.tolist() == nodes and walk.returned == back
        touching = sorted({f for f, (a, b) in enumerate(edges) if a in nodes or b in nodes} | {e})
        assert walk.edges.tolist() == touching
        assert walk.nodes.dtype == np.int64 and walk.edges.dtype == np.int64
        # the components pass and the depth-first walk agree wherever the depth-first one answers
        seen, returned = reached_nodes(sk, e, far, joint)
        assert np.flatnonzero(seen).tolist() == nodes and returned == back


@given(_graphs(), st.data())
def test_walks_from_inside_an_edge_are_the_breadth_first_walks(graph, data):
    n, edges = graph
    sk = _graph(n, edges)
    e = data.draw(st.integers(0, len(edges) - 1))
    u, v = edges[e]
    for forward in (True, False):
        far, blocked = (v, u) if forward else (u, v)
        walk = walk_fragment(sk, point_inside(e), _side(e, far, forward))
        assert walk.partial_edge == e
        if u == v:
            assert walk.returned and walk.edges.tolist() == [] and walk.nodes.tolist() == [u]
            continue
        nodes, back = _oracle(edges, n, e, far, blocked)
        assert walk.nodes.tolist() == nodes and walk.returned == back
        touching = sorted({f for f, (a, b) in enumerate(edges) if (a in nodes or b in nodes) and f != e})
        assert walk.edges.tolist() == touching


def test_a_big_fragment_switches_to_components_with_the_same_answer():
    # a path of 3 * WALK_DEPTH_FIRST nodes closing into a cycle at node 0, plus a tail 0 - extra
    n = 3 * WALK_DEPTH_FIRST
    edges = [(k, k + 1) for k in range(n - 1)] + [(n - 1, 0), (0, n)]
    sk = _graph(n + 1, edges)
    for e, far, blocked in ((0, 1, 0), (len(edges) - 1, n, 0), (n // 2, n // 2 + 1, n // 2)):
        seen, returned = reached_nodes(sk, e, far, blocked)
        nodes, back = _oracle(edges, n + 1, e, far, blocked)
        assert np.flatnonzero(seen).tolist() == nodes and returned == back
    assert reached_nodes(sk, 0, 1, 0)[1] is True and len(_oracle(edges, n + 1, 0, 1, 0)[0]) == n - 1
    seen, returned = reached_nodes(sk, len(edges) - 1, n, 0)
    assert np.flatnonzero(seen).tolist() == [n] and returned is False


def test_a_side_along_another_edge_is_refused():
    sk = _graph(3, [(0, 1), (1, 2)])
    with pytest.raises(ValueError, match="^the side does not belong to the point's edge$"):
        walk_fragment(sk, point_inside(0), _side(1, 2, True))


def test_walks_are_cached_per_point_and_side_and_stay_right_past_the_cache_size():
    # a path 0 - 1 - ... - (n - 1) with a loop edge at node 0: every fragment is known by hand
    n = 150
    edges = [(k, k + 1) for k in range(n - 1)] + [(0, 0)]
    loop = n - 1
    sk = _graph(n, edges)
    first = walk_fragment(sk, node_point(5), _side(5, 6, True))
    assert walk_fragment(sk, node_point(5), _side(5, 6, True)) is first
    # the two directions of the loop edge, at its node and inside it, are four different walks
    at_node = [walk_fragment(sk, node_point(0), _side(loop, 0, f)) for f in (True, False)]
    inside = [walk_fragment(sk, point_inside(loop), _side(loop, 0, f)) for f in (True, False)]
    assert all(w.returned for w in at_node + inside)
    assert [w.partial_edge for w in at_node + inside] == [None, None, loop, loop]
    for _ in range(2):  # many more walks than the caches hold (walks and component labels)
        for k in range(1, n - 1):
            ahead = walk_fragment(sk, node_point(k), _side(k, k + 1, True))
            assert ahead.nodes.tolist() == list(range(k + 1, n)) and not ahead.returned
            assert ahead.edges.tolist() == list(range(k, n - 1))
            behind = walk_fragment(sk, node_point(k), _side(k - 1, k - 1, False))
            assert behind.nodes.tolist() == list(range(k)) and not behind.returned
            assert behind.edges.tolist() == [*range(k), loop]
            mid = SkeletonPoint(x=k + 0.5, y=0.0, r=1.0, node=None, edge=k, piece=k, distance=0.0,
                                tangents=np.zeros((2, 2)), sites=(0, 0))
            part = walk_fragment(sk, mid, _side(k, k, False))
            assert part.nodes.tolist() == list(range(k + 1)) and part.edges.tolist() == [*range(k), loop]
