"""Merging Voronoi pieces into skeleton graph edges through the Voronoi vertices of degree 2."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Chains:
    """Pieces grouped into graph edges.

    Attributes
    ----------
    node_vertex : (N,) Voronoi vertex of each graph node.
    edge_nodes : (E, 2) node numbers (u, v) of each graph edge.
    piece_order : (Q,) the pieces, edge after edge, each edge's pieces in order from u to v.
    piece_flip : (Q,) bool, True when piece ``piece_order[i]`` runs from its end to its start along the edge.
    edge_piece_offsets : (E + 1,) edge e's pieces are ``piece_order[edge_piece_offsets[e]:edge_piece_offsets[e+1]]``.
    """

    node_vertex: np.ndarray
    edge_nodes: np.ndarray
    piece_order: np.ndarray
    piece_flip: np.ndarray
    edge_piece_offsets: np.ndarray


def incidence(n_vertices: int, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """CSR incidence of undirected edges a[i]-b[i]: edges at vertex w are ``items[start[w]:start[w+1]]``."""
    ends = np.concatenate([a, b])
    ids = np.concatenate([np.arange(len(a)), np.arange(len(a))])
    order = np.argsort(ends, kind="stable")
    start = np.searchsorted(ends[order], np.arange(n_vertices + 1))
    return start, ids[order]


def chains(n_vertices: int, pieces: np.ndarray) -> Chains:
    """Group pieces (Q, 2) between Voronoi vertices into maximal chains through vertices of degree 2.

    Graph nodes are the vertices of degree other than 2; a loop made only of degree-2 vertices (it cannot occur
    in the skeleton of a polygon, whose loops always meet a branch) gets one of its vertices as a node.
    """
    a = pieces[:, 0]
    b = pieces[:, 1]
    deg = np.bincount(a, minlength=n_vertices) + np.bincount(b, minlength=n_vertices)
    start, items = incidence(n_vertices, a, b)
    is_node = (deg != 2).tolist()
    al, bl, sl, il = a.tolist(), b.tolist(), start.tolist(), items.tolist()
    used = [False] * len(al)
    node_of = {}
    edge_nodes: list[tuple[int, int]] = []
    order: list[int] = []
    flips: list[bool] = []
    offsets = [0]

    def node(w: int) -> int:
        k = node_of.get(w)
        if k is None:
            k = node_of[w] = len(node_of)
        return k

    def follow(u: int, p: int) -> None:
        cur = u
        while True:
            used[p] = True
            if al[p] == cur:
                nxt, flip = bl[p], False
            else:
                nxt, flip = al[p], True
            order.append(p)
            flips.append(flip)
            if is_node[nxt]:
                break
            i0 = sl[nxt]
            p = il[i0] if il[i0] != p else il[i0 + 1]
            cur = nxt
        edge_nodes.append((node(u), node(nxt)))
        offsets.append(len(order))

    for u in np.flatnonzero(deg != 2).tolist():
        if deg[u] == 0:
            continue
        node(u)
        for i in range(sl[u], sl[u + 1]):
            p = il[i]
            if not used[p]:
                follow(u, p)
    for p in range(len(al)):
        if not used[p]:  # a loop of degree-2 vertices only
            u = al[p]
            is_node[u] = True
            node(u)
            follow(u, p)
    node_vertex = np.empty(len(node_of), dtype=np.int64)
    for w, k in node_of.items():
        node_vertex[k] = w
    return Chains(
        node_vertex=node_vertex,
        edge_nodes=np.array(edge_nodes, dtype=np.int64).reshape(-1, 2),
        piece_order=np.array(order, dtype=np.int64),
        piece_flip=np.array(flips, dtype=bool),
        edge_piece_offsets=np.array(offsets, dtype=np.int64),
    )
