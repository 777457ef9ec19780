"""Joints: where on the skeleton a rotation turns, and which side of that point moves (docs/method.md, step 3).

A joint is a point O of the full skeleton (a node, or a point inside an edge) and one *side* of it: an edge
leaving O. The side's fragment is the depth-first walk from the side's far end with O blocked. These functions
are the policy that the document, the command line and the editor share: :func:`snap_joint` finds the point a
click names, :func:`choose_side` the side that holds a target, :func:`resolve_joint` both, with the rule that a
degenerate node gives way to a better joint nearby.

Coordinates are image coordinates (x = column, y = row, pixel centres at integers).

References
----------
.. [1] L. M. Mestetskii, "Continuous morphology of binary images: figures, skeletons, circulars", Fizmatlit,
   2009 (in Russian). The fragment walk and the cut at a joint are the method of docs/method.md, step 3.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from medialedit.core.deform.fragment import fragment_distance, rest_arc_degrees
from medialedit.core.errors import DeformationError, SkeletonError
from medialedit.core.medial import Side, Skeleton, SkeletonPoint

#: Inscribed circles smaller than this (px) cannot serve as a joint: nothing of width is cut off there.
MIN_JOINT_RADIUS = 0.5


def loop_message(x: float, y: float) -> str:
    """The one-line refusal for a joint at (x, y) on a loop of the skeleton around a hole.

    Parameters
    ----------
    x, y : float
        The joint, in pixels.

    Returns
    -------
    str
        The message, the same wherever the refusal is made (cut, pick, document).
    """
    return (
        f"the joint at ({x:.1f}, {y:.1f}) lies on a loop of the skeleton around a hole: the part beyond it is "
        "not cut off there; pick a joint on a branch that leads away from the hole"
    )


def corner_message(x: float, y: float, r: float) -> str:
    """The one-line refusal for a joint at (x, y) whose inscribed circle (radius r) is a corner's.

    Parameters
    ----------
    x, y : float
        The joint, in pixels.
    r : float
        Its inscribed radius, in pixels (below :data:`MIN_JOINT_RADIUS`).

    Returns
    -------
    str
        The message.
    """
    return (
        f"the joint at ({x:.1f}, {y:.1f}) has an inscribed circle of radius {r:.2f} px (a corner of the "
        "outline): pick a joint further inside the figure"
    )


@dataclass(frozen=True)
class Joint:
    """A rotation joint: a point of the full skeleton and the side (edge leaving it) whose fragment turns.

    Parameters
    ----------
    point : SkeletonPoint
        The centre O of the rotation: a node of the skeleton or a point inside an edge.
    side : Side
        One of ``skeleton.sides(point)``: the fragment beyond it is what turns.
    """

    point: SkeletonPoint
    side: Side


def check_finite(*values: float, what: str = "coordinates") -> None:
    """Refuse any value that is not a finite number.

    Parameters
    ----------
    *values : float
        The values to check (user input: anything); each must convert to a finite float.
    what : str, default "coordinates"
        What the values are, for the message ("the {what} must be finite numbers").

    Raises
    ------
    DeformationError
        For the first value that is NaN, infinite or not a number.
    """
    for v in values:
        try:
            ok = math.isfinite(float(v))
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise DeformationError(f"the {what} must be finite numbers, got {v!r}")


def check_angle(angle_deg: float) -> float:
    """An angle checked and made a float.

    Parameters
    ----------
    angle_deg : float
        The angle in degrees.

    Returns
    -------
    float
        ``float(angle_deg)``.

    Raises
    ------
    DeformationError
        For NaN, infinity or a non-number.
    """
    check_finite(angle_deg, what="angle")
    return float(angle_deg)


def snap_joint(
    skeleton: Skeleton, x: float, y: float, snap: float = 4.0, max_distance: float | None = None
) -> SkeletonPoint:
    """The joint that a click at (x, y) picks: a node within ``snap`` px, else the nearest edge point.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton.
    x, y : float
        The click, in pixels.
    snap : float, default 4.0
        A node within this distance (px) wins over the nearest point inside an edge.
    max_distance : float or None, default None
        The largest distance allowed from (x, y) to the picked point; None: the point's inscribed radius plus
        ``snap`` (a click anywhere on the limb, but not beside it).

    Returns
    -------
    SkeletonPoint
        The picked point, with its distance from the click.

    Raises
    ------
    SkeletonError
        When the click is farther than allowed.
    DeformationError
        When a coordinate is not a finite number.
    """
    check_finite(x, y, what="joint coordinates")
    point = skeleton.nearest_point(float(x), float(y), snap=float(snap))
    limit = float(point.r) + float(snap) if max_distance is None else float(max_distance)
    if not point.distance <= limit:
        raise SkeletonError(
            f"no skeleton near ({x:.1f}, {y:.1f}): the nearest skeleton point is {point.distance:.1f} px away "
            f"(at most {limit:.1f} px allowed)"
        )
    return point


def choose_side(skeleton: Skeleton, point: SkeletonPoint, tx: float, ty: float) -> Side:
    """The side of ``point`` whose fragment lies nearest to the target (tx, ty).

    The distance is to the fragment as a polyline (its chords), not to its sample points: a straight edge has
    only its two end samples, and a target beside the middle of a long straight limb must pick that limb.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton.
    point : SkeletonPoint
        The joint.
    tx, ty : float
        The target, in pixels (x = column, y = row).

    Returns
    -------
    Side
        The nearest side; ties go to the side listed first by ``skeleton.sides``.

    Raises
    ------
    SkeletonError
        When nothing leaves the point (an isolated node).
    DeformationError
        When the target is not a pair of finite numbers.
    """
    check_finite(tx, ty, what="side coordinates")
    return _nearest_side(skeleton, point, list(skeleton.sides(point)), tx, ty)


def _nearest_side(skeleton: Skeleton, point: SkeletonPoint, sides: list[Side], tx: float, ty: float) -> Side:
    """:func:`choose_side` among ``sides`` (``skeleton.sides(point)``), the target already checked."""
    if not sides:
        raise SkeletonError(f"nothing leaves the skeleton point ({point.x:.1f}, {point.y:.1f}): no side to turn")
    if len(sides) == 1:
        return sides[0]
    target = np.array([float(tx), float(ty)])
    best, best_d = sides[0], math.inf
    for side in sides:
        d = fragment_distance(skeleton, point, side, target)  # inf: a fragment without a chord
        if d < best_d - 1e-12:
            best, best_d = side, d
    return best


#: A cut whose rest keeps less than this arc of the joint circle (degrees) is a degenerate one (see
#: :func:`rest_arc_degrees`); :func:`resolve_joint` then looks at the other nodes within the snap radius.
MIN_REST_ARC = 45.0


def resolve_joint(skeleton: Skeleton, x: float, y: float, tx: float, ty: float, snap: float = 4.0) -> Joint:
    """The joint and side for a rotation at (x, y) towards (tx, ty).

    :func:`snap_joint` and :func:`choose_side`, except that a node whose cut would keep only a sliver of the
    rest (a spoke node inside an earlier joint disk, see :func:`rest_arc_degrees`) or whose circle has zero
    radius (a corner) gives way to the next node within ``snap`` px, or to the nearest point inside an
    edge. This is the project's degenerate-node rule (docs/method.md, "The rules in one place").

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton.
    x, y : float
        The click that names the joint, in pixels.
    tx, ty : float
        The target that names the side, in pixels.
    snap : float, default 4.0
        The snap radius of :func:`snap_joint`, also the radius searched for a better node.

    Returns
    -------
    Joint
        The joint and its side; when no candidate is better, the first one snapped.

    Raises
    ------
    SkeletonError
        When (x, y) is too far from the skeleton.
    DeformationError
        When a coordinate is not a finite number.
    """
    first = snap_joint(skeleton, x, y, snap=snap)
    side = choose_side(skeleton, first, tx, ty)
    if first.node is None or (
        first.r >= MIN_JOINT_RADIUS and rest_arc_degrees(skeleton, first, side) >= MIN_REST_ARC
    ):
        return Joint(first, side)
    nodes = np.asarray(skeleton.nodes, dtype=float)
    d = np.hypot(nodes[:, 0] - x, nodes[:, 1] - y)
    radius = np.asarray(skeleton.node_radius, dtype=float)
    by_distance = np.argsort(d)
    near = (d <= snap) & (radius >= MIN_JOINT_RADIUS)
    near[first.node] = False
    order = by_distance[near[by_distance]].tolist()
    # made one at a time, nearest first: most searches end at the first candidate
    candidates = itertools.chain((skeleton.node_point(k) for k in order), (skeleton.nearest_point(x, y, snap=0.0),))
    fallback = Joint(first, side)
    for point in candidates:
        if point.r < MIN_JOINT_RADIUS:
            continue
        sides = list(skeleton.sides(point))
        if sides and fallback.point.r >= MIN_JOINT_RADIUS and all(
            rest_arc_degrees(skeleton, point, t) < MIN_REST_ARC for t in sides
        ):
            continue  # whichever side the target picks, this cut keeps a sliver of the rest: no need to pick it
        s = _nearest_side(skeleton, point, sides, tx, ty)
        if rest_arc_degrees(skeleton, point, s) >= MIN_REST_ARC:
            return Joint(point, s)
        if fallback.point.r < MIN_JOINT_RADIUS:
            fallback = Joint(point, s)  # a real circle at least, even if it keeps little of the rest
    return fallback


__all__ = [
    "MIN_JOINT_RADIUS",
    "MIN_REST_ARC",
    "Joint",
    "check_angle",
    "check_finite",
    "choose_side",
    "corner_message",
    "loop_message",
    "resolve_joint",
    "snap_joint",
]
