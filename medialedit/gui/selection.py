"""The selected joint of the editor, made by the core's :func:`~medialedit.core.deform.resolve_joint`.

A rotation is applied (and previewed) at ``resolve_joint(skeleton, click, target)``; near a disk laid back by an
earlier rotation that is not always the point that ``snap_joint`` names (a spoke vertex gives way to the next
one). So the editor shows the joint of a selection through ``resolve_joint`` too, and keeps with it the
(tx, ty) it will hand the core for each side: what is drawn is what will turn.

Coordinates are image coordinates (x = column, y = row, pixel centres at integers).
"""

from __future__ import annotations

from dataclasses import dataclass

from medialedit.core.deform import Joint, resolve_joint
from medialedit.core.errors import DeformationError
from medialedit.core.medial.skeleton import Side, Skeleton, SkeletonPoint


@dataclass(frozen=True)
class Selection:
    """The selected joint: where the user clicked (image coordinates), the joint the core resolves it to, that
    point's sides, which of them is the one to turn, and for each side the (tx, ty) to give the core.

    Invariant: ``resolve_joint(skeleton, *click, *target)`` is (``joint_point``, ``side``).
    """

    click: tuple[float, float]
    joint_point: SkeletonPoint
    sides: tuple[Side, ...]
    side_index: int
    targets: tuple[tuple[float, float], ...] = ()

    @property
    def side(self) -> Side:
        return self.sides[self.side_index]

    @property
    def target(self) -> tuple[float, float] | None:
        """The (tx, ty) of the side to turn (``None`` for a selection made without targets)."""
        return self.targets[self.side_index] if self.targets else None


def same_point(a: SkeletonPoint, b: SkeletonPoint) -> bool:
    """The same skeleton point (same vertex, or the same place inside the same edge)."""
    return a.node == b.node and a.edge == b.edge and a.x == b.x and a.y == b.y


def same_side(a: Side, b: Side) -> bool:
    """The same direction along the same edge (a loop edge has two)."""
    return a.edge == b.edge and a.towards == b.towards and bool(a.forward) == bool(b.forward)


def side_index(sides: tuple[Side, ...], side: Side) -> int:
    """The index of ``side`` among ``sides`` (0 when it is not there)."""
    for i, s in enumerate(sides):
        if same_side(s, side):
            return i
    for i, s in enumerate(sides):  # a side of another point on the same edge, heading the same way
        if s.edge == side.edge and s.towards == side.towards:
            return i
    return 0


def far_node(skeleton: Skeleton, side: Side) -> tuple[float, float]:
    """The node that ``side`` leads to (image coordinates): a point of that side's fragment."""
    x, y = skeleton.nodes[int(side.towards)]
    return float(x), float(y)


def selection_towards(
    skeleton: Skeleton, click: tuple[float, float], target: tuple[float, float]
) -> Selection:
    """The selection that a rotation at ``click`` towards ``target`` turns: the core's resolved joint and side,
    with ``target`` kept for that side and the far node of each other side as theirs.

    Raises :class:`~medialedit.core.errors.SkeletonError` when ``click`` is far from the skeleton and
    :class:`DeformationError` when nothing leaves the joint.
    """
    joint: Joint = resolve_joint(skeleton, float(click[0]), float(click[1]), float(target[0]), float(target[1]))
    sides = tuple(skeleton.sides(joint.point))
    if not sides:
        raise DeformationError("nothing to turn at this point of the skeleton")
    index = side_index(sides, joint.side)
    targets = [far_node(skeleton, s) for s in sides]
    targets[index] = (float(target[0]), float(target[1]))
    return Selection((float(click[0]), float(click[1])), joint.point, sides, index, tuple(targets))


__all__ = ["Selection", "far_node", "same_point", "same_side", "selection_towards", "side_index"]
