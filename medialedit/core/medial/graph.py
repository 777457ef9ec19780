"""Merging Voronoi pieces into skeleton graph edges through the Voronoi vertices of degree 2."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from medialedit import _native


@dataclass(frozen=True)
class Chains:
    """Pieces grouped into graph edges.

    Parameters
    ----------
    node_vertex : ndarray (N,) int
        The Voronoi vertex of each graph node.
    edge_nodes : ndarray (E, 2) int
        The node numbers (u, v) of each graph edge.
    piece_order : ndarray (Q,) int
        The pieces, edge after edge, each edge's pieces in order from u to v.
    piece_flip : ndarray (Q,) bool
        True when piece ``piece_order[i]`` runs from its end to its start along the edge.
    edge_piece_offsets : ndarray (E + 1,) int
        Edge e's pieces are ``piece_order[edge_piece_offsets[e]:edge_piece_offsets[e+1]]``.
    """

    node_vertex: np.ndarray
    edge_nodes: np.ndarray
    piece_order: np.ndarray
    piece_flip: np.ndarray
    edge_piece_offsets: np.ndarray


def incidence(n_vertices: int, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The CSR incidence of undirected edges a[i]-b[i].

    Parameters
    ----------
    n_vertices : int
        The number of vertices.
    a, b : ndarray (m,) int
        The ends of each edge.

    Returns
    -------
    start : ndarray (n_vertices + 1,) int
        The edges at vertex w are ``items[start[w]:start[w+1]]``.
    items : ndarray (2 m,) int
        Edge numbers (a loop edge appears twice at its vertex).
    """
    ends = np.concatenate([a, b])
    ids = np.concatenate([np.arange(len(a)), np.arange(len(a))])
    order = np.argsort(ends, kind="stable")
    start = np.searchsorted(ends[order], np.arange(n_vertices + 1))
    return start, ids[order]


def chains(n_vertices: int, pieces: np.ndarray) -> Chains:
    """Group pieces (Q, 2) between Voronoi vertices into maximal chains through vertices of degree 2.

    Graph nodes are the vertices of degree other than 2; a loop made only of degree-2 vertices (it cannot occur
    in the skeleton of a polygon, whose loops always meet a branch) gets one of its vertices as a node.

    Parameters
    ----------
    n_vertices : int
        The number of Voronoi vertices.
    pieces : ndarray (Q, 2) int
        The vertex numbers (start, end) of each piece.

    Returns
    -------
    Chains
        The graph's nodes and edges, and the pieces of each edge in order.
    """
    if _native.core is not None:  # the same walk in C++ (the cross-check tests compare both)
        return Chains(*_native.core.chains(n_vertices, pieces))
    a = pieces[:, 0]
    b = pieces[:, 1]
    deg = np.bincount(a, minlength=n_vertices) + np.bincount(b, minlength=n_vertices)
    walker = _ChainWalker(n_vertices, a, b, deg)
    for u in np.flatnonzero(deg != 2).tolist():
        if deg[u] == 0:
            continue
        walker.node(u)
        for i in range(walker.start[u], walker.start[u + 1]):
            p = walker.items[i]
            if not walker.used[p]:
                walker.follow(u, p)
    for p in range(len(walker.a)):
        if not walker.used[p]:  # a loop of degree-2 vertices only
            u = walker.a[p]
            walker.is_node[u] = True
            walker.node(u)
            walker.follow(u, p)
    return walker.result()


class _ChainWalker:
    """The state of :func:`chains`: plain Python lists, for speed, and the chains found so far."""

    def __init__(self, n_vertices: int, a: np.ndarray, b: np.ndarray, deg: np.ndarray) -> None:
        start, items = incidence(n_vertices, a, b)
        self.is_node = (deg != 2).tolist()
        self.a, self.b, self.start, self.items = a.tolist(), b.tolist(), start.tolist(), items.tolist()
        self.used = [False] * len(self.a)
        self.node_of: dict[int, int] = {}
        self.edge_nodes: list[tuple[int, int]] = []
        self.order: list[int] = []
        self.flips: list[bool] = []
        self.offsets = [0]

    def node(self, w: int) -> int:
        """The node number of vertex w (a new one the first time)."""
        k = self.node_of.get(w)
        if k is None:
            k = self.node_of[w] = len(self.node_of)
        return k

    def follow(self, u: int, p: int) -> None:
        """Record the chain that leaves node vertex u through piece p, up to the next node vertex."""
        al, bl, sl, il = self.a, self.b, self.start, self.items
        cur = u
        while True:
            self.used[p] = True
            if al[p] == cur:
                nxt, flip = bl[p], False
            else:
                nxt, flip = al[p], True
            self.order.append(p)
            self.flips.append(flip)
            if self.is_node[nxt]:
                break
            i0 = sl[nxt]
            p = il[i0] if il[i0] != p else il[i0 + 1]
            cur = nxt
        self.edge_nodes.append((self.node(u), self.node(nxt)))
        self.offsets.append(len(self.order))

    def result(self) -> Chains:
        """The chains as arrays."""
        node_vertex = np.empty(len(self.node_of), dtype=np.int64)
        for w, k in self.node_of.items():
            node_vertex[k] = w
        return Chains(
            node_vertex=node_vertex,
            edge_nodes=np.array(self.edge_nodes, dtype=np.int64).reshape(-1, 2),
            piece_order=np.array(self.order, dtype=np.int64),
            piece_flip=np.array(self.flips, dtype=bool),
            edge_piece_offsets=np.array(self.offsets, dtype=np.int64),
        )
