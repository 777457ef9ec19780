"""The fragment walk of a skeleton (docs/method.md, step 3.3): the nodes reached from a side's far end with the
joint blocked, and whether the walk comes back to the joint (the joint then lies on a loop around a hole).

Every walk is read off one depth-first spanning forest of the graph, made once per skeleton (:func:`_forest`):
removing the joint's node leaves its children's subtrees, each a contiguous range of the preorder, and the rest
of its tree; a non-tree edge of a depth-first forest always joins a node to one of its ancestors, so a subtree
stays joined to the rest exactly when one of its non-tree edges reaches above the joint. A walk then costs a few
numpy slices, however large the fragment. The depth-first walk and the connected-components pass that came before
(:func:`_depth_first`, :func:`_components`) remain as the fallback and the tests' oracle.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from scipy.sparse import coo_matrix, csr_matrix
from scipy.sparse.csgraph import connected_components, depth_first_order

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
    forest = _forest(sk)
    if forest is not None:
        return _forest_reach(sk, forest, far, blocked)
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


class _Forest(NamedTuple):
    """A depth-first spanning forest of a skeleton's graph (see the module docstring).

    Parameters
    ----------
    order : (N,) int array
        The nodes in preorder, tree after tree; the subtree of a node is ``order[pos[k]:end[k]]``.
    pos, end : (N,) int arrays
        Each node's position in ``order`` and one past the last position of its subtree.
    parent : (N,) int array
        Each node's parent, -1 at the root of a tree.
    root : (N,) int array
        The root of each node's tree (its connected component).
    up : (N,) int array
        By position: the position of the highest ancestor that a non-tree edge from that node reaches (the
        position itself when it has none).
    other : (2 E,) int array
        The other end of each incidence entry (``Skeleton._incidence``).
    """

    order: np.ndarray
    pos: np.ndarray
    end: np.ndarray
    parent: np.ndarray
    root: np.ndarray
    up: np.ndarray
    other: np.ndarray


def _forest(sk: Skeleton) -> _Forest | None:
    """The skeleton's depth-first forest, made once and kept on the (immutable) skeleton; None when the
    traversal does not give one (its non-tree edges must join ancestors: checked, never assumed)."""
    cache = sk.__dict__
    if "_forest" not in cache:
        cache["_forest"] = _make_forest(sk)
    return cache["_forest"]


def _make_forest(sk: Skeleton) -> _Forest | None:
    n = sk.n_nodes
    en = sk.edge_nodes
    start, items = sk._incidence
    node_of = np.repeat(np.arange(n), np.diff(start))
    other = np.where(en[items, 0] == node_of, en[items, 1], en[items, 0])
    # one traversal from a virtual node n joined to every node: each component becomes one of its subtrees
    rooted = csr_matrix(
        (np.ones(len(other) + n), np.concatenate([other, np.arange(n)]), np.append(start, start[-1] + n)),
        shape=(n + 1, n + 1),
    )
    visit, pred = depth_first_order(rooted, n, directed=True, return_predecessors=True)
    order = visit[1:]
    if len(order) != n:
        return None
    parent = np.where(pred[:n] == n, -1, pred[:n]).astype(np.int64)
    pos = np.empty(n, dtype=np.int64)
    pos[order] = np.arange(n)
    # the root of each node's tree: the last root at or before it in preorder
    root = order[np.maximum.accumulate(np.where(parent[order] < 0, np.arange(n), 0))][pos]
    end = _subtree_ends(order, pos, parent)
    u, v = en[:, 0], en[:, 1]
    lower = np.where(pos[u] > pos[v], u, v)
    upper = np.where(pos[u] > pos[v], v, u)
    # non-tree edges: not the first edge from a node to its parent (parallel edges are non-tree edges)
    child_edge = np.flatnonzero((u != v) & (parent[lower] == upper))
    first = np.full(n, len(en), dtype=np.int64)
    np.minimum.at(first, lower[child_edge], child_edge)
    tree = np.zeros(len(en), dtype=bool)
    tree[first[first < len(en)]] = True
    back = np.flatnonzero(~tree & (u != v))
    lo, hi = lower[back], upper[back]
    if np.any((pos[hi] > pos[lo]) | (end[hi] <= pos[lo])):
        return None  # not a depth-first forest: some non-tree edge joins two subtrees
    up = np.arange(n)
    np.minimum.at(up, pos[lo], pos[hi])
    return _Forest(order, pos, end, parent, root, up, other)


def _subtree_ends(order: np.ndarray, pos: np.ndarray, parent: np.ndarray) -> np.ndarray:
    """One past the last preorder position of each node's subtree: the position after its rightmost descendant
    (last child, its last child, ...), followed by pointer doubling."""
    n = len(order)
    child = np.flatnonzero(parent >= 0)
    last = np.arange(n)  # by position: the position of the node's last child, itself for a leaf
    np.maximum.at(last, pos[parent[child]], pos[child])
    while True:
        nxt = last[last]
        if np.array_equal(nxt, last):
            break
        last = nxt
    return last[pos] + 1


def _reach_ranges(sk: Skeleton, f: _Forest, far: int, blocked: int) -> list[tuple[int, int]]:
    """The preorder ranges that make up the component of ``far`` once ``blocked`` is removed (a node has a few
    edges: they are looked at one by one)."""
    start, _ = sk._incidence
    b = blocked
    pb, eb = int(f.pos[b]), int(f.end[b])
    pf = int(f.pos[far])
    children = sorted({m for m in f.other[start[b] : start[b + 1]].tolist() if m != b and int(f.parent[m]) == b})
    joined = []
    for c in children:
        lo, hi = int(f.pos[c]), int(f.end[c])
        # a child's subtree stays joined to the rest of the tree when a non-tree edge from it reaches above b
        if int(f.up[lo:hi].min()) < pb:
            joined.append((lo, hi))
        elif lo <= pf < hi:
            return [(lo, hi)]
    root = int(f.root[b])
    return [(int(f.pos[root]), pb), (eb, int(f.end[root])), *joined]


def _forest_reach(sk: Skeleton, f: _Forest, far: int, blocked: int) -> tuple[np.ndarray, bool]:
    """:func:`reached_nodes` from the forest: the component of ``far`` once ``blocked`` is removed."""
    seen = np.zeros(sk.n_nodes, dtype=bool)
    for lo, hi in _reach_ranges(sk, f, far, blocked):
        seen[f.order[lo:hi]] = True
    start, _ = sk._incidence
    nbrs = f.other[start[blocked] : start[blocked + 1]]
    return seen, int(np.count_nonzero(seen[nbrs[nbrs != blocked]])) >= 2


def node_minima(sk: Skeleton, values: np.ndarray) -> np.ndarray | None:
    """The per-node minima that :func:`fragment_minimum` reads, made once for many questions about ``values``.

    Parameters
    ----------
    sk : Skeleton
        The skeleton.
    values : (E,) float array
        One value per edge.

    Returns
    -------
    (N,) float array or None
        By preorder position of the skeleton's forest: the smallest value over the edges at that node (inf for a
        node without edges); None when the skeleton has no forest (the walks then answer).
    """
    forest = _forest(sk)
    if forest is None:
        return None
    start, items = sk._incidence
    at = values[items]
    has = np.diff(start) > 0
    per_node = np.full(sk.n_nodes, np.inf)
    per_node[has] = np.minimum.reduceat(at, start[:-1][has]) if len(at) else np.inf
    return per_node[forest.order]


def fragment_minimum(
    sk: Skeleton, point: SkeletonPoint, side: Side, values: np.ndarray, minima: np.ndarray | None = None
) -> float:
    """The smallest of per-edge ``values`` over the whole edges of the fragment other than the side's own edge.

    ``values[e]`` for e in :func:`walk_fragment`'s ``edges`` without ``side.edge``, read off the forest's ranges
    without making the walk (the walk's edges are those at the nodes it reaches).

    Parameters
    ----------
    sk : Skeleton
        The skeleton.
    point : SkeletonPoint
        The joint.
    side : Side
        One of ``sk.sides(point)``.
    values : (E,) float array
        One value per edge.
    minima : (N,) float array or None, optional
        ``node_minima(sk, values)``, when many sides are measured against the same values (None: made here).

    Returns
    -------
    float
        The minimum; inf when the fragment has no other whole edge.

    Raises
    ------
    ValueError
        When a point inside an edge is given a side along another edge.
    """
    e = int(side.edge)
    u, v = (int(k) for k in sk.edge_nodes[e])
    if point.node is None and point.edge != e:
        raise ValueError("the side does not belong to the point's edge")
    forest = _forest(sk)
    if forest is None or u == v:
        edges = walk_fragment(sk, point, side).edges
        return float(values[edges[edges != e]].min(initial=np.inf))
    by_pos = node_minima(sk, values) if minima is None else minima
    assert by_pos is not None  # there is a forest, so there are minima
    far = int(side.towards)
    blocked = int(point.node) if point.node is not None else (u if side.forward else v)
    start, items = sk._incidence
    pf = int(forest.pos[far])
    # the far node's edges but the side's own
    best = float(min((values[g] for g in items[start[far] : start[far + 1]].tolist() if g != e), default=np.inf))
    for lo, hi in _reach_ranges(sk, forest, far, blocked):
        if lo <= pf < hi:
            best = min(best, float(by_pos[lo:pf].min(initial=np.inf)), float(by_pos[pf + 1 : hi].min(initial=np.inf)))
        elif lo < hi:
            best = min(best, float(by_pos[lo:hi].min()))
    return best
