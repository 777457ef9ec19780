"""Picking a joint: what a click on the figure selects, which side a press would turn, and what would move.

This is the one policy behind the editor's hover, click, side choice and drag, and behind what the document
applies: a :class:`Selection` made by :func:`pick` at a click towards a target names exactly the joint and
side that :func:`~medialedit.core.deform.joint.resolve_joint` gives for that click and target, so what the
editor shows is what a :class:`~medialedit.core.edit.Rotation` at (click, target) turns.

Coordinates are image coordinates (x = column, y = row, pixel centres at integers).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from medialedit.core.deform.cut import Cut, cut_fragment
from medialedit.core.deform.joint import (
    MIN_JOINT_RADIUS,
    Joint,
    check_finite,
    corner_message,
    loop_message,
    resolve_joint,
    snap_joint,
)
from medialedit.core.errors import DeformationError, MedialEditError
from medialedit.core.medial.skeleton import Side, Skeleton, SkeletonPoint
from medialedit.core.shape.figure import figure_covers


@dataclass(frozen=True, eq=False)
class Selection:
    """A picked joint: the click, the joint and side the core resolves it to, all the joint's sides, a target
    for each side, and whether (and what) it can bend.

    Invariant: ``resolve_joint(skeleton, *click, *target)`` gives (``point``, ``side``), so a rotation at
    ``click`` towards ``target`` turns what this selection shows.

    Attributes
    ----------
    skeleton : Skeleton
        The full skeleton the selection was made on.
    click : (float, float)
        Where the user clicked, in pixels.
    joint : Joint
        The resolved joint point and the side that turns.
    sides : tuple of Side
        Every side of the joint point, in ``skeleton.sides`` order.
    side_index : int
        The index of ``joint.side`` in ``sides``.
    targets : tuple of (float, float)
        For each side, a target that the core maps back to that side at ``click``.
    shown : (E,) bool array or None
        The edges the user sees (pruning), or None for all of them.
    """

    skeleton: Skeleton
    click: tuple[float, float]
    joint: Joint
    sides: tuple[Side, ...]
    side_index: int
    targets: tuple[tuple[float, float], ...]
    shown: np.ndarray | None = field(default=None, repr=False)

    @property
    def point(self) -> SkeletonPoint:
        """The joint's point of the skeleton (the centre of the circle)."""
        return self.joint.point

    @property
    def side(self) -> Side:
        """The side that turns."""
        return self.joint.side

    @property
    def target(self) -> tuple[float, float]:
        """The target that names :attr:`side` (what a rotation's (tx, ty) should be)."""
        return self.targets[self.side_index]

    @property
    def centre(self) -> tuple[float, float]:
        """The centre of the joint's inscribed circle, in pixels."""
        return float(self.joint.point.x), float(self.joint.point.y)

    @property
    def radius(self) -> float:
        """The radius of the joint's inscribed circle, in pixels."""
        return float(self.joint.point.r)

    @cached_property
    def refusal(self) -> str:
        """Why the joint cannot bend (it lies on a loop around a hole, its circle is a corner's), or ''."""
        p = self.joint.point
        if self.skeleton.walk(p, self.joint.side).returned:
            return loop_message(p.x, p.y)
        if p.r < MIN_JOINT_RADIUS:
            return corner_message(p.x, p.y, p.r)
        return ""

    @property
    def bendable(self) -> bool:
        """Whether a rotation at this joint and side can be made at all (no cut is computed to tell)."""
        return not self.refusal

    @cached_property
    def _cut_or_error(self) -> Cut | str:
        if self.refusal:
            return self.refusal
        try:
            return cut_fragment(self.skeleton, self.joint)
        except MedialEditError as err:
            return str(err)

    @property
    def cut(self) -> Cut | None:
        """The core's cut for this joint and side (computed once, on first use), or None when refused."""
        c = self._cut_or_error
        return c if isinstance(c, Cut) else None

    @property
    def cut_error(self) -> str:
        """Why the cut was refused ('' when it was made); computes the cut."""
        c = self._cut_or_error
        return "" if isinstance(c, Cut) else c

    @property
    def moving(self):
        """The outline of the part that would move (a figure), or None when the joint cannot bend."""
        cut = self.cut
        return None if cut is None else cut.moving

    def same_joint(self, other: Selection | None) -> bool:
        """Whether ``other`` names the same joint point and the same side (on the same skeleton)."""
        return (
            other is not None
            and other.skeleton is self.skeleton
            and other.joint.point == self.joint.point
            and other.joint.side == self.joint.side
        )

    def towards(self, x: float, y: float) -> Selection:
        """The selection that pressing at (x, y) makes: the same click, the side whose part holds the press.

        See :func:`pick` with ``target``.
        """
        return pick(self.skeleton, self.click, target=(x, y), shown=self.shown, previous=self)

    def with_side(self, index: int) -> Selection:
        """The selection with side ``index`` of :attr:`sides` to turn (the core may move the joint with it)."""
        if not 0 <= index < len(self.sides) or index == self.side_index:
            return self
        return _towards(self.skeleton, self.click, self.targets[index], self.shown, previous=self)


def pick(
    skeleton: Skeleton,
    point: Sequence[float],
    *,
    target: Sequence[float] | None = None,
    shown: np.ndarray | None = None,
    previous: Selection | None = None,
) -> Selection:
    """What a click at ``point`` picks on the skeleton, and which side a press at ``target`` turns.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton of the figure.
    point : (x, y)
        The click, in pixels.
    target : (x, y), optional
        A press or target point. The side turned is the one whose fragment (as a polyline) lies nearest to it;
        when that side is hidden by pruning, the shown side whose moving part holds the target is taken
        instead. Without a target the side first offered is the one leading to the smallest fragment among the
        shown sides (usually the limb's tip).
    shown : (E,) bool array, optional
        The skeleton edges the user sees (from :func:`~medialedit.core.medial.prune`); None means all.
    previous : Selection, optional
        A selection made on the same skeleton; its cut is reused when the joint and side come out the same.

    Returns
    -------
    Selection
        The joint, its sides and targets, whether it can bend and (lazily) the cut.

    Raises
    ------
    SkeletonError
        When ``point`` is too far from the skeleton (farther than the nearest point's radius plus 4 px).
    DeformationError
        When a coordinate is not a finite number, or nothing leaves the joint.
    """
    check_finite(*point, what="joint coordinates")
    click = (float(point[0]), float(point[1]))
    if shown is not None and len(shown) != len(skeleton.edge_nodes):
        shown = None
    if target is not None:
        check_finite(*target, what="side coordinates")
        return _pick_towards(skeleton, click, (float(target[0]), float(target[1])), shown, previous)
    first = snap_joint(skeleton, *click)
    sides = tuple(skeleton.sides(first))
    if not sides:
        raise DeformationError("nothing to turn at this point of the skeleton")
    sel = _towards(skeleton, click, _far_node(skeleton, sides[_smallest(skeleton, first, sides, shown)]), shown,
                   previous)
    best = _smallest(skeleton, sel.point, sel.sides, shown)
    if best != sel.side_index:
        # the resolved joint is another point: offer its smallest side if the core keeps that joint for it
        other = _towards(skeleton, click, sel.targets[best], shown, previous)
        if other.point == sel.point and other.side_index == best:
            sel = other
    return sel


def _pick_towards(
    skeleton: Skeleton, click: tuple[float, float], target: tuple[float, float], shown: np.ndarray | None,
    previous: Selection | None,
) -> Selection:
    sel = _towards(skeleton, click, target, shown, previous)
    visible = [i for i, s in enumerate(sel.sides) if _is_shown(s, shown)]
    if _is_shown(sel.side, shown) or not visible:
        return sel
    # the nearest side is a hidden spur: the shown side whose moving part holds the target turns instead
    for i in visible:
        other = _towards(skeleton, click, sel.targets[i], shown, previous)
        moving = other.moving
        if moving is not None and figure_covers(moving, *target):
            return other
    if previous is not None and previous.skeleton is skeleton and previous.click == click:
        return previous
    return _towards(skeleton, click, sel.targets[visible[0]], shown, previous)


def _towards(
    skeleton: Skeleton, click: tuple[float, float], target: tuple[float, float], shown: np.ndarray | None,
    previous: Selection | None = None,
) -> Selection:
    """The selection for a rotation at ``click`` towards ``target``: the core's resolved joint and side, with
    ``target`` kept for that side and the far node of every other side as theirs."""
    joint = resolve_joint(skeleton, click[0], click[1], target[0], target[1])
    sides = tuple(skeleton.sides(joint.point))
    if not sides:
        raise DeformationError("nothing to turn at this point of the skeleton")
    index = next((i for i, s in enumerate(sides) if s == joint.side), 0)
    targets = [_far_node(skeleton, s) for s in sides]
    targets[index] = target
    sel = Selection(skeleton, click, joint, sides, index, tuple(targets), shown)
    if previous is not None and sel.same_joint(previous) and "_cut_or_error" in previous.__dict__:
        sel.__dict__["_cut_or_error"] = previous.__dict__["_cut_or_error"]  # the cut depends on nothing else
    return sel


def _far_node(skeleton: Skeleton, side: Side) -> tuple[float, float]:
    """The node that ``side`` leads to: a point of that side's fragment."""
    x, y = skeleton.nodes[int(side.towards)]
    return float(x), float(y)


def _is_shown(side: Side, shown: np.ndarray | None) -> bool:
    return shown is None or bool(shown[int(side.edge)])


def _smallest(skeleton: Skeleton, point: SkeletonPoint, sides: tuple[Side, ...], shown: np.ndarray | None) -> int:
    """The index of the side leading to the fewest skeleton edges among the shown sides."""
    sizes = [len(skeleton.walk(point, s).edges) + (0 if _is_shown(s, shown) else 10**9) for s in sides]
    return int(np.argmin(sizes))


__all__ = ["Selection", "pick"]
