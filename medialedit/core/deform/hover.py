"""The cursor over the figure: everything the editor shows for it, from one call of :func:`hover`.

The joint a click would pick, the part a press would turn, the inscribed radius there; the same policy as
:func:`~medialedit.core.deform.pick.pick` (this module only asks it the questions a mouse move raises).
Coordinates are image coordinates (x = column, y = row, pixel centres at integers).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from medialedit.core.deform.joint import check_finite
from medialedit.core.deform.pick import Selection, pick
from medialedit.core.errors import MedialEditError
from medialedit.core.medial import Skeleton
from medialedit.core.shape import Figure, figure_covers


@dataclass(frozen=True, eq=False)
class Hovered:
    """What the editor shows for the cursor at a point: :func:`hover`'s answer.

    Parameters
    ----------
    point : (float, float)
        The cursor, in pixels.
    joint : Selection or None
        The joint a click there would select (None: nothing to pick there). Its :attr:`Selection.refusal`
        says whether it can bend.
    press : Selection or None
        With a joint selected: the selection a press there would make (its cut is the part that would turn).
    radius : float or None
        The radius of the inscribed circle nearest to the cursor, when the cursor is on the figure.
    near : bool
        The cursor is within the tolerance of the skeleton (a click there picks a joint).
    inside : bool
        The cursor is on the figure.
    """

    point: tuple[float, float]
    joint: Selection | None
    press: Selection | None
    radius: float | None
    near: bool
    inside: bool


def hover(
    skeleton: Skeleton,
    figure: Figure,
    point: Sequence[float],
    *,
    tolerance: float,
    selection: Selection | None = None,
    shown: np.ndarray | None = None,
) -> Hovered:
    """Everything the editor shows for the cursor at ``point``, in one call.

    Without a selection: the joint a click would pick, when the cursor is near the skeleton or on the figure.
    With one: the side a press would turn (``selection.towards(point)``), and, near the skeleton, the joint a
    click there would select instead. Refusals (a loop, a corner, a point far from the skeleton) give None or a
    selection whose :attr:`Selection.refusal` says why; nothing here raises for a finite point. The refusals and
    the press's cut are computed here (they are cached on the selections), so drawing them asks nothing more.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton of the figure.
    figure : Figure
        The figure.
    point : (x, y)
        The cursor, in pixels.
    tolerance : float
        How near (pixels) the skeleton must be for a click to pick a joint there.
    selection : Selection, optional
        The selected joint (made on ``skeleton``).
    shown : (E,) bool array, optional
        The edges the user sees; None means all.

    Returns
    -------
    Hovered
        The joint under the cursor, the press there, the radius and where the cursor is.

    Raises
    ------
    DeformationError
        When a coordinate is not a finite number.
    """
    check_finite(*point, what="cursor coordinates")
    x, y = float(point[0]), float(point[1])
    nearest = skeleton.nearest_point(x, y)
    inside = bool(figure_covers(figure, x, y))
    near = bool(nearest.distance <= tolerance)
    joint = press = None
    if selection is None:
        if near or inside:
            joint = _or_none(lambda: pick(skeleton, (x, y), shown=shown))
    else:
        press = _or_none(lambda: selection.towards(x, y))
        if near:
            joint = _or_none(lambda: pick(skeleton, (x, y), shown=shown))
    # what the editor draws is worked out here, within the one call: the joint's refusal, the press's cut
    if joint is not None:
        _ = joint.refusal
    if press is not None:
        _ = press.refusal, press.cut
    return Hovered((x, y), joint, press, float(nearest.r) if inside else None, near, inside)


def _or_none(make: Callable[[], Selection]) -> Selection | None:
    try:
        return make()
    except MedialEditError:
        return None


__all__ = ["Hovered", "hover"]
