"""Reaching with two joints: a shoulder and an elbow on one branch turned so that the limb's end meets a target.

The first joint J1 (the shoulder) is snapped as for a rotation, on the side that holds the second; the second,
J2 (the elbow), is the skeleton point nearest its click on the fragment beyond J1, placed inside an edge with
the side that leads on (as a bend's joints are, see :mod:`medialedit.core.deform.bend`). The limb's end P is the
point of the fragment beyond J2 farthest from J2. With the links' lengths L1 = |J2 - J1| and L2 = |P - J2|, the
two angles come from the analytic two-link solution (the law of cosines at J1), choosing of its two mirror
solutions the one that bends the elbow to the same side as the current pose. A target out of reach (farther than
L1 + L2, or nearer than |L1 - L2|) is met as closely as the limb can: straight towards it, or folded towards it.
Both cuts are made on the current skeleton in one pass (:func:`~medialedit.core.deform.chain.cut_chain`).

Coordinates are image coordinates (x = column, y = row, pixel centres at integers); angles in degrees,
positive = counter-clockwise as seen on screen.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from shapely.geometry.base import BaseGeometry

from medialedit.core.deform.chain import ChainCut, ChainPose, cut_chain
from medialedit.core.deform.fragment import fragment_segments
from medialedit.core.deform.joint import check_finite, resolve_joint
from medialedit.core.deform.stretch import NODE_CLEARANCE, find_stretch, snap_end, stretch_joint
from medialedit.core.errors import DeformationError
from medialedit.core.medial import Skeleton
from medialedit.core.shape import Figure, rotate_points, wrap_angle


@dataclass(frozen=True)
class ReachSolution:
    """The two angles that bring the limb's end to a target, and where the elbow and the end land.

    Parameters
    ----------
    angles : (float, float)
        The turns at J1 and J2, in degrees, counter-clockwise on screen.
    elbow : (float, float)
        J2 after the turns, in pixels.
    end : (float, float)
        The limb's end after the turns, in pixels.
    reachable : bool
        Whether the end lands on the target (False: the nearest the limb gets).
    """

    angles: tuple[float, float]
    elbow: tuple[float, float]
    end: tuple[float, float]
    reachable: bool


def _cross(a: np.ndarray, b: np.ndarray) -> float:
    """The z component of a x b for plane vectors."""
    return float(a[0] * b[1] - a[1] * b[0])


def _heading(v: np.ndarray) -> float:
    """The direction of ``v`` as a screen angle in degrees (counter-clockwise on screen: y points down)."""
    return -math.degrees(math.atan2(float(v[1]), float(v[0])))


def two_link(shoulder: ArrayLike, elbow: ArrayLike, end: ArrayLike, target: ArrayLike) -> ReachSolution:
    """The analytic two-link solution: turns at the shoulder and the elbow that bring ``end`` to ``target``.

    Of the two mirror solutions, the one whose elbow bends to the same side as now (the sign of the turn from
    the first link to the second); a straight limb takes the one with the smaller turn at the shoulder.

    Parameters
    ----------
    shoulder, elbow, end : array_like (2,)
        J1, J2 and the limb's end now, in pixels.
    target : array_like (2,)
        Where the end should go, in pixels.

    Returns
    -------
    ReachSolution
        The angles and the new places of the elbow and the end.

    Raises
    ------
    DeformationError
        When a link has no length, or the target is the shoulder itself.
    """
    p1, p2, pe, t = (np.asarray(v, dtype=float) for v in (shoulder, elbow, end, target))
    check_finite(*p1, *p2, *pe, *t, what="reach coordinates")
    l1, l2 = float(np.hypot(*(p2 - p1))), float(np.hypot(*(pe - p2)))
    to = t - p1
    d = float(np.hypot(*to))
    if l1 < 1e-9 or l2 < 1e-9:
        raise DeformationError("a link of the reach has no length: pick two joints apart, before the limb's end")
    if d < 1e-9:
        raise DeformationError("the reach target lies on the first joint: pick a target away from it")
    lo, hi = abs(l1 - l2), l1 + l2
    dc = min(max(d, lo), hi)
    reachable = lo - 1e-9 <= d <= hi + 1e-9
    cos_a = (l1 * l1 + dc * dc - l2 * l2) / (2.0 * l1 * dc)
    alpha = math.acos(max(-1.0, min(1.0, cos_a)))
    u = to / d
    goal = p1 + dc * u
    bend_now = _cross(p2 - p1, pe - p2)
    best = None
    for sign in (1.0, -1.0):
        c, s = math.cos(sign * alpha), math.sin(sign * alpha)
        e2 = p1 + l1 * np.array([c * u[0] - s * u[1], s * u[0] + c * u[1]])
        a1 = wrap_angle(_heading(e2 - p1) - _heading(p2 - p1))
        a2 = wrap_angle(_heading(goal - e2) - _heading(pe - p2) - a1)
        same = _cross(e2 - p1, goal - e2) * bend_now > 0.0
        key = (0 if same or bend_now == 0.0 else 1, abs(a1))
        if best is None or key < best[0]:
            best = (key, a1, a2, e2)
    assert best is not None
    _, a1, a2, e2 = best
    return ReachSolution((a1, a2), (float(e2[0]), float(e2[1])), (float(goal[0]), float(goal[1])), reachable)


@dataclass(frozen=True, eq=False)
class ReachCut:
    """Two joints on one branch cut in one pass, and the limb's end; made by :func:`cut_reach`.

    Parameters
    ----------
    chain : ChainCut
        The cut at J1 and J2.
    end : (float, float)
        The limb's end P (the point of the fragment beyond J2 farthest from J2), in pixels.
    """

    chain: ChainCut
    end: tuple[float, float]

    def solve(self, tx: float, ty: float) -> ReachSolution:
        """The turns that bring the limb's end to (tx, ty) (see :func:`two_link`).

        Parameters
        ----------
        tx, ty : float
            The target, in pixels.

        Returns
        -------
        ReachSolution
            The angles and where the elbow and the end land.
        """
        c = self.chain.centres
        return two_link(c[0], c[1], self.end, (tx, ty))

    def figure_at(self, tx: float, ty: float) -> BaseGeometry:
        """The preview figure with the limb reaching for (tx, ty): one union of the moved pieces.

        Parameters
        ----------
        tx, ty : float
            The target, in pixels.

        Returns
        -------
        BaseGeometry
            The polygons of the new figure, valid but not normalized.
        """
        return self.chain.figure_at(self.solve(tx, ty).angles)

    def result(self, tx: float, ty: float) -> Figure:
        """The new figure with the limb reaching for (tx, ty), normalized and thinned.

        Parameters
        ----------
        tx, ty : float
            The target, in pixels.

        Returns
        -------
        Figure
            The new figure.
        """
        return self.chain.result(self.solve(tx, ty).angles)

    def pose(self, tx: float, ty: float) -> ChainPose:
        """The chain with the angles that reach for (tx, ty) (what a history step keeps).

        Parameters
        ----------
        tx, ty : float
            The target, in pixels.

        Returns
        -------
        ChainPose
            The pose.
        """
        return self.chain.pose(self.solve(tx, ty).angles)


def cut_reach(skeleton: Skeleton, x1: float, y1: float, x2: float, y2: float, *, snap: float = 4.0) -> ReachCut:
    """The reach cut for a first joint near (x1, y1) and a second near (x2, y2) further along its branch.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton of the current figure.
    x1, y1 : float
        The click that names J1 (snapped as for a rotation; the side is the one holding J2).
    x2, y2 : float
        The click that names J2 (the nearest skeleton point on the fragment beyond J1).
    snap : float, default 4.0
        The snap radius of both joint searches.

    Returns
    -------
    ReachCut
        The cut and the limb's end.

    Raises
    ------
    SkeletonError
        When a click is far from the skeleton.
    DeformationError
        When J2 is not on the fragment beyond J1, the stretch between them crosses a loop, or a cut fails.
    """
    first = resolve_joint(skeleton, x1, y1, x2, y2, snap=snap)
    elbow = snap_end(skeleton, first, x2, y2, snap=snap)
    stretch = find_stretch(skeleton, first, elbow)
    s = stretch.length - (NODE_CLEARANCE if stretch.end_node else 0.0)
    if s <= NODE_CLEARANCE:
        raise DeformationError("the two joints of a reach coincide: pick the second further along the branch")
    second = stretch_joint(skeleton, stretch, s)
    a, b, _ = fragment_segments(skeleton, second.point, second.side)
    pts = np.vstack([a, b]) if len(a) else np.array([[second.point.x, second.point.y]])
    far = pts[int(np.argmax(np.hypot(pts[:, 0] - second.point.x, pts[:, 1] - second.point.y)))]
    return ReachCut(cut_chain(skeleton, [first, second]), (float(far[0]), float(far[1])))


def turned_end(cut: ReachCut, angles: tuple[float, float]) -> tuple[float, float]:
    """Where the limb's end lands after turning J1 and J2 by ``angles`` (an independent check of a solution).

    Parameters
    ----------
    cut : ReachCut
        The reach cut.
    angles : (float, float)
        The turns at J1 and J2, in degrees.

    Returns
    -------
    (float, float)
        The end's new place, in pixels.
    """
    c = cut.chain.centres
    e = rotate_points(rotate_points(np.asarray(cut.end), tuple(c[1]), angles[1]), tuple(c[0]), angles[0])
    return float(e[0]), float(e[1])


__all__ = ["ReachCut", "ReachSolution", "cut_reach", "turned_end", "two_link"]
