"""Splitting a figure at a joint: the part bounded by the boundary arc between the tangent points and the two
radii, and the rest (:func:`split_at`, used by :mod:`medialedit.core.deform.cut` and the chained cuts).

Coordinates are pixels, x = column, y = row.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry

from medialedit.core.deform.joint import loop_message
from medialedit.core.errors import DeformationError
from medialedit.core.shape import piece_holding, polygonal_part, project_on_segments


def split_at(
    figure: BaseGeometry,
    centre: tuple[float, float],
    radius: float,
    c1: np.ndarray,
    c2: np.ndarray,
    direction: np.ndarray,
) -> tuple[BaseGeometry, BaseGeometry, np.ndarray]:
    """Split ``figure`` by the polyline C1-O-C2 into the moving part, the rest and the bisector.

    The moving part is the piece bounded by the boundary arc between C1 and C2 on the side ``direction``
    points to, and the two radii. C1 and C2 must lie on the boundary of the component holding O (inside a
    side or at a vertex).

    Parameters
    ----------
    figure : BaseGeometry
        The figure (Polygon or MultiPolygon).
    centre : (float, float)
        O, in pixels.
    radius : float
        The inscribed radius at O.
    c1, c2 : ndarray (2,)
        The tangent points.
    direction : ndarray (2,)
        Points from O into the part that moves (the skeleton edge's direction).

    Returns
    -------
    moving : BaseGeometry
        The part that turns.
    rest : BaseGeometry
        ``figure`` without it.
    bisector : ndarray (2,)
        The unit vector of the radii's bisector on the moving side.

    Raises
    ------
    DeformationError
        When C1 and C2 coincide, lie on two different rings, or cut nothing off.
    """
    o = np.asarray(centre, dtype=float)
    c1, c2 = np.asarray(c1, dtype=float), np.asarray(c2, dtype=float)
    u1, u2, b = _radii_and_bisector(o, c1, c2, np.asarray(direction, dtype=float))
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
        raise DeformationError(loop_message(o[0], o[1]))
    ring = rings[ring1]
    arc_a = _arc(ring, s1, s2, c1, c2)
    arc_b = _arc(ring, s2, s1, c2, c1)
    closed_a, simple_a = _polygon(np.vstack([arc_a, o[None]]))
    closed_b, simple_b = _polygon(np.vstack([arc_b, o[None]]))
    probe_pt = shapely.Point(probe)
    inside = [g for g in (closed_a, closed_b) if g.covers(probe_pt)]
    simple = None
    if simple_a and simple_b and ring1 == 0 and len(inside) == 1:
        simple = _simple_split(parts, k, closed_a, closed_b, inside[0], np.vstack([c1, o, c2]))
    if simple is not None:
        return simple[0], simple[1], b
    moving: BaseGeometry = Polygon()
    if not inside:
        # C1 and C2 on a hole's ring with the moving side away from the arc between them (the base of a
        # peninsula into the hole): neither closed arc holds the probe; cut the component along the radii
        ends = np.vstack([c1 + _RADIUS_OVERSHOOT * u1, o, c2 + _RADIUS_OVERSHOOT * u2])
        moving = piece_holding(component, ends, probe_pt)
        if moving.is_empty:  # the probe is outside the figure too (a stub shorter than the probe's reach)
            inside = [min((closed_a, closed_b), key=lambda g: g.distance(probe_pt))]
    if inside:
        moving = polygonal_part(shapely.intersection(min(inside, key=lambda g: g.area), component))
    if moving.is_empty or moving.area <= 0.0:
        raise DeformationError(
            f"the cut at ({o[0]:.1f}, {o[1]:.1f}) cuts nothing off: pick another joint or side"
        )
    rest = polygonal_part(shapely.difference(figure, moving))
    return moving, rest, b


def _radii_and_bisector(
    o: np.ndarray, c1: np.ndarray, c2: np.ndarray, direction: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The unit radii towards C1 and C2 and the unit bisector on the side ``direction`` points to."""
    u1, u2 = c1 - o, c2 - o
    n1, n2 = math.hypot(*u1), math.hypot(*u2)
    if n1 == 0.0 or n2 == 0.0 or math.hypot(*(c1 - c2)) < 1e-9:
        raise DeformationError("the joint's tangent points coincide: nothing is cut off there")
    u1, u2 = u1 / n1, u2 / n2
    b = u1 + u2
    if math.hypot(*b) < 1e-9:  # opposite radii: the bisector is perpendicular to them
        b = np.array([-u1[1], u1[0]])
    b = b / math.hypot(*b)
    if float(b @ direction) < 0.0:
        b = -b
    return u1, u2, b


#: How far (px) the radii O-C1, O-C2 are drawn past the tangent points when the component is cut along them.
_RADIUS_OVERSHOOT = 1e-3


def _locate(rings: list[np.ndarray], p: np.ndarray) -> tuple[int, float]:
    """(ring index, position) of the boundary point nearest ``p``: position = segment index + fraction."""
    best = (math.inf, 0, 0.0)
    for k, ring in enumerate(rings):
        b = np.roll(ring, -1, axis=0)
        feet, t = project_on_segments(p, ring, b)
        rel = p - feet  # point_segment_distance's own steps, the projection made once
        d = np.hypot(rel[..., 0], rel[..., 1])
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


def _simple_split(
    parts: list[Polygon], k: int, closed_a: Polygon, closed_b: Polygon, moving_shell: Polygon, radii: np.ndarray
) -> tuple[Polygon, BaseGeometry] | None:
    """(moving, rest) without an overlay when C1 and C2 lie on the outline of the cut component ``parts[k]``
    and both closed arcs are simple polygons as built (:func:`_polygon` did not repair them).

    The radii C1-O-C2 lie in the joint's disk, inside the figure, so the two closed arcs split the component's
    outline exactly (``closed ∩ component`` is the closed arc itself, the component without it the other); a
    hole meets neither radius, so it lies wholly in one of them and goes with it. The other components stay in
    the rest as they are. None (the overlays decide) when a hole touches a radius or a piece is not valid.
    """
    other_shell = closed_b if moving_shell is closed_a else closed_a
    holes = list(parts[k].interiors)
    mine: list = []
    theirs: list = []
    if holes:
        rings = np.asarray(holes, dtype=object)
        if shapely.intersects(rings, shapely.linestrings(radii)).any():
            return None
        firsts = shapely.points(np.array([h.coords[0] for h in holes]))
        for hole, in_moving in zip(holes, shapely.covers(moving_shell, firsts).tolist(), strict=True):
            (mine if in_moving else theirs).append(hole)
    moving = Polygon(moving_shell.exterior, mine) if mine else moving_shell
    other = Polygon(other_shell.exterior, theirs) if theirs else other_shell
    if moving.area <= 0.0 or other.area <= 0.0 or (holes and not (moving.is_valid and other.is_valid)):
        return None
    rest = other if len(parts) == 1 else MultiPolygon([*parts[:k], other, *parts[k + 1 :]])
    # oriented as GEOS's overlays give their results (exteriors clockwise in (x, y) numbers): the same rings as
    # the overlay path, for whoever walks them
    return shapely.orient_polygons(moving, exterior_cw=True), shapely.orient_polygons(rest, exterior_cw=True)


def _polygon(coords: np.ndarray) -> tuple[BaseGeometry, bool]:
    """The polygon of ``coords`` made valid, and whether it was valid as built."""
    poly = Polygon(coords)
    if not poly.is_valid:
        return polygonal_part(shapely.make_valid(poly)), False
    return poly, True
