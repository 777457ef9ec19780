"""The stretch of skeleton from a joint to a point further along its branch, and joints placed on it.

A bend (:mod:`medialedit.core.deform.bend`) and a reach (:mod:`medialedit.core.deform.reach`) both need the
path of the full skeleton from a joint J, on its side, to a point E of the fragment beyond it: :func:`snap_end`
finds E (refusing a point that is not beyond J), :func:`find_stretch` the path as a polyline with the edge of
every chord (refusing a path that crosses a loop of the skeleton around a hole), and :func:`stretch_joint` an
exact skeleton point at a given arc length with the side that leads on. Joints other than J are placed inside
edges (:func:`joint_places` moves a place that falls on a node a hair back), so everything further along
turns with them, whatever branches off there.

Coordinates are image coordinates (x = column, y = row, pixel centres at integers).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from medialedit.core.deform.joint import Joint, check_finite, loop_message
from medialedit.core.errors import DeformationError, SkeletonError
from medialedit.core.medial import Skeleton, SkeletonPoint
from medialedit.core.medial.nearest import project_on_piece, radius_at
from medialedit.core.shape import project_on_segments

#: A joint placed this close (px) to a node of the stretch moves this far back along it, into the edge that
#: arrives there: far enough to have a side of its own, near enough that a bend undone over the same stretch
#: puts its joints back on the nodes the first bend left (the chords' corners).
NODE_CLEARANCE = 0.01

@dataclass(frozen=True, eq=False)
class Stretch:
    """The skeleton from a joint to an end point as a polyline, each chord with its edge and direction.

    Parameters
    ----------
    xy : ndarray (M, 2)
        The polyline from J to E, in pixels.
    edges : ndarray (M - 1,) int
        The skeleton edge each chord lies on.
    forward : ndarray (M - 1,) bool
        Whether each chord runs along its edge's direction (from its first node to its second).
    end_node : bool, default False
        Whether the stretch ends at a node of the skeleton.
    """

    xy: np.ndarray
    edges: np.ndarray
    forward: np.ndarray
    end_node: bool = False

    @property
    def lengths(self) -> np.ndarray:
        """The arc length from J at each vertex of the polyline, in pixels (M,)."""
        return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(self.xy, axis=0).T))])

    @property
    def length(self) -> float:
        """The stretch's arc length, in pixels."""
        return float(self.lengths[-1])

    def nodes_at(self) -> np.ndarray:
        """The arc lengths at which the stretch passes a node (where the edge changes).

        Returns
        -------
        ndarray
            Arc lengths in pixels, increasing.
        """
        change = np.flatnonzero(self.edges[1:] != self.edges[:-1]) + 1
        return self.lengths[change]


def snap_end(skeleton: Skeleton, joint: Joint, ex: float, ey: float, snap: float = 4.0) -> SkeletonPoint:
    """The skeleton point nearest (ex, ey), which must lie on the fragment beyond the joint.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton.
    joint : Joint
        The joint and the side that turns.
    ex, ey : float
        The end point as clicked, in pixels.
    snap : float, default 4.0
        How far (px) beyond the point's inscribed radius the click may be.

    Returns
    -------
    SkeletonPoint
        The end point E.

    Raises
    ------
    DeformationError
        When the nearest skeleton point is not on the fragment beyond the joint, or is the joint itself.
    SkeletonError
        When (ex, ey) is far from the skeleton.
    """
    check_finite(ex, ey, what="end point coordinates")
    end = skeleton.nearest_point(float(ex), float(ey))
    if not end.distance <= float(end.r) + float(snap):
        raise SkeletonError(f"no skeleton near the end point ({ex:.1f}, {ey:.1f}): the nearest is "
                            f"{end.distance:.1f} px away")
    p, side = joint.point, joint.side
    walk = skeleton.walk(p, side)
    if end.node is not None:
        inside = end.node != p.node and end.node in set(walk.nodes.tolist())
    elif end.edge == side.edge and p.node is None:
        ahead = np.asarray(skeleton.nodes[int(side.towards)], dtype=float) - p.xy
        inside = float(ahead @ (end.xy - p.xy)) > 0.0
    else:
        inside = end.edge == side.edge or end.edge in set(walk.edges.tolist())
    if not inside:
        raise DeformationError(
            f"the end point ({ex:.1f}, {ey:.1f}) is not on the part beyond the joint at ({p.x:.1f}, {p.y:.1f}): "
            "pick an end point further along the same branch"
        )
    return end


def find_stretch(skeleton: Skeleton, joint: Joint, end: SkeletonPoint) -> Stretch:
    """The skeleton from the joint to ``end`` along the fragment beyond the joint.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton.
    joint : Joint
        The joint and its side.
    end : SkeletonPoint
        A point of the fragment beyond the joint (see :func:`snap_end`).

    Returns
    -------
    Stretch
        The path, as a polyline with its edges.

    Raises
    ------
    DeformationError
        When the joint lies on a loop, the path crosses a loop of the skeleton around a hole, or has no length.
    """
    p, side = joint.point, joint.side
    walk = skeleton.walk(p, side)
    if walk.returned:
        raise DeformationError(loop_message(p.x, p.y))
    own, far, fwd = int(side.edge), int(side.towards), bool(side.forward)
    end_edge = -1 if end.edge is None else int(end.edge)
    chunks: list[tuple[int, bool, np.ndarray | None, np.ndarray | None]]
    if end.node is None and end_edge == own:
        chunks = [(own, fwd, p.xy, end.xy)]
    else:
        allowed = set(walk.edges.tolist()) - {own}
        goal = {int(end.node)} if end.node is not None else {int(n) for n in skeleton.edge_nodes[end_edge]}
        route = _route(skeleton, far, goal, allowed)
        if len(allowed) >= len(walk.nodes):  # the fragment (a tree has one edge fewer than nodes) has a cycle
            _refuse_cycles(skeleton, route, allowed, p)
        chunks = [(own, fwd, p.xy, None)]
        node = far
        for e in route:
            nxt = skeleton.other_end(e, node)
            chunks.append((e, int(skeleton.edge_nodes[e, 1]) == nxt, None, None))
            node = nxt
        if end.node is None:
            e = end_edge
            chunks.append((e, int(skeleton.edge_nodes[e, 0]) == node, None, end.xy))
    xy, edges, forward = [p.xy[None]], [], []
    for e, f, start, stop in chunks:
        pts = _trim(np.asarray(skeleton.edge_points(e), dtype=float)[:, :2][:: 1 if f else -1], start, stop)
        xy.append(pts[1:])  # pts[0] is where the previous chunk ended
        edges += [e] * (len(pts) - 1)
        forward += [f] * (len(pts) - 1)
    out = Stretch(np.vstack(xy), np.asarray(edges, dtype=int), np.asarray(forward, dtype=bool), end.node is not None)
    if len(out.xy) < 2 or out.length <= 0.0:
        raise DeformationError(f"the stretch from ({p.x:.1f}, {p.y:.1f}) to ({end.x:.1f}, {end.y:.1f}) has no "
                               "length: pick an end point further along")
    return out


def _route(skeleton: Skeleton, start: int, goal: set[int], allowed: set[int]) -> list[int]:
    """The edges of a shortest-hop path from ``start`` to a node of ``goal`` over the ``allowed`` edges."""
    back: dict[int, tuple[int, int] | None] = {start: None}
    queue = deque([start])
    while queue:
        n = queue.popleft()
        if n in goal:
            path = []
            while back[n] is not None:
                prev, e = back[n]  # type: ignore[misc]
                path.append(e)
                n = prev
            return path[::-1]
        for e in skeleton.edges_at(n).tolist():
            m = skeleton.other_end(e, n)
            if e in allowed and m not in back:
                back[m] = (n, e)
                queue.append(m)
    raise DeformationError("the end point cannot be reached along the skeleton from the joint")


def _refuse_cycles(skeleton: Skeleton, route: list[int], allowed: set[int], p: SkeletonPoint) -> None:
    """Refuse when an edge of ``route`` lies on a cycle of the ``allowed`` edges (its ends stay joined without
    it)."""
    for e in route:
        u, v = (int(n) for n in skeleton.edge_nodes[e])
        try:
            _route(skeleton, u, {v}, allowed - {e})
        except DeformationError:
            continue
        raise DeformationError(
            f"the stretch from the joint at ({p.x:.1f}, {p.y:.1f}) crosses a loop of the skeleton around a hole: "
            "pick an end point before the loop"
        )


def _trim(pts: np.ndarray, start: np.ndarray | None, stop: np.ndarray | None) -> np.ndarray:
    """The polyline ``pts`` from the point of it nearest ``start`` to the one nearest ``stop`` (None: its end)."""
    seg = np.hypot(*np.diff(pts, axis=0).T)
    cum = np.concatenate([[0.0], np.cumsum(seg)])

    def position(q: np.ndarray | None, default: float) -> float:
        if q is None or len(pts) < 2:
            return default
        feet, t = project_on_segments(np.asarray(q, dtype=float), pts[:-1], pts[1:])
        j = int(np.argmin(np.hypot(*(feet - q).T)))
        return float(cum[j] + t[j] * seg[j])

    s0, s1 = position(start, 0.0), position(stop, float(cum[-1]))
    inner = (cum > s0 + 1e-9) & (cum < s1 - 1e-9)
    ends = [_along(pts, cum, s0), _along(pts, cum, s1)]
    if start is not None:
        ends[0] = np.asarray(start, dtype=float)
    if stop is not None:
        ends[1] = np.asarray(stop, dtype=float)
    return np.vstack([ends[0][None], pts[inner], ends[1][None]])


def _along(pts: np.ndarray, cum: np.ndarray, s: float) -> np.ndarray:
    """The point at arc length ``s`` of a polyline with cumulative lengths ``cum``."""
    return np.column_stack([np.interp(s, cum, pts[:, 0]), np.interp(s, cum, pts[:, 1])])[0]


def stretch_joint(skeleton: Skeleton, stretch: Stretch, s: float) -> Joint:
    """The joint at arc length ``s`` of the stretch: an exact point inside its edge and the side leading on.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton.
    stretch : Stretch
        The stretch.
    s : float
        The arc length from J, in pixels (0 < s <= length); keep it off the nodes (see :func:`joint_places`).

    Returns
    -------
    Joint
        The point (inside an edge, on its true straight or parabolic piece) and its forward side.
    """
    cum = stretch.lengths
    j = int(np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(stretch.edges) - 1))
    q = _along(stretch.xy, cum, float(s))
    e, forward = int(stretch.edges[j]), bool(stretch.forward[j])
    lo, hi = np.searchsorted(skeleton.piece_edge, [e, e + 1])
    best = None
    for piece in range(int(lo), int(hi)):
        pt, _ = project_on_piece(skeleton, piece, q)
        d = float(np.hypot(*(pt - q)))
        if best is None or d < best[0]:
            best = (d, piece, pt)
    assert best is not None  # every edge has a piece
    _, piece, pt = best
    sites = tuple(int(v) for v in skeleton.piece_sites[piece])
    point = SkeletonPoint(
        x=float(pt[0]), y=float(pt[1]), r=radius_at(skeleton, piece, pt), node=None, edge=e, piece=piece,
        distance=0.0, tangents=skeleton.feet(pt, sites), sites=sites,
    )
    side = next(sd for sd in skeleton.sides(point) if bool(sd.forward) == forward)
    return Joint(point, side)


def joint_places(stretch: Stretch, k: int) -> np.ndarray:
    """The arc lengths of J_1 .. J_k: k equal links, each place kept :data:`NODE_CLEARANCE` off the nodes.

    Parameters
    ----------
    stretch : Stretch
        The stretch.
    k : int
        The number of links.

    Returns
    -------
    ndarray (k,)
        Arc lengths in pixels, increasing.
    """
    length = stretch.length
    s = np.arange(1, k + 1) * (length / k)
    nodes = np.append(stretch.nodes_at(), length if stretch.end_node else np.inf)
    for i in range(k):
        near = nodes[np.abs(nodes - s[i]) < NODE_CLEARANCE]
        if near.size:
            s[i] = float(near[0]) - NODE_CLEARANCE
    return s


__all__ = ["NODE_CLEARANCE", "Stretch", "find_stretch", "joint_places", "snap_end", "stretch_joint"]
