"""The geometry of a joint's side: its fragment as a polyline, its direction, and the rest's arc it leaves.

A *side* of a skeleton point O is an edge leaving O; its fragment is the depth-first walk from the side's far
end with O blocked (:meth:`~medialedit.core.medial.Skeleton.walk`). :func:`fragment_segments` gives that
fragment as chords (what :func:`~medialedit.core.deform.joint.choose_side` measures a target against),
:func:`tangent_direction` the direction in which the side leaves O, and :func:`rest_arc_degrees` how much of
the joint circle borders the rest when the side turns (the degenerate-node test of
:func:`~medialedit.core.deform.joint.resolve_joint`).

Coordinates are image coordinates (x = column, y = row, pixel centres at integers).
"""

from __future__ import annotations

import math

import numpy as np

from medialedit.core.errors import DeformationError
from medialedit.core.medial import Side, Skeleton, SkeletonPoint
from medialedit.core.medial.walk import fragment_minimum, node_minima
from medialedit.core.shape import point_segment_distance


def _edge_part(skeleton: Skeleton, point: SkeletonPoint, side: Side) -> np.ndarray:
    """Samples (M, 3) of the side's edge from ``point`` to the side's far end (the point itself first).

    The point may be a node (an end of the edge) or lie inside the edge.
    """
    e = int(side.edge)
    pts = np.asarray(skeleton.edge_points(e), dtype=float)
    u, v = (int(n) for n in skeleton.edge_nodes[e])
    forward = bool(getattr(side, "forward", int(side.towards) == v))
    if point.node is not None:
        return pts if forward else pts[::-1]
    here = np.array([[point.x, point.y, point.r]], dtype=float)
    # the point lies inside the edge: the samples beyond its position on the side's end
    d = np.hypot(pts[:, 0] - point.x, pts[:, 1] - point.y)
    i = int(np.argmin(d))
    # the nearest sample may lie just behind the point; decide with the along-edge direction
    if forward:
        if i < len(pts) - 1 and _behind(pts, i, point, +1):
            i += 1
        part = pts[i:]
    else:
        if i > 0 and _behind(pts, i, point, -1):
            i -= 1
        part = pts[: i + 1][::-1]
    return np.vstack([here, part])


def _behind(pts: np.ndarray, i: int, point: SkeletonPoint, step: int) -> bool:
    """True when sample i lies behind ``point`` when walking along the edge in direction ``step``."""
    ahead = pts[i + step, :2] - pts[i, :2]
    rel = pts[i, :2] - (point.x, point.y)
    return float(ahead @ rel) < 0.0


def _edge_segments(skeleton: Skeleton, edges: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The chords (a, b), each (M, 2), between consecutive samples of whole edges, vectorized over the offsets."""
    edges = np.asarray(edges, dtype=int).ravel()
    if edges.size == 0:
        return np.empty((0, 2)), np.empty((0, 2))
    offsets = np.asarray(skeleton.edge_offsets)
    starts, ends = offsets[edges], offsets[edges + 1] - 1  # a chord starts at every sample but an edge's last
    lengths = np.maximum(ends - starts, 0)
    idx = np.repeat(starts - np.cumsum(lengths) + lengths, lengths) + np.arange(lengths.sum())
    xy = np.asarray(skeleton.points)[:, :2]
    return xy[idx], xy[idx + 1]


def fragment_segments(skeleton: Skeleton, point: SkeletonPoint, side: Side) -> tuple[np.ndarray, np.ndarray, bool]:
    """The fragment on ``side`` of ``point`` as a polyline, and whether the walk returned to the point.

    The chords (a, b) join consecutive samples of the fragment's edges; a walk that comes back to the point
    means that the point lies on a loop around a hole.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton.
    point : SkeletonPoint
        The joint (a node, or a point inside an edge).
    side : Side
        One of ``skeleton.sides(point)``.

    Returns
    -------
    a, b : (M, 2) arrays
        The chords, in pixels; the part of the point's own edge beyond the point starts at the point.
    returned : bool
        True when the walk came back to the point.
    """
    walk = skeleton.walk(point, side)
    # the side's own edge is added once, oriented away from the point (from it, when the point lies inside it)
    own = int(side.edge)
    whole = np.array([e for e in np.asarray(walk.edges, dtype=int).ravel() if e != own], dtype=int)
    a, b = _edge_segments(skeleton, whole)
    part = _edge_part(skeleton, point, side)[:, :2]
    a, b = np.vstack([a, part[:-1]]), np.vstack([b, part[1:]])
    return a, b, bool(walk.returned)


#: Targets whose per-edge distances a skeleton keeps (the skeleton is immutable, so they never go stale).
_CACHED_TARGETS = 32


def _edge_distances(skeleton: Skeleton, target: np.ndarray) -> np.ndarray:
    """(E,) the distance from ``target`` to each edge as a polyline of chords (inf for an edge without one).

    The same chords and the same arithmetic as :func:`fragment_segments` (so the same numbers, bit for bit),
    for all edges at once and kept per target: every side of every candidate joint is measured against the
    same target.
    """
    return _measured(skeleton, target)["edges"]


def _measured(skeleton: Skeleton, target: np.ndarray) -> dict:
    """What is kept per skeleton and target: the per-edge distances (``"edges"``), and once asked for, the
    per-node minima for :func:`~medialedit.core.medial.walk.fragment_minimum` (``"nodes"``) and, edge by edge,
    the distance to an edge walked from its end to its start (``"backward"``)."""
    cache = skeleton.__dict__.setdefault("_edge_distances", {})
    key = (float(target[0]), float(target[1]))
    found = cache.get(key)
    if found is None:
        if len(cache) >= _CACHED_TARGETS:
            cache.clear()
        a, b, has, starts = _all_chords(skeleton)
        distances = np.full(len(has), np.inf)
        if len(a):
            distances[has] = np.minimum.reduceat(point_segment_distance(target, a, b), starts)
        found = cache[key] = {"edges": distances, "backward": {}}
    return found


def _all_chords(skeleton: Skeleton) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The chords (a, b) of all edges, edge after edge, which edges have one, and where each such edge's chords
    start; made once per skeleton."""
    found = skeleton.__dict__.get("_all_chords")
    if found is None:
        counts = np.maximum(np.diff(np.asarray(skeleton.edge_offsets)) - 1, 0)
        a, b = _edge_segments(skeleton, np.arange(len(counts)))
        has = counts > 0
        found = skeleton.__dict__["_all_chords"] = (a, b, has, (np.cumsum(counts) - counts)[has])
    return found


def _backward(skeleton: Skeleton, measured: dict, e: int, target: np.ndarray) -> float:
    """The distance from ``target`` to edge e's chords walked from its end to its start, as :func:`_edge_part`
    gives the part of a node's side that runs against its edge; kept per target and edge."""
    found = measured["backward"].get(e)
    if found is None:
        part = np.asarray(skeleton.edge_points(e), dtype=float)[::-1, :2]
        found = float(np.min(point_segment_distance(target, part[:-1], part[1:]))) if len(part) > 1 else np.inf
        measured["backward"][e] = found
    return found


def fragment_distance(skeleton: Skeleton, point: SkeletonPoint, side: Side, target: np.ndarray) -> float:
    """The distance from ``target`` to the fragment on ``side`` of ``point`` as a polyline (its chords).

    Exactly ``min(point_segment_distance(target, a, b))`` over the chords (a, b) of :func:`fragment_segments`,
    from per-edge distances kept per target and skeleton (:func:`_edge_distances`), minimized over the walk's
    edges without making the walk (:func:`~medialedit.core.medial.walk.fragment_minimum`), and the part of the
    side's own edge beyond the point.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton.
    point : SkeletonPoint
        The joint (a node, or a point inside an edge).
    side : Side
        One of ``skeleton.sides(point)``.
    target : ndarray (2,)
        The point measured from, in pixels.

    Returns
    -------
    float
        The distance; inf when the fragment has no chord.
    """
    measured = _measured(skeleton, target)
    if "nodes" not in measured:
        measured["nodes"] = node_minima(skeleton, measured["edges"])
    d = fragment_minimum(skeleton, point, side, measured["edges"], measured["nodes"])
    if point.node is not None:
        # the part is the whole edge, in its order or turned (as _edge_part makes it): its chords are the edge's
        e = int(side.edge)
        if bool(getattr(side, "forward", int(side.towards) == int(skeleton.edge_nodes[e, 1]))):
            return min(d, float(measured["edges"][e]))
        return min(d, _backward(skeleton, measured, e, target))
    part = _edge_part(skeleton, point, side)[:, :2]
    if len(part) > 1:
        d = min(d, float(np.min(point_segment_distance(target, part[:-1], part[1:]))))
    return d


def rest_arc_degrees(skeleton: Skeleton, point: SkeletonPoint, side: Side) -> float:
    """The angle (degrees) of the joint circle's arc that borders the rest when ``side`` turns.

    Near a disk laid back by an earlier rotation the skeleton has clusters of nodes joined by short
    spokes to the disk polygon's corners; at some of them the side towards the target has both tangent
    points on the same short piece of arc, and the cut would keep only a sliver: the rest arc is tiny.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton.
    point : SkeletonPoint
        The joint.
    side : Side
        The side that would turn.

    Returns
    -------
    float
        The rest's arc in [0, 360] degrees; 0 when the side's tangent points or direction are degenerate.
    """
    o = np.array([point.x, point.y], dtype=float)
    c = np.asarray(side.tangents, dtype=float).reshape(2, 2) - o
    n = np.hypot(c[:, 0], c[:, 1])
    if not np.all(n > 0):
        return 0.0
    u1, u2 = c[0] / n[0], c[1] / n[1]
    between = math.degrees(math.acos(max(-1.0, min(1.0, float(u1 @ u2)))))
    try:
        d = tangent_direction(skeleton, point, side)
    except DeformationError:
        return 0.0
    moving = between if float(d @ (u1 + u2)) >= 0.0 else 360.0 - between
    return 360.0 - moving


def tangent_direction(skeleton: Skeleton, point: SkeletonPoint, side: Side) -> np.ndarray:
    """The unit vector from the point along the side's edge.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton.
    point : SkeletonPoint
        The joint.
    side : Side
        The side.

    Returns
    -------
    ndarray (2,)
        The direction of the chord to the edge's first sample clearly away from the point (or to the side's
        far node).

    Raises
    ------
    DeformationError
        When the side has zero length.
    """
    part = _edge_part(skeleton, point, side)[:, :2]
    rel = part - (point.x, point.y)
    dist = np.hypot(rel[:, 0], rel[:, 1])
    ok = np.flatnonzero(dist > 1e-6 * max(1.0, float(point.r)))
    if ok.size == 0:
        end = np.asarray(skeleton.nodes[int(side.towards)], dtype=float) - (point.x, point.y)
        n = math.hypot(*end)
        if n == 0.0:
            raise DeformationError("the chosen side of the joint has zero length: nothing to turn")
        return end / n
    return rel[ok[0]] / dist[ok[0]]


__all__ = ["fragment_distance", "fragment_segments", "rest_arc_degrees", "tangent_direction"]
