"""Picking a joint: what a click on the figure selects, which side a press would turn, and what would move.

This is the one policy behind the editor's hover, click, side choice and drag, and behind what the document
applies: a :class:`Selection` made by :func:`pick` at a click towards a target names exactly the joint and
side that :func:`~medialedit.core.deform.joint.resolve_joint` gives for that click and target, so what the
editor shows is what a :class:`~medialedit.core.edit.Rotation` at (click, target) turns.

Picking prefers the skeleton the user sees: given the shown (pruned) edges, a click that would pick a point of a
hidden branch takes the nearest point of the shown skeleton instead, and the selection's click becomes that
point's own coordinates with a snap radius of 0 (:attr:`Selection.snap`), so the rotation names that very
point. :func:`~medialedit.core.deform.hover.hover` answers, in one call, all the editor shows under the
cursor.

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
from medialedit.core.deform.shown import nearest_shown, point_is_shown, side_is_shown
from medialedit.core.errors import DeformationError, MedialEditError
from medialedit.core.medial import Side, Skeleton, SkeletonPoint
from medialedit.core.shape import Figure, figure_covers

#: Cuts kept per click (one per resolved joint and side; a click's joints have a few sides each).
MAX_SHARED_CUTS = 32
#: The snap radius (px) of a user's click (as :func:`~medialedit.core.deform.joint.resolve_joint`'s default).
DEFAULT_SNAP = 4.0


@dataclass(frozen=True, eq=False)
class Selection:
    """A picked joint: the joint and side a click resolves to, the joint's sides, and what would move.

    It also holds a target for each side and tells whether (and what) the joint can bend. Made by
    :func:`pick`; the fields are not meant to be set by hand.

    Invariant: ``resolve_joint(skeleton, *click, *target, snap=snap)`` gives (``point``, ``side``), so a
    rotation at ``click`` towards ``target`` with that snap radius turns what this selection shows.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton the selection was made on.
    click : (float, float)
        The click that names the joint, in pixels: where the user clicked, or the joint's own point when the
        click was moved onto the shown skeleton (then ``snap`` is 0).
    joint : Joint
        The resolved joint point and the side that turns.
    sides : tuple of Side
        Every side of the joint point, in ``skeleton.sides`` order.
    side_index : int
        The index of ``joint.side`` in ``sides``.
    targets : tuple of (float, float)
        For each side, a target that the core maps back to that side at ``click``.
    shown : (E,) bool array or None, default None
        The edges the user sees (pruning), or None for all of them.
    snap : float, default DEFAULT_SNAP
        The snap radius that names the joint at ``click`` (what a rotation's ``snap`` should be).
    cut_cache : dict, optional
        Cuts (or refusal messages) by :class:`Joint`, shared by the selections made from one click.
    """

    skeleton: Skeleton
    click: tuple[float, float]
    joint: Joint
    sides: tuple[Side, ...]
    side_index: int
    targets: tuple[tuple[float, float], ...]
    shown: np.ndarray | None = field(default=None, repr=False)
    snap: float = DEFAULT_SNAP
    #: Cuts (or refusals) by joint, shared by the selections made from one click (``towards``, ``with_side``).
    cut_cache: dict[Joint, Cut | str] = field(default_factory=dict, repr=False)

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
        known = self.cut_cache.get(self.joint)
        if known is not None:
            return known
        if self.refusal:
            made: Cut | str = self.refusal
        else:
            try:
                made = cut_fragment(self.skeleton, self.joint)
            except MedialEditError as err:
                made = str(err)
        if len(self.cut_cache) >= MAX_SHARED_CUTS:
            self.cut_cache.clear()
        self.cut_cache[self.joint] = made
        return made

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
    def moving(self) -> Figure | None:
        """The outline of the part that would move (a figure), or None when the joint cannot bend."""
        cut = self.cut
        return None if cut is None else cut.moving

    def same_joint(self, other: Selection | None) -> bool:
        """Whether ``other`` names the same joint point and the same side (on the same skeleton).

        Parameters
        ----------
        other : Selection or None
            Another selection.

        Returns
        -------
        bool
            False for None or a selection on another skeleton object.
        """
        return (
            other is not None
            and other.skeleton is self.skeleton
            and other.joint.point == self.joint.point
            and other.joint.side == self.joint.side
        )

    def towards(self, x: float, y: float) -> Selection:
        """The selection that pressing at (x, y) makes: the same click, the side whose part holds the press.

        Parameters
        ----------
        x, y : float
            The press, in pixels.

        Returns
        -------
        Selection
            As :func:`pick` with ``target=(x, y)``; this selection's cut is reused when nothing changes.

        Raises
        ------
        DeformationError
            When a coordinate is not a finite number.
        """
        return pick(self.skeleton, self.click, target=(x, y), shown=self.shown, previous=self, snap=self.snap)

    def with_side(self, index: int) -> Selection:
        """The selection with side ``index`` of :attr:`sides` to turn (the core may move the joint with it).

        Parameters
        ----------
        index : int
            An index into :attr:`sides`.

        Returns
        -------
        Selection
            This selection itself when ``index`` is out of range or already chosen.
        """
        if not 0 <= index < len(self.sides) or index == self.side_index:
            return self
        return _towards(self.skeleton, self.click, self.targets[index], self.shown, self.snap, previous=self)


def pick(
    skeleton: Skeleton,
    point: Sequence[float],
    *,
    target: Sequence[float] | None = None,
    shown: np.ndarray | None = None,
    previous: Selection | None = None,
    snap: float | None = None,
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
        The skeleton edges the user sees (from :func:`~medialedit.core.medial.prune`); None means all. A click
        that would pick a point of a hidden branch picks the nearest point of the shown skeleton instead (when
        the click lies within that point's radius plus :data:`DEFAULT_SNAP`).
    previous : Selection, optional
        A selection made on the same skeleton; its cut is reused when the joint and side come out the same.
    snap : float, optional
        The snap radius naming the joint at ``point`` as it is (a selection's own click, see
        :attr:`Selection.snap`); None: ``point`` is a user's click, moved onto the shown skeleton when needed.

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
    goal = None
    if target is not None:
        check_finite(*target, what="side coordinates")
        goal = (float(target[0]), float(target[1]))
    sel = _pick_at(skeleton, click, DEFAULT_SNAP if snap is None else float(snap), goal, shown, previous)
    if snap is None and shown is not None and not point_is_shown(skeleton, sel.point, shown):
        moved = nearest_shown(skeleton, click, shown, DEFAULT_SNAP)
        if moved is not None:
            sel = _pick_at(skeleton, (moved.x, moved.y), 0.0, goal, shown, previous)
    return sel


def _pick_at(
    skeleton: Skeleton, click: tuple[float, float], snap: float, target: tuple[float, float] | None,
    shown: np.ndarray | None, previous: Selection | None,
) -> Selection:
    """:func:`pick` for a click named with the snap radius ``snap``."""
    if target is not None:
        return _pick_towards(skeleton, click, target, shown, previous, snap)
    first = snap_joint(skeleton, *click, snap=snap)
    sides = tuple(skeleton.sides(first))
    if not sides:
        raise DeformationError("nothing to turn at this point of the skeleton")
    far = _far_node(skeleton, sides[_smallest(skeleton, first, sides, shown)])
    sel = _towards(skeleton, click, far, shown, snap, previous)
    best = _smallest(skeleton, sel.point, sel.sides, shown)
    if best != sel.side_index:
        # the resolved joint is another point: offer its smallest side if the core keeps that joint for it
        other = _towards(skeleton, click, sel.targets[best], shown, snap, previous)
        if other.point == sel.point and other.side_index == best:
            sel = other
    return sel


def _pick_towards(
    skeleton: Skeleton, click: tuple[float, float], target: tuple[float, float], shown: np.ndarray | None,
    previous: Selection | None, snap: float = DEFAULT_SNAP,
) -> Selection:
    sel = _towards(skeleton, click, target, shown, snap, previous)
    visible = [i for i, s in enumerate(sel.sides) if side_is_shown(s, shown)]
    if side_is_shown(sel.side, shown) or not visible:
        return sel
    # the nearest side is a hidden spur: the shown side whose moving part holds the target turns instead
    for i in visible:
        other = _towards(skeleton, click, sel.targets[i], shown, snap, previous)
        moving = other.moving
        if moving is not None and figure_covers(moving, *target):
            return other
    if previous is not None and previous.skeleton is skeleton and previous.click == click:
        return previous
    return _towards(skeleton, click, sel.targets[visible[0]], shown, snap, previous)


def _towards(
    skeleton: Skeleton, click: tuple[float, float], target: tuple[float, float], shown: np.ndarray | None,
    snap: float = DEFAULT_SNAP, previous: Selection | None = None,
) -> Selection:
    """The selection for a rotation at ``click`` (snap radius ``snap``) towards ``target``: the core's resolved
    joint and side, with ``target`` kept for that side and the far node of every other side as theirs."""
    joint = resolve_joint(skeleton, click[0], click[1], target[0], target[1], snap=snap)
    sides = tuple(skeleton.sides(joint.point))
    if not sides:
        raise DeformationError("nothing to turn at this point of the skeleton")
    index = next((i for i, s in enumerate(sides) if s == joint.side), 0)
    targets = [_far_node(skeleton, s) for s in sides]
    targets[index] = target
    # the cut depends on the joint only: selections made from the same click share the cuts made so far
    family = previous is not None and previous.skeleton is skeleton and previous.click == click
    cache = previous.cut_cache if family and previous is not None else {}
    return Selection(skeleton, click, joint, sides, index, tuple(targets), shown, snap, cache)


def _far_node(skeleton: Skeleton, side: Side) -> tuple[float, float]:
    """The node that ``side`` leads to: a point of that side's fragment."""
    x, y = skeleton.nodes[int(side.towards)]
    return float(x), float(y)


def _smallest(skeleton: Skeleton, point: SkeletonPoint, sides: tuple[Side, ...], shown: np.ndarray | None) -> int:
    """The index of the side leading to the fewest skeleton edges among the shown sides."""
    sizes = [len(skeleton.walk(point, s).edges) + (0 if side_is_shown(s, shown) else 10**9) for s in sides]
    return int(np.argmin(sizes))


__all__ = ["DEFAULT_SNAP", "Selection", "pick",]
