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

import dataclasses
import itertools
import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from medialedit.core.deform import BendCut, ChainPose, Cut
from medialedit.core.shape import rotate_geometry, rotate_points, wrap_angle

TWO_PI = 2.0 * math.pi
#: Numbers for the chains of motions made (see :attr:`Motion.chain`).
_CHAINS = itertools.count()
#: Centres, radii (px) and angles (degrees) this close are the same when motions are composed.
IDENTITY_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Motion:
    """One rotation as rendering needs it, in the coordinates after it.

    Parameters
    ----------
    centre : (float, float)
        The joint's centre, in pixels.
    radius : float
        The joint disk's radius, in pixels.
    angle : float
        The turn, in degrees, in (-180, 180].
    moved : BaseGeometry
        The turned part, after the turn.
    rest : BaseGeometry
        The part that stays.
    rest_arc : (float, float)
        The arc (start, width) of the joint disk that borders the rest, in radians of atan2 in (x, y) numbers.
    moving_arc : (float, float)
        The arc (start, width) of the joint disk that borders the turned part, after the turn.
    moving : BaseGeometry or None, default None
        The turned part's place before the turn.
    region : tuple of BaseGeometry or None, default None
        What this motion changes in the picture beyond its disk (None: ``moved`` and ``moving``).
    chain : int or None, default None
        The number of the chain (a bend's or a reach's step) this motion is a joint of, or None.
    """

    centre: tuple[float, float]
    radius: float
    angle: float
    moved: BaseGeometry
    rest: BaseGeometry
    rest_arc: tuple[float, float]
    moving_arc: tuple[float, float]
    moving: BaseGeometry | None = None
    #: What this motion changes in the picture, beyond its disk (None: ``moved`` and ``moving``); a chain's
    #: inner rotations change nothing the chain's last one does not cover, and name only their disks (``()``).
    region: tuple[BaseGeometry, ...] | None = None
    #: The chain (a bend's or a reach's step) this motion is a joint of, or None; mapping back, a chain's joint
    #: moves only the points that the joint further out (mapped just before it) moved.
    chain: int | None = None

    def changed_parts(self) -> list[BaseGeometry]:
        """The polygons whose neighbourhood this motion changes (its disk aside): :attr:`region` or both places.

        Returns
        -------
        list of BaseGeometry
            ``region``, or ``moved`` and ``moving`` (when known).
        """
        if self.region is not None:
            return list(self.region)
        return [g for g in (self.moved, self.moving) if g is not None]

    @classmethod
    def from_cut(cls, cut: Cut, angle_deg: float, *, region: tuple[BaseGeometry, ...] | None = None) -> Motion:
        """The motion of turning ``cut``'s moving part by ``angle_deg``.

        Parameters
        ----------
        cut : Cut
            The cut of the joint.
        angle_deg : float
            The turn, in degrees (wrapped to (-180, 180]).
        region : tuple of BaseGeometry or None, default None
            What the motion changes beyond its disk (see :attr:`region`).

        Returns
        -------
        Motion
            The motion, with its parts prepared for shapely's predicates.
        """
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
        return cls(cut.centre, float(cut.radius), a, moved, cut.rest, rest_arc, moving_arc, cut.moving, region)

    def bounds(self) -> tuple[float, float, float, float]:
        """The bounds of everything this motion changes: the part before and after, and the joint disk.

        Returns
        -------
        (float, float, float, float)
            (minx, miny, maxx, maxy), in pixels, over the finite bounds.
        """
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
    """Whether ``second`` undoes ``first`` exactly.

    That is: the same joint (centre and radius within ``tol`` px), the angles summing to zero (within ``tol``
    degrees), and ``second`` turning back the part ``first`` turned.

    Parameters
    ----------
    first : Motion
        The earlier motion.
    second : Motion
        The motion right after it.
    tol : float, default IDENTITY_TOLERANCE
        The tolerance on centres, radii (px) and the angle sum (degrees).

    Returns
    -------
    bool
        True when the two compose to the identity.
    """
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
    """``motions`` without zero turns and without the pairs that cancel out.

    Pairs are matched innermost first, like brackets: +a, +b, -b, -a leaves nothing.

    Parameters
    ----------
    motions : list of Motion
        The motions, in the order applied.

    Returns
    -------
    list of Motion
        The motions that remain, in order.
    """
    stack: list[Motion] = []
    for m in motions:
        if m.angle == 0.0:
            continue
        if stack and cancels(stack[-1], m):
            stack.pop()
        else:
            stack.append(m)
    return stack


def cut_motions(cut: Cut | BendCut | ChainPose, angle_deg: float = 0.0) -> list[Motion]:
    """The motions of turning a cut: one for a rotation's cut, one per joint for a bend's or a chain pose's.

    A chain is mapped as its single rotations from the far end (``ChainCut.singles``), all with one
    :attr:`Motion.chain` number; the last of them that turns names what the whole chain changes (the part beyond
    the first joint, before and after), the others only their disks.

    Parameters
    ----------
    cut : Cut, BendCut or ChainPose
        What turns.
    angle_deg : float, default 0.0
        The angle of a :class:`Cut`, or a bend's total angle, in degrees; a chain pose has its own angles.

    Returns
    -------
    list of Motion
        The motions, in the order they are applied.
    """
    if isinstance(cut, Cut):
        return [Motion.from_cut(cut, angle_deg)]
    pose = cut.pose(angle_deg) if isinstance(cut, BendCut) else cut
    chain = next(_CHAINS)
    motions = [dataclasses.replace(Motion.from_cut(c, a, region=()), chain=chain) for c, a in pose.singles()]
    turning = [i for i, m in enumerate(motions) if m.angle != 0.0]
    if turning:
        i = turning[-1]
        motions[i] = dataclasses.replace(motions[i], region=(motions[-1].moved, pose.chain.moving))
    return motions


def step_frame(step, fraction: float) -> tuple[BaseGeometry, list[Motion]]:
    """The figure and the motions of ``step`` done to ``fraction`` (0..1] of its angle (an animation's frame).

    Parameters
    ----------
    step : Step
        An applied step (a rotation, or a bend's or a reach's chain pose).
    fraction : float
        How much of the step's turn is done.

    Returns
    -------
    figure : BaseGeometry
        The figure at that point (the step's own figure at 1).
    motions : list of Motion
        The step's motions at that point.
    """
    cut = step.cut
    if isinstance(cut, ChainPose):
        angles = [a * fraction for a in cut.angles]
        partial = cut.chain.pose(angles)
        return (step.figure if fraction == 1.0 else cut.chain.figure_at(angles)), cut_motions(partial)
    angle = step.angle * fraction
    return (step.figure if fraction == 1.0 else cut.figure_at(angle)), cut_motions(cut, angle)


def document_motions(document) -> list[Motion]:
    """The motions of the document's applied steps (cached per step in ``document.render_cache``).

    Parameters
    ----------
    document : EditDocument
        The document.

    Returns
    -------
    list of Motion
        In the order applied; a bend or a reach step gives one motion per joint (see :func:`cut_motions`).
    """
    cache = document.render_cache.setdefault("motions", {})
    motions = []
    for step in document.steps:
        m = cache.get(id(step))
        if m is None or m[0] is not step:
            m = (step, cut_motions(step.cut, step.angle))
            cache[id(step)] = m
        motions.extend(m[1])
    # keep only the applied steps: an entry holds its step (cut, figure, skeleton) alive, and undone steps that a
    # new rotation replaced would otherwise pile up for the document's whole life (found by the editor soak)
    document.render_cache["motions"] = {id(s): cache[id(s)] for s in document.steps}
    return motions


__all__ = [
    "IDENTITY_TOLERANCE", "Motion", "cancels", "cut_motions", "document_motions", "effective_motions", "step_frame",
]
