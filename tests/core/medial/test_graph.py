"""Graph chains (medialedit.core.medial.graph): the incidence lists and the merging of Voronoi pieces into graph
edges through vertices of degree 2, on small hand-built graphs and random multigraphs.

Oracles: brute-force incidence lists, walking every chain piece by piece, and scipy.sparse.csgraph for the
connected components (contracting degree-2 vertices keeps the components and the cycle rank).
"""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from medialedit.core.medial.graph import Chains, chains, incidence


def _pieces(*pairs) -> np.ndarray:
    return np.array(pairs, dtype=np.int64).reshape(-1, 2)


def _walk(ch: Chains, pieces: np.ndarray, e: int) -> list[int]:
    """The Voronoi vertices along edge e, from node u to node v, read from its oriented pieces."""
    seq = ch.piece_order[ch.edge_piece_offsets[e] : ch.edge_piece_offsets[e + 1]]
    flips = ch.piece_flip[ch.edge_piece_offsets[e] : ch.edge_piece_offsets[e + 1]]
    verts = []
    for p, f in zip(seq.tolist(), flips.tolist(), strict=True):
        a, b = pieces[p][::-1] if f else pieces[p]
        if verts:
            assert verts[-1] == a, "consecutive pieces must share a vertex"
        else:
            verts.append(int(a))
        verts.append(int(b))
    return verts


def _check(n: int, pieces: np.ndarray) -> Chains:
    """Every invariant of :func:`chains` on any multigraph."""
    ch = chains(n, pieces)
    q = len(pieces)
    deg = np.bincount(pieces.ravel(), minlength=n)
    assert sorted(ch.piece_order.tolist()) == list(range(q))  # every piece exactly once
    assert ch.edge_piece_offsets[0] == 0 and ch.edge_piece_offsets[-1] == q
    assert np.all(np.diff(ch.edge_piece_offsets) >= 1)
    assert len(ch.piece_flip) == q and len(ch.edge_piece_offsets) == len(ch.edge_nodes) + 1
    assert len(set(ch.node_vertex.tolist())) == len(ch.node_vertex)
    # every vertex of degree other than 0 and 2 is a node
    assert set(np.flatnonzero((deg != 2) & (deg != 0)).tolist()) <= set(ch.node_vertex.tolist())
    node_set = set(ch.node_vertex.tolist())
    for e in range(len(ch.edge_nodes)):
        verts = _walk(ch, pieces, e)
        u, v = ch.edge_nodes[e]
        assert verts[0] == ch.node_vertex[u] and verts[-1] == ch.node_vertex[v]
        # inside a chain: degree-2 vertices that are not nodes
        assert all(deg[w] == 2 and w not in node_set for w in verts[1:-1])
    # contracting keeps the components (over the vertices in use) and the cycle rank
    used = np.flatnonzero(deg > 0)
    if len(used):
        g = coo_matrix((np.ones(q), (pieces[:, 0], pieces[:, 1])), shape=(n, n))
        labels = connected_components(g, directed=False)[1]
        comps = len(np.unique(labels[used]))
        nn, ne = len(ch.node_vertex), len(ch.edge_nodes)
        en = ch.edge_nodes
        h = coo_matrix((np.ones(ne), (en[:, 0], en[:, 1])), shape=(nn, nn))
        assert connected_components(h, directed=False)[0] == comps
        assert ne - nn == q - len(used)
    return ch


def test_a_path_is_one_edge_in_order():
    pieces = _pieces((0, 1), (2, 1), (2, 3))  # the middle piece runs backwards
    ch = _check(4, pieces)
    assert ch.edge_nodes.tolist() == [[0, 1]] and ch.node_vertex.tolist() == [0, 3]
    assert ch.piece_order.tolist() == [0, 1, 2] and ch.piece_flip.tolist() == [False, True, False]


def test_a_star_has_one_edge_per_arm():
    pieces = _pieces((0, 1), (1, 2), (0, 3), (4, 0), (4, 5))
    ch = _check(6, pieces)
    ends = sorted(sorted(ch.node_vertex[list(uv)].tolist()) for uv in ch.edge_nodes)
    assert ends == [[0, 2], [0, 3], [0, 5]]
    assert ch.node_vertex[0] == 0  # the first vertex of degree other than 2 is node 0


def test_a_lollipop_has_a_loop_edge():
    # a triangle 0-1-2 with a stick 0-3: vertex 0 has degree 3, the loop comes back to it
    pieces = _pieces((0, 1), (1, 2), (2, 0), (0, 3))
    ch = _check(4, pieces)
    loops = [e for e, (u, v) in enumerate(ch.edge_nodes.tolist()) if u == v]
    assert len(loops) == 1 and len(ch.edge_nodes) == 2
    assert _walk(ch, pieces, loops[0]) in ([0, 1, 2, 0], [0, 2, 1, 0])


def test_a_theta_graph_has_three_edges_between_two_nodes():
    pieces = _pieces((0, 2), (2, 1), (0, 3), (3, 4), (4, 1), (1, 0))
    ch = _check(5, pieces)
    assert sorted(ch.node_vertex.tolist()) == [0, 1]
    assert len(ch.edge_nodes) == 3
    assert sorted(len(_walk(ch, pieces, e)) for e in range(3)) == [2, 3, 4]


def test_a_cycle_of_degree_two_vertices_gets_one_node():
    pieces = _pieces((3, 4), (4, 5), (5, 3))
    ch = _check(7, pieces)  # vertices 0-2 and 6 are unused
    assert len(ch.node_vertex) == 1 and ch.node_vertex[0] in (3, 4, 5)
    assert ch.edge_nodes.tolist() == [[0, 0]]
    verts = _walk(ch, pieces, 0)
    assert verts[0] == verts[-1] and sorted(verts[:-1]) == [3, 4, 5]


def test_two_components_and_unused_vertices():
    pieces = _pieces((5, 6), (6, 7), (1, 2))
    ch = _check(9, pieces)
    assert len(ch.edge_nodes) == 2 and sorted(ch.node_vertex.tolist()) == [1, 2, 5, 7]


def test_empty_input():
    ch = chains(3, _pieces())
    assert ch.edge_nodes.shape == (0, 2) and len(ch.node_vertex) == 0 and ch.edge_piece_offsets.tolist() == [0]


@given(st.integers(1, 9).flatmap(
    lambda n: st.tuples(st.just(n), st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)),
                                             min_size=0, max_size=14))))
def test_random_multigraphs_keep_every_invariant(case):
    n, pairs = case
    pieces = _pieces(*[(a, b) for a, b in pairs if a != b])  # Voronoi pieces join two distinct vertices
    _check(n, pieces)


@given(st.integers(1, 8).flatmap(
    lambda n: st.tuples(st.just(n), st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)),
                                             max_size=12))))
def test_incidence_lists_every_edge_at_both_ends(case):
    n, pairs = case
    a = np.array([p[0] for p in pairs], dtype=np.int64)
    b = np.array([p[1] for p in pairs], dtype=np.int64)
    start, items = incidence(n, a, b)
    assert start.shape == (n + 1,) and start[0] == 0 and start[-1] == 2 * len(pairs)
    for w in range(n):
        expected = sorted([i for i, p in enumerate(pairs) if p[0] == w] + [i for i, p in enumerate(pairs) if p[1] == w])
        assert sorted(items[start[w] : start[w + 1]].tolist()) == expected  # a loop edge twice
