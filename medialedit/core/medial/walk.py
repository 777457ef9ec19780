"""The fragment walk of a skeleton (docs/method.md, step 3.3): the nodes reached from a side's far end with the
joint blocked, and whether the walk comes back to the joint (the joint then lies on a loop around a hole).

Small fragments are walked depth-first in Python; past :data:`WALK_DEPTH_FIRST` nodes one connected-components
pass of scipy gives the same answer faster.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from medialedit.core.medial.points import Side, SkeletonPoint, Walk

if TYPE_CHECKING:
    from medialedit.core.medial.skeleton import Skeleton

#: Nodes a walk visits depth-first before it switches to one connected-components pass.
WALK_DEPTH_FIRST = 48
# Joints whose component labels a skeleton keeps (the skeleton is immutable, so they never go stale).
_CACHED_NODES = 16
# Walks a skeleton keeps.
_CACHED_WALKS = 256


def reached_nodes(sk: Skeleton, e: int, far: int, blocked: int) -> tuple[np.ndarray, bool]:
    """The nodes a walk reaches from ``far`` without entering ``blocked`` or taking edge ``e``.

    Parameters
    ----------
    sk : Skeleton
        The skeleton.
    e : int
        The edge the walk leaves the joint by (never taken again).
    far : int
        The node the walk starts from (the far end of the side).
    blocked : int
        The joint's node, or the end of ``e`` behind a joint inside ``e``.

    Returns
    -------
    seen : (N,) bool array
        The nodes reached.
    returned : bool
        Whether an edge other than ``e`` leads back to ``blocked``.
    """
    walked = _depth_first(sk, e, far, blocked)
    return walked if walked is not None else _components(sk, e, far, blocked)

def walk_fragment(sk: Skeleton, point: SkeletonPoint, side: Side) -> Walk:
    """The walk of :meth:`Skeleton.walk <medialedit.core.medial.skeleton.Skeleton.walk>`.

    Parameters
    ----------
    sk : Skeleton
        The skeleton.
    point : SkeletonPoint
        The joint.
    side : Side
        One of ``sk.sides(point)``.

    Returns
    -------
    Walk
        The fragment's edges and nodes, and whether the walk came back to the point.

    Raises
    ------
    ValueError
        When a point inside an edge is given a side along another edge.
    """
    # the same walk is asked for again and again (side choice, cut, pick, refusal); the skeleton is immutable
    cache = sk.__dict__.setdefault("_walks", {})
    key = (point.node, point.edge, point.x, point.y, int(side.edge), int(side.towards), bool(side.forward))
    found = cache.get(key)
    if found is None:
        if len(cache) >= _CACHED_WALKS:
            cache.clear()
        found = cache[key] = _walk(sk, point, side)
    return found


def _walk(sk: Skeleton, point: SkeletonPoint, side: Side) -> Walk:
    e = int(side.edge)
    u, v = (int(k) for k in sk.edge_nodes[e])
    far = int(side.towards)
    if point.node is not None:
        blocked = int(point.node)
        partial = None
    else:
        if point.edge != e:
            raise ValueError("the side does not belong to the point's edge")
        blocked = u if side.forward else v
        partial = e
    if u == v:  # a loop edge: leaving along it comes straight back
        edges = np.array([] if partial is not None else [e], dtype=np.int64)
        return Walk(edges=edges, partial_edge=partial, nodes=np.array([u]), returned=True)
    seen, returned = reached_nodes(sk, e, far, blocked)
    edges = seen[sk.edge_nodes[:, 0]] | seen[sk.edge_nodes[:, 1]]
    edges[e] = partial is None
    return Walk(
        edges=np.flatnonzero(edges).astype(np.int64),
        partial_edge=partial,
        nodes=np.flatnonzero(seen).astype(np.int64),
        returned=returned,
    )


def _depth_first(sk: Skeleton, e: int, far: int, blocked: int) -> tuple[np.ndarray, bool] | None:
    """(nodes reached, came back) of a depth-first walk from ``far`` that never enters ``blocked`` nor
    takes edge ``e``; None once it has reached :data:`WALK_DEPTH_FIRST` nodes (a large fragment: the
    components pass is then faster, and gives the same)."""
    start, items = sk._incidence
    en = sk.edge_nodes
    seen = np.zeros(sk.n_nodes, dtype=bool)
    seen[far] = True
    taken = {e}
    stack, count, returned = [far], 1, False
    while stack:
        n = stack.pop()
        for f in items[start[n] : start[n + 1]].tolist():
            if f in taken:
                continue
            taken.add(f)
            m = int(en[f, 1] if en[f, 0] == n else en[f, 0])
            if m == blocked:
                returned = True
            elif not seen[m]:
                seen[m] = True
                stack.append(m)
                count += 1
                if count > WALK_DEPTH_FIRST:
                    return None
    return seen, returned

def _labels_without(sk: Skeleton, blocked: int, off: np.ndarray) -> np.ndarray:
    """Component labels of the nodes once ``blocked``'s edges are gone; cached per skeleton and node, since
    every side of a joint (and every question asked about it) needs the same labels."""
    cache = sk.__dict__.setdefault("_labels_without", {})
    labels = cache.get(blocked)
    if labels is None:
        en, n = sk.edge_nodes, sk.n_nodes
        graph = coo_matrix((np.ones(int(off.sum())), (en[off, 0], en[off, 1])), shape=(n, n))
        labels = connected_components(graph, directed=False)[1]
        if len(cache) >= _CACHED_NODES:
            cache.clear()
        cache[blocked] = labels
    return labels


def _components(sk: Skeleton, e: int, far: int, blocked: int) -> tuple[np.ndarray, bool]:
    """The same as :func:`_depth_first`, at any size: the nodes reached are the connected component of
    ``far`` once the blocked node's edges are gone, and the walk comes back when an edge other than ``e``
    joins one of them to the blocked node."""
    en = sk.edge_nodes
    off = (en[:, 0] != blocked) & (en[:, 1] != blocked)
    labels = _labels_without(sk, blocked, off)
    seen = labels == labels[far]
    back = (seen[en[:, 0]] | seen[en[:, 1]]) & ~off
    back[e] = False
    return seen, bool(back.any())
