"""Pruning (regularization) of the skeleton, for display and picking only (method.md, step 2, **Rule**).

End branches are removed one after another, cheapest first, while removing one moves the union of circles by
less than ``eps`` pixels in the Hausdorff sense. The full skeleton is never changed: :func:`prune` only returns
which edges are shown.

The bound used. Removing an end edge from leaf node ``a`` to its inner node ``w`` takes away the circles along
it (and the ones removed earlier behind ``a``). The circle at ``w`` stays, and any point of a removed circle
(c_i, r_i) is within ``max(0, |c_i - c_w| + r_i - r_w)`` of it: the circle's *protrusion* beyond the circle
at ``w``. So the cost of the edge is the largest protrusion of its samples beyond ``w``, and, for what was
removed behind ``a`` earlier (recorded at ``a`` as the largest cost spent there), that cost plus the
protrusion of ``a``'s own circle beyond ``w`` (triangle inequality). It bounds the Hausdorff distance between
the full union of circles and the pruned one, not only the step. A chain through nodes left with degree 2 is
removed edge by edge with this cumulative bound.

Each component keeps its *core edge* (the shortest edge at its largest circle), so that a disc prunes to a
short piece around its centre rather than to nothing; loops are never cut (their edges are never end edges).
"""

from __future__ import annotations

import heapq

import numpy as np


def _protrusion(points: np.ndarray, centre: np.ndarray, radius: float) -> float:
    """Largest protrusion of circles (rows x, y, r) beyond the circle (centre, radius); never negative."""
    d = np.hypot(points[:, 0] - centre[0], points[:, 1] - centre[1]) + points[:, 2] - radius
    return max(0.0, float(d.max()))


def _edge_lengths(skeleton) -> np.ndarray:
    pts = skeleton.points[:, :2]
    seg = np.hypot(*np.diff(pts, axis=0).T)
    edge_of = np.repeat(np.arange(skeleton.n_edges), np.diff(skeleton.edge_offsets))
    same = edge_of[:-1] == edge_of[1:]
    return np.bincount(edge_of[:-1][same], weights=seg[same], minlength=skeleton.n_edges)


def core_edges(skeleton) -> np.ndarray:
    """(E,) bool: in each component, the shortest edge at the node with the largest radius."""
    comps = skeleton.components()
    lengths = _edge_lengths(skeleton)
    core = np.zeros(skeleton.n_edges, dtype=bool)
    order = np.lexsort((-skeleton.node_radius, comps))
    first = np.concatenate([[True], comps[order][1:] != comps[order][:-1]])
    for node in order[first].tolist():
        at = skeleton.edges_at(node)
        if len(at):
            core[at[np.argmin(lengths[at])]] = True
    return core


def prune(skeleton, eps: float = 1.5) -> np.ndarray:
    """The edges shown after pruning: (E,) bool, True = kept. Never modifies ``skeleton``.

    Parameters
    ----------
    skeleton : a :class:`~medialedit.core.skeleton.Skeleton`.
    eps : pixels; end branches whose removal moves the union of circles by less than this (by the bound in
        the module docstring) are removed, one after another. ``eps <= 0`` keeps everything.
    """
    E = skeleton.n_edges
    keep = np.ones(E, dtype=bool)
    if eps <= 0 or E == 0:
        return keep
    en = skeleton.edge_nodes
    deg = np.bincount(en.ravel(), minlength=skeleton.n_nodes).astype(np.int64)
    spent = np.zeros(skeleton.n_nodes)
    core = core_edges(skeleton)
    nodes, radius = skeleton.nodes, skeleton.node_radius

    def cost(e: int, leaf: int) -> tuple[float, int]:
        inner = int(en[e, 1] if en[e, 0] == leaf else en[e, 0])
        c, r = nodes[inner], float(radius[inner])
        own = _protrusion(skeleton.edge_points(e), c, r)
        behind = spent[leaf] + _protrusion(np.array([[*nodes[leaf], radius[leaf]]]), c, r) if spent[leaf] else 0.0
        return max(own, behind), inner

    heap: list[tuple[float, int, int]] = []

    def push_leaf(leaf: int) -> None:
        alive = [e for e in skeleton.edges_at(leaf).tolist() if keep[e]]
        if len(alive) != 1:
            return
        e = alive[0]
        if en[e, 0] != en[e, 1] and not core[e]:
            c, _ = cost(e, leaf)
            if c < eps:
                heapq.heappush(heap, (c, e, leaf))

    for leaf in np.flatnonzero(deg == 1).tolist():
        push_leaf(leaf)
    while heap:
        c, e, leaf = heapq.heappop(heap)
        if not keep[e] or deg[leaf] != 1:
            continue
        inner = int(en[e, 1] if en[e, 0] == leaf else en[e, 0])
        if deg[inner] < 2:  # the component's last edge
            continue
        keep[e] = False
        deg[leaf] -= 1
        deg[inner] -= 1
        spent[inner] = max(spent[inner], c)
        if deg[inner] == 1:
            push_leaf(inner)
    return keep
