"""Pruning (regularization) of the skeleton, for display and picking only (docs/method.md, step 2, **Rule**).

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
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from medialedit.core.medial.skeleton import Skeleton


def _protrusion(points: np.ndarray, centre: np.ndarray, radius: float) -> float:
    """Largest protrusion of circles (rows x, y, r) beyond the circle (centre, radius); never negative."""
    d = np.hypot(points[:, 0] - centre[0], points[:, 1] - centre[1]) + points[:, 2] - radius
    return max(0.0, float(d.max()))


def prune(skeleton: Skeleton, eps: float = 1.5) -> np.ndarray:
    """The edges shown after pruning. Never modifies ``skeleton``.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton.
    eps : float, default 1.5
        In pixels: end branches whose removal moves the union of circles by less than this (by the bound in
        the module docstring) are removed, one after another. ``eps <= 0`` keeps everything.

    Returns
    -------
    ndarray (E,) bool
        True = edge shown.
    """
    E = skeleton.n_edges
    if eps <= 0 or E == 0:
        return np.ones(E, dtype=bool)
    pruner = _Pruner(skeleton, eps)
    for leaf in np.flatnonzero(pruner.deg == 1).tolist():
        pruner.push_leaf(leaf)
    while pruner.heap:
        _, _, e, leaf = heapq.heappop(pruner.heap)
        pruner.remove(e, leaf)
    return pruner.keep


class _Pruner:
    """The state of :func:`prune`: edges kept, degrees left, the circles removed behind each node, the queue."""

    def __init__(self, skeleton, eps: float) -> None:
        self.skeleton = skeleton
        self.eps = eps
        self.en = skeleton.edge_nodes
        self.keep = np.ones(skeleton.n_edges, dtype=bool)
        self.deg = np.bincount(self.en.ravel(), minlength=skeleton.n_nodes).astype(np.int64)
        self.gone: dict[int, np.ndarray] = {}  # node -> sample numbers of the circles removed behind it
        self.heap: list[tuple[float, float, int, int]] = []

    def _inner(self, e: int, leaf: int) -> int:
        return int(self.en[e, 1] if self.en[e, 0] == leaf else self.en[e, 0])

    def removed_with(self, e: int, leaf: int) -> np.ndarray:
        """Sample numbers of the circles that removing end edge e at ``leaf`` takes away."""
        own = np.arange(self.skeleton.edge_offsets[e], self.skeleton.edge_offsets[e + 1])
        behind = self.gone.get(leaf)
        return own if behind is None else np.concatenate([own, behind])

    def push_leaf(self, leaf: int) -> None:
        """Queue the end edge at ``leaf`` (if it has exactly one edge left, not a loop) when it is cheap enough."""
        alive = [e for e in self.skeleton.edges_at(leaf).tolist() if self.keep[e]]
        if len(alive) != 1:
            return
        e = alive[0]
        if self.en[e, 0] != self.en[e, 1]:
            inner = self._inner(e, leaf)
            sk = self.skeleton
            c = _protrusion(sk.points[self.removed_with(e, leaf)], sk.nodes[inner], float(sk.node_radius[inner]))
            if c < self.eps:
                heapq.heappush(self.heap, (float(sk.node_radius[leaf]), c, e, leaf))

    def remove(self, e: int, leaf: int) -> None:
        """Remove end edge e at ``leaf`` unless it is gone already or is its component's last edge."""
        if not self.keep[e] or self.deg[leaf] != 1:
            return
        inner = self._inner(e, leaf)
        if self.deg[inner] < 2:  # the component's last edge
            return
        self.keep[e] = False
        self.deg[leaf] -= 1
        self.deg[inner] -= 1
        taken = self.removed_with(e, leaf)
        self.gone[inner] = taken if inner not in self.gone else np.concatenate([self.gone[inner], taken])
        self.gone.pop(leaf, None)
        if self.deg[inner] == 1:
            self.push_leaf(inner)
