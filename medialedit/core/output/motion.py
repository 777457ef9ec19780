"""The motions of an edit as rendering needs them, and the recognition of motions that cancel out.

A :class:`Motion` is one applied rotation in the coordinates after it: the joint's centre and radius, the
angle, the turned part (``moved``), the part's place before (``moving``), the rest, and the two arcs of the joint
disk that border the rest and the turned part. Consecutive motions that undo each other (the same centre and
radius within :data:`IDENTITY_TOLERANCE`, angles summing to zero, the second turning back what the first turned)
compose to the identity on every piece (rest, part, disk), so :func:`effective_motions` drops both: an edit and
its inverse give the source's pixels back exactly.

Coordinates: x = column, y = row, pixel centres at integers; angles in degrees, counter-clockwise on screen.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from medialedit.core.deform import Cut
from medialedit.core.shape import rotate_geometry, rotate_points, wrap_angle

TWO_PI = 2.0 * math.pi
#: Centres, radii (px) and angles (degrees) this close are the same when motions are composed.
IDENTITY_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Motion:
    """One rotation as rendering needs it, in the coordinates after it: centre, radius, angle (degrees,
    (-180, 180]), the turned part (``moved``), its place before (``moving``), the rest, and the disk arcs
    (start, width) in radians of atan2 in (x, y) numbers that border the rest and the turned part."""

    centre: tuple[float, float]
    radius: float
    angle: float
    moved: BaseGeometry
    rest: BaseGeometry
    rest_arc: tuple[float, float]
    moving_arc: tuple[float, float]
    moving: BaseGeometry | None = None

    @classmethod
    def from_cut(cls, cut: Cut, angle_deg: float) -> Motion:
        """The motion of turning ``cut``'s moving part by ``angle_deg``."""
        a = wrap_angle(angle_deg)
        o = np.asarray(cut.centre, dtype=float)
        c1, c2 = np.asarray(cut.tangents, dtype=float)
        b = o + np.asarray(cut.direction, dtype=float)
        moved = rotate_geometry(cut.moving, cut.centre, a) if a else cut.moving
        rc1, rc2, rb = rotate_points(np.array([c1, c2, b]), cut.centre, a)
        # the rest's arc is the one between the tangent points away from the moving direction
        rest_arc = _complement(_arc(o, c1, c2, b))
        moving_arc = _arc(o, rc1, rc2, rb)
        shapely.prepare(moved)
        shapely.prepare(cut.rest)
        return cls(cut.centre, float(cut.radius), a, moved, cut.rest, rest_arc, moving_arc, cut.moving)

    def bounds(self) -> tuple[float, float, float, float]:
        """The bounds of everything this motion changes: the part before and after, and the joint disk."""
        ox, oy = self.centre
        r = self.radius
        boxes = [self.moved.bounds, (ox - r, oy - r, ox + r, oy + r)]
        if self.moving is not None:
            boxes.append(self.moving.bounds)
        arr = np.array([b for b in boxes if all(math.isfinite(v) for v in b)])
        return float(arr[:, 0].min()), float(arr[:, 1].min()), float(arr[:, 2].max()), float(arr[:, 3].max())


def _angle(o: np.ndarray, p: np.ndarray) -> float:
    return math.atan2(p[1] - o[1], p[0] - o[0]) % TWO_PI


def _arc(o: np.ndarray, p: np.ndarray, q: np.ndarray, through: np.ndarray) -> tuple[float, float]:
    """The arc (start, width), counter-clockwise in atan2 terms, between the directions to p and q that
    holds the direction to ``through``."""
    a, b, m = _angle(o, p), _angle(o, q), _angle(o, through)
    w = (b - a) % TWO_PI
    if (m - a) % TWO_PI <= w:
        return a, w
    return b, TWO_PI - w


def _complement(arc: tuple[float, float]) -> tuple[float, float]:
    return (arc[0] + arc[1]) % TWO_PI, TWO_PI - arc[1]


def cancels(first: Motion, second: Motion, tol: float = IDENTITY_TOLERANCE) -> bool:
    """Whether ``second`` undoes ``first`` exactly: the same joint (centre and radius within ``tol`` px), the
    angles summing to zero (within ``tol`` degrees), and ``second`` turning back the part ``first`` turned."""
    if math.dist(first.centre, second.centre) > tol or abs(first.radius - second.radius) > tol:
        return False
    if abs(wrap_angle(first.angle + second.angle)) > tol:
        return False
    if second.moving is None:
        return False
    a, b = np.asarray(first.moved.bounds), np.asarray(second.moving.bounds)
    if not np.all(np.abs(a - b) <= 1e-6 * max(1.0, float(np.abs(a).max()))):
        return False
    area = first.moved.area
    return abs(area - second.moving.area) <= 1e-9 * max(1.0, area)


def effective_motions(motions: list[Motion]) -> list[Motion]:
    """``motions`` without zero turns and without the pairs that cancel out (innermost first, like brackets:
    +a, +b, -b, -a leaves nothing)."""
    stack: list[Motion] = []
    for m in motions:
        if m.angle == 0.0:
            continue
        if stack and cancels(stack[-1], m):
            stack.pop()
        else:
            stack.append(m)
    return stack


def document_motions(document) -> list[Motion]:
    """The motions of the document's applied steps (cached per step in ``document.render_cache``)."""
    cache = document.render_cache.setdefault("motions", {})
    motions = []
    for step in document.steps:
        m = cache.get(id(step))
        if m is None or m[0] is not step:
            m = (step, Motion.from_cut(step.cut, step.angle))
            cache[id(step)] = m
        motions.append(m[1])
    # keep only the applied steps: an entry holds its step (cut, figure, skeleton) alive, and undone steps that a
    # new rotation replaced would otherwise pile up for the document's whole life (found by the editor soak)
    document.render_cache["motions"] = {id(s): cache[id(s)] for s in document.steps}
    return motions


__all__ = ["IDENTITY_TOLERANCE", "Motion", "cancels", "document_motions", "effective_motions"]
