"""Pruning (regularization) of the skeleton, for display and picking only (method.md, step 2, **Rule**).

End branches are removed one after another (outside in, see below) while removing one moves the union of circles by
less than ``eps`` pixels in the Hausdorff sense. The full skeleton is never changed: :func:`prune` only returns
which edges are shown.

The bound used. Removing an end edge from leaf node ``a`` to its inner node ``w`` takes away the circles along
it and the ones removed earlier behind ``a``. The circle at ``w`` stays, and every point of a removed circle
(c_i, r_i) is within ``max(0, |c_i - c_w| + r_i - r_w)`` of it: the circle's *protrusion* beyond the circle at
``w``. The cost of the removal is the largest protrusion of all those circles (the edge's samples and every
sample removed behind ``a``, kept as a list per node), so it bounds the Hausdorff distance between the full
union of circles and the pruned one, not only the step. A chain through nodes left with degree 2 is removed edge
by edge with the same bound.

Order: outside in. Of the end edges whose cost is below ``eps``, the one whose leaf has the smallest radius
goes first (ties: the cheaper one), so that a component is eaten from its thin ends towards its widest circle;
the last edge of a component always stays, so a disc prunes to a short piece at its centre. Loops are never
cut (their edges are never end edges).
"""

from __future__ import annotations

import heapq

import numpy as np


def _protrusion(points: np.ndarray, centre: np.ndarray, radius: float) -> float:
    """Largest protrusion of circles (rows x, y, r) beyond the circle (centre, radius); never negative."""
    d = np.hypot(points[:, 0] - centre[0], points[:, 1] - centre[1]) + points[:, 2] - radius
    return max(0.0, float(d.max()))


def prune(skeleton, eps: float = 1.5) -> np.ndarray:
    """The edges shown after pruning: (E,) bool, True = kept. Never modifies ``skeleton``.

    Parameters
    ----------
    skeleton : a :class:`~medialedit.core.medial.skeleton.Skeleton`.
    eps : pixels; end branches whose removal moves the union of circles by less than this (by the bound in
        the module docstring) are removed, one after another. ``eps <= 0`` keeps everything.
    """
    E = skeleton.n_edges
    keep = np.ones(E, dtype=bool)
    if eps <= 0 or E == 0:
        return keep
    en = skeleton.edge_nodes
    deg = np.bincount(en.ravel(), minlength=skeleton.n_nodes).astype(np.int64)
    nodes, radius = skeleton.nodes, skeleton.node_radius

    gone: dict[int, np.ndarray] = {}  # node -> sample numbers of the circles removed behind it

    def removed_with(e: int, leaf: int) -> np.ndarray:
        own = np.arange(skeleton.edge_offsets[e], skeleton.edge_offsets[e + 1])
        behind = gone.get(leaf)
        return own if behind is None else np.concatenate([own, behind])

    def cost(e: int, leaf: int) -> float:
        inner = int(en[e, 1] if en[e, 0] == leaf else en[e, 0])
        return _protrusion(skeleton.points[removed_with(e, leaf)], nodes[inner], float(radius[inner]))

    heap: list[tuple[float, float, int, int]] = []

    def push_leaf(leaf: int) -> None:
        alive = [e for e in skeleton.edges_at(leaf).tolist() if keep[e]]
        if len(alive) != 1:
            return
        e = alive[0]
        if en[e, 0] != en[e, 1]:
            c = cost(e, leaf)
            if c < eps:
                heapq.heappush(heap, (float(radius[leaf]), c, e, leaf))

    for leaf in np.flatnonzero(deg == 1).tolist():
        push_leaf(leaf)
    while heap:
        _, c, e, leaf = heapq.heappop(heap)
        if not keep[e] or deg[leaf] != 1:
            continue
        inner = int(en[e, 1] if en[e, 0] == leaf else en[e, 0])
        if deg[inner] < 2:  # the component's last edge
            continue
        keep[e] = False
        deg[leaf] -= 1
        deg[inner] -= 1
        taken = removed_with(e, leaf)
        gone[inner] = taken if inner not in gone else np.concatenate([gone[inner], taken])
        gone.pop(leaf, None)
        if deg[inner] == 1:
            push_leaf(inner)
    return keep
