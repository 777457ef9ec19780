"""Rotation of a fragment of the figure at a joint of its skeleton (method.md, step 3).

A joint is a point O of the full skeleton with its inscribed circle S(O) of radius r and one *side*: an edge
leaving O. The side's two generating boundary sites have the tangent points C1, C2 (the feet of the
perpendiculars from O). The polyline C1-O-C2 cuts the figure in two: the moving part M_s on the side's
fragment and the rest. A rotation by ``angle`` gives ``union(rest, rotate(M_s, O, angle), S(O))``.

Coordinates are image coordinates (x = column, y = row, pixel centres at integers); angles are degrees,
positive = counter-clockwise as seen on screen (see :mod:`medialedit.core.shape.geometry`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry

from medialedit.core.errors import DeformationError, SkeletonError
from medialedit.core.shape.figure import Figure, normalize_figure
from medialedit.core.shape.geometry import disk, rotate_geometry, rotate_points

if TYPE_CHECKING:  # only for type hints: the skeleton module is imported by the caller
    from medialedit.core.medial.skeleton import Side, Skeleton, SkeletonPoint

#: Inscribed circles smaller than this (px) cannot serve as a joint: nothing of width is cut off there.
MIN_JOINT_RADIUS = 0.5
#: Chord error of the joint disk laid back onto the figure, px.
DISK_CHORD_ERROR = 0.05

_LOOP_MESSAGE = (
    "the joint at ({x:.1f}, {y:.1f}) lies on a loop of the skeleton around a hole: the part beyond it is "
    "not cut off there; pick a joint on a branch that leads away from the hole"
)


@dataclass(frozen=True)
class Joint:
    """A rotation joint: a point of the full skeleton and the side (edge leaving it) whose fragment turns."""

    point: SkeletonPoint
    side: Side


def _check_finite(*values: float, what: str = "coordinates") -> None:
    for v in values:
        try:
            ok = math.isfinite(float(v))
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise DeformationError(f"the {what} must be finite numbers, got {v!r}")


def check_angle(angle_deg: float) -> float:
    """``angle_deg`` as a float; raises :class:`DeformationError` for NaN, infinity or a non-number."""
    _check_finite(angle_deg, what="angle")
    return float(angle_deg)


def reduce_angle(angle_deg: float) -> float:
    """The same rotation as ``angle_deg`` with an angle in (-180, 180] degrees (360 becomes exactly 0)."""
    a = math.fmod(float(angle_deg), 360.0)
    if a > 180.0:
        a -= 360.0
    elif a <= -180.0:
        a += 360.0
    return a


def snap_joint(
    skeleton: Skeleton, x: float, y: float, snap: float = 4.0, max_distance: float | None = None
) -> SkeletonPoint:
    """The joint that a click at (x, y) picks: a graph vertex within ``snap`` px, else the nearest edge point.

    ``max_distance`` bounds the distance from (x, y) to the picked point; by default it is the point's
    inscribed radius plus ``snap`` (a click anywhere on the limb, but not beside it). Raises
    :class:`SkeletonError` when the click is farther than that.
    """
    _check_finite(x, y, what="joint coordinates")
    point = skeleton.nearest_point(float(x), float(y), snap=float(snap))
    limit = float(point.r) + float(snap) if max_distance is None else float(max_distance)
    if not point.distance <= limit:
        raise SkeletonError(
            f"no skeleton near ({x:.1f}, {y:.1f}): the nearest skeleton point is {point.distance:.1f} px away "
            f"(at most {limit:.1f} px allowed)"
        )
    return point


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


def _edges_points(skeleton: Skeleton, edges: np.ndarray) -> np.ndarray:
    """All samples (M, 2) of whole edges, vectorized over the offsets."""
    edges = np.asarray(edges, dtype=int).ravel()
    if edges.size == 0:
        return np.empty((0, 2))
    offsets = np.asarray(skeleton.edge_offsets)
    starts, ends = offsets[edges], offsets[edges + 1]
    lengths = ends - starts
    idx = np.repeat(starts - np.cumsum(lengths) + lengths, lengths) + np.arange(lengths.sum())
    return np.asarray(skeleton.points)[idx, :2]


def fragment_points(skeleton: Skeleton, point: SkeletonPoint, side: Side) -> tuple[np.ndarray, bool]:
    """The skeleton samples (M, 2) of the fragment on ``side`` of ``point``, and whether the walk returned."""
    walk = skeleton.walk(point, side)
    whole = [e for e in np.asarray(walk.edges, dtype=int).ravel() if e != walk.partial_edge]
    parts = [_edges_points(skeleton, np.asarray(whole, dtype=int))]
    if walk.partial_edge is not None:
        parts.append(_edge_part(skeleton, point, side)[:, :2])
    return np.vstack(parts), bool(walk.returned)


def choose_side(skeleton: Skeleton, point: SkeletonPoint, tx: float, ty: float) -> Side:
    """The side of ``point`` whose fragment (the walk of method.md 3.3) holds the skeleton point nearest (tx, ty).

    Ties go to the side listed first by ``skeleton.sides``. Raises :class:`SkeletonError` when the point has
    no side (an isolated vertex).
    """
    _check_finite(tx, ty, what="side coordinates")
    sides = list(skeleton.sides(point))
    if not sides:
        raise SkeletonError(f"nothing leaves the skeleton point ({point.x:.1f}, {point.y:.1f}): no side to turn")
    if len(sides) == 1:
        return sides[0]
    best, best_d = sides[0], math.inf
    for side in sides:
        pts, _ = fragment_points(skeleton, point, side)
        # the joint itself belongs to every side: leave it out so that it does not decide ties
        far = np.hypot(pts[:, 0] - point.x, pts[:, 1] - point.y) > 1e-9
        pts = pts[far] if far.any() else pts
        d = float(np.min(np.hypot(pts[:, 0] - tx, pts[:, 1] - ty)))
        if d < best_d:
            best, best_d = side, d
    return best


def rest_arc_degrees(skeleton: Skeleton, point: SkeletonPoint, side: Side) -> float:
    """The angle (degrees) of the joint circle's arc that borders the rest when ``side`` turns.

    Near a disk laid back by an earlier rotation the skeleton has clusters of vertices joined by short
    spokes to the disk polygon's corners; at some of them the side towards the target has both tangent
    points on the same short piece of arc, and the cut would keep only a sliver: the rest arc is tiny.
    """
    o = np.array([point.x, point.y], dtype=float)
    c = np.asarray(side.tangents, dtype=float).reshape(2, 2) - o
    n = np.hypot(c[:, 0], c[:, 1])
    if not np.all(n > 0):
        return 0.0
    u1, u2 = c[0] / n[0], c[1] / n[1]
    between = math.degrees(math.acos(max(-1.0, min(1.0, float(u1 @ u2)))))
    try:
        d = _tangent_direction(skeleton, point, side)
    except DeformationError:
        return 0.0
    moving = between if float(d @ (u1 + u2)) >= 0.0 else 360.0 - between
    return 360.0 - moving


#: A cut whose rest keeps less than this arc of the joint circle (degrees) is a degenerate one (see
#: :func:`rest_arc_degrees`); :func:`resolve_joint` then looks at the other vertices within the snap radius.
MIN_REST_ARC = 45.0


def resolve_joint(skeleton: Skeleton, x: float, y: float, tx: float, ty: float, snap: float = 4.0) -> Joint:
    """The joint and side for a rotation at (x, y) towards (tx, ty): :func:`snap_joint` and
    :func:`choose_side`, except that a vertex whose cut would keep only a sliver of the rest (a spoke vertex
    inside an earlier joint disk, see :func:`rest_arc_degrees`) or whose circle has zero radius (a corner)
    gives way to the next vertex within ``snap`` px, or to the nearest point inside an edge.
    Raises :class:`SkeletonError` when (x, y) is too far from the skeleton.
    """
    first = snap_joint(skeleton, x, y, snap=snap)
    side = choose_side(skeleton, first, tx, ty)
    if first.node is None or (
        first.r >= MIN_JOINT_RADIUS and rest_arc_degrees(skeleton, first, side) >= MIN_REST_ARC
    ):
        return Joint(first, side)
    nodes = np.asarray(skeleton.nodes, dtype=float)
    d = np.hypot(nodes[:, 0] - x, nodes[:, 1] - y)
    order = [int(k) for k in np.argsort(d) if d[k] <= snap and int(k) != first.node]
    candidates = [skeleton.nearest_point(nodes[k, 0], nodes[k, 1], snap=1e-9) for k in order]
    candidates.append(skeleton.nearest_point(x, y, snap=0.0))
    fallback = Joint(first, side)
    for point in candidates:
        if point.r < MIN_JOINT_RADIUS:
            continue
        s = choose_side(skeleton, point, tx, ty)
        if rest_arc_degrees(skeleton, point, s) >= MIN_REST_ARC:
            return Joint(point, s)
        if fallback.point.r < MIN_JOINT_RADIUS:
            fallback = Joint(point, s)  # a real circle at least, even if it keeps little of the rest
    return fallback


@dataclass(frozen=True)
class Cut:
    """The figure cut at a joint: ``moving`` (M_s) turns around ``centre``, ``rest`` stays, ``disk`` fills.

    ``direction`` is the unit vector at the centre that points into the moving part (the bisector of the two
    radii to the tangent points on the fragment's side), ``tangents`` are C1 and C2 (2, 2).
    """

    joint: Joint
    moving: Figure
    rest: BaseGeometry
    disk: Polygon
    centre: tuple[float, float]
    radius: float
    tangents: np.ndarray = field(repr=False, compare=False, default=None)
    direction: tuple[float, float] = field(repr=False, compare=False, default=(1.0, 0.0))
    _base: BaseGeometry = field(repr=False, compare=False, default=None)

    def figure_at(self, angle_deg: float) -> BaseGeometry:
        """The preview figure with the moving part turned by ``angle_deg`` (screen-CCW) around the centre.

        Rotate + union + disk only (the disk is its own image under the rotation, so rest and disk are
        united once when the cut is made). Valid but not normalized; see :func:`rotate_fragment`.
        """
        a = reduce_angle(check_angle(angle_deg))
        moved = self.moving if a == 0.0 else rotate_geometry(self.moving, self.centre, a)
        out = shapely.union(self._base, moved)
        # an overlay may add stray lines where parts touch; the figure is the polygons
        return out if out.geom_type in ("Polygon", "MultiPolygon") else _polygonal(out)

    def result(self, angle_deg: float) -> Figure:
        """The new figure after turning by ``angle_deg``, made a clean figure.

        As :meth:`figure_at`, but the disk polygon gets the four points where the radii to the tangent points
        meet the circle (C1, C2 and their turned images) as extra vertices: the corners of the rest and of
        the turned part sit on the true circle, and without them the union would keep notches up to the
        chord error deep there, each a tiny concave corner that the next skeleton would sprout a branch for.
        """
        a = reduce_angle(check_angle(angle_deg))
        if self.tangents is None:
            return normalize_figure(self.figure_at(a))
        moved = self.moving if a == 0.0 else rotate_geometry(self.moving, self.centre, a)
        corners = np.vstack([self.tangents, rotate_points(self.tangents, self.centre, a)])
        full_disk = _disk_through(self.disk, self.centre, self.radius, corners)
        return normalize_figure(shapely.union_all([self.rest, moved, full_disk]))


def _tangent_direction(skeleton: Skeleton, point: SkeletonPoint, side: Side) -> np.ndarray:
    """Unit vector from the point along the side's edge (chord to the first sample clearly away from it)."""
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


def cut_fragment(skeleton: Skeleton, joint: Joint) -> Cut:
    """Cut the skeleton's figure at ``joint``: M_s on the side's fragment, the rest, and the joint's disk.

    Raises :class:`DeformationError` when the joint lies on a loop around a hole (the walk comes back to it),
    when its inscribed circle has (almost) zero radius, or when the cut does not separate the figure.
    """
    point, side = joint.point, joint.side
    x, y, r = float(point.x), float(point.y), float(point.r)
    _check_finite(x, y, r, what="joint coordinates")
    walk = skeleton.walk(point, side)
    if walk.returned:
        raise DeformationError(_LOOP_MESSAGE.format(x=x, y=y))
    if r < MIN_JOINT_RADIUS:
        raise DeformationError(
            f"the joint at ({x:.1f}, {y:.1f}) has an inscribed circle of radius {r:.2f} px (a corner of the "
            "outline): pick a joint further inside the figure"
        )
    tangents = np.asarray(side.tangents, dtype=float).reshape(2, 2)
    d = _tangent_direction(skeleton, point, side)
    moving, rest, bisector = split_at(skeleton.figure, (x, y), r, tangents[0], tangents[1], d)
    jdisk = disk((x, y), r, chord_error=DISK_CHORD_ERROR)
    base = shapely.union(rest, jdisk)
    shapely.prepare(base)
    return Cut(joint, moving, rest, jdisk, (x, y), r, tangents, (float(bisector[0]), float(bisector[1])), base)


def rotate_fragment(skeleton: Skeleton, joint: Joint, angle_deg: float) -> Figure:
    """One full rotation: the figure with the joint's fragment turned by ``angle_deg``, normalized.

    ``union(rest, rotate(M_s), disk(O, r))`` with a disk of chord error <= 0.05 px, made valid, slivers
    under 1e-3 px^2 removed. Raises :class:`DeformationError` (see :func:`cut_fragment`, bad angle).
    """
    angle = check_angle(angle_deg)
    return cut_fragment(skeleton, joint).result(angle)


# --------------------------------------------------------------------------- the cut itself (pure geometry)


def split_at(
    figure: BaseGeometry,
    centre: tuple[float, float],
    radius: float,
    c1: np.ndarray,
    c2: np.ndarray,
    direction: np.ndarray,
) -> tuple[BaseGeometry, BaseGeometry, np.ndarray]:
    """Split ``figure`` by the polyline C1-O-C2 into (moving, rest, bisector).

    ``direction`` points from O into the part that moves (the skeleton edge's direction); the moving part is
    the piece bounded by the boundary arc between C1 and C2 on that side and the two radii. ``bisector`` is
    the unit vector of the radii's bisector on the moving side. C1 and C2 must lie on the boundary of the
    component holding O (inside a side or at a vertex); raises :class:`DeformationError` otherwise.
    """
    o = np.asarray(centre, dtype=float)
    c1, c2 = np.asarray(c1, dtype=float), np.asarray(c2, dtype=float)
    u1, u2 = c1 - o, c2 - o
    n1, n2 = math.hypot(*u1), math.hypot(*u2)
    if n1 == 0.0 or n2 == 0.0 or math.hypot(*(c1 - c2)) < 1e-9:
        raise DeformationError("the joint's tangent points coincide: nothing is cut off there")
    u1, u2 = u1 / n1, u2 / n2
    b = u1 + u2
    if math.hypot(*b) < 1e-9:  # opposite radii: the bisector is perpendicular to them
        b = np.array([-u1[1], u1[0]])
    b = b / math.hypot(*b)
    if float(b @ np.asarray(direction, dtype=float)) < 0.0:
        b = -b
    probe = o + 0.5 * radius * b  # inside the disk, strictly inside the moving sector

    parts = list(shapely.get_parts(figure))
    pt = shapely.Point(o)
    k = int(np.argmin([p.distance(pt) for p in parts]))
    component = parts[k]
    rings = [np.asarray(component.exterior.coords)[:-1]]
    rings += [np.asarray(h.coords)[:-1] for h in component.interiors]
    ring1, s1 = _locate(rings, c1)
    ring2, s2 = _locate(rings, c2)
    if ring1 != ring2:
        # the radii end on two different rings (outline and a hole): they cannot cut anything off
        raise DeformationError(_LOOP_MESSAGE.format(x=o[0], y=o[1]))
    ring = rings[ring1]
    arc_a = _arc(ring, s1, s2, c1, c2)
    arc_b = _arc(ring, s2, s1, c2, c1)
    closed_a = _polygon(np.vstack([arc_a, o[None]]))
    closed_b = _polygon(np.vstack([arc_b, o[None]]))
    probe_pt = shapely.Point(probe)
    inside = [g for g in (closed_a, closed_b) if g.covers(probe_pt)]
    if not inside:
        inside = [min((closed_a, closed_b), key=lambda g: g.distance(probe_pt))]
    chosen = min(inside, key=lambda g: g.area)
    moving = _polygonal(shapely.intersection(chosen, component))
    if moving.is_empty or moving.area <= 0.0:
        raise DeformationError(
            f"the cut at ({o[0]:.1f}, {o[1]:.1f}) cuts nothing off: pick another joint or side"
        )
    rest = _polygonal(shapely.difference(figure, moving))
    return moving, rest, b


def _locate(rings: list[np.ndarray], p: np.ndarray) -> tuple[int, float]:
    """(ring index, position) of the boundary point nearest ``p``: position = segment index + fraction."""
    best = (math.inf, 0, 0.0)
    for k, ring in enumerate(rings):
        a = ring
        b = np.roll(ring, -1, axis=0)
        ab = b - a
        ll = np.einsum("ij,ij->i", ab, ab)
        t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.where(ll > 0, ll, 1.0), 0.0, 1.0)
        foot = a + t[:, None] * ab
        d = np.hypot(foot[:, 0] - p[0], foot[:, 1] - p[1])
        j = int(np.argmin(d))
        if d[j] < best[0]:
            best = (float(d[j]), k, j + float(t[j]))
    return best[1], best[2] % len(rings[best[1]])


def _arc(ring: np.ndarray, s_from: float, s_to: float, p_from: np.ndarray, p_to: np.ndarray) -> np.ndarray:
    """The ring's points going forward from position ``s_from`` to ``s_to``, with the two end points.

    A vertex within a hair of either end is replaced by that end (a tangent point at a polygon vertex).
    """
    n = len(ring)
    span = (s_to - s_from) % n
    pos = (np.arange(n) - s_from) % n
    eps = 1e-9
    keep = np.flatnonzero((pos > eps) & (pos < span - eps))
    keep = keep[np.argsort(pos[keep])]
    return np.vstack([p_from[None], ring[keep], p_to[None]])


def _disk_through(
    polygon: Polygon, centre: tuple[float, float], radius: float, points: np.ndarray
) -> Polygon:
    """The inscribed disk polygon with ``points`` (moved onto the circle) added as vertices in angular order;
    still convex and inside the true circle."""
    o = np.asarray(centre, dtype=float)
    ring = np.asarray(polygon.exterior.coords)[:-1]
    rel = np.asarray(points, dtype=float) - o
    n = np.hypot(rel[:, 0], rel[:, 1])
    extra = o + rel[n > 0] / n[n > 0, None] * radius
    allp = np.vstack([ring, extra])
    ang = np.arctan2(allp[:, 1] - o[1], allp[:, 0] - o[0])
    order = np.argsort(ang, kind="stable")
    allp, ang = allp[order], ang[order]
    keep = np.concatenate([[True], np.diff(ang) > 1e-9])
    return Polygon(allp[keep])


def _polygon(coords: np.ndarray) -> BaseGeometry:
    poly = Polygon(coords)
    if not poly.is_valid:
        poly = _polygonal(shapely.make_valid(poly))
    return poly


def _polygonal(geom: BaseGeometry) -> BaseGeometry:
    """Only the polygonal parts of ``geom`` (overlays and repairs may add lines and points)."""
    polys = [p for p in shapely.get_parts(geom) if isinstance(p, Polygon) and not p.is_empty]
    polys += [q for p in shapely.get_parts(geom) if isinstance(p, MultiPolygon) for q in p.geoms]
    if not polys:
        return Polygon()
    return polys[0] if len(polys) == 1 else MultiPolygon(polys)
