"""The selection and hover part of the view model: which joint is selected, and what lies under the cursor.

Every question goes to the core's :func:`~medialedit.core.deform.pick` (one policy for the hover, the click, the
side and the drag, and the same one the document applies). A mouse move makes exactly one core call,
:func:`~medialedit.core.deform.hover`, which answers at once what a click there would pick, what a press there
would turn (with a joint selected) and the inscribed radius under the cursor.

Plain Python (no Qt). Coordinates are image coordinates (x = column, y = row, pixel centres at integers).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TYPE_CHECKING

from medialedit.core.deform import Cut, Selection, hover, pick
from medialedit.core.edit import Rotation
from medialedit.core.errors import DeformationError, MedialEditError
from medialedit.core.medial import SkeletonPoint
from medialedit.core.shape import figure_covers, rotate_points
from medialedit.gui.state import Mode

if TYPE_CHECKING:
    from medialedit.gui.model import ViewerModel

NO_SELECTION = "no joint selected: click near the skeleton first"


@dataclass(frozen=True)
class Hover:
    """What lies under the cursor at (x, y).

    Parameters
    ----------
    x, y : float
        The cursor, in pixels.
    joint : Selection or None
        The joint a click there would select (None when far from the skeleton); its ``refusal`` says whether it
        can bend.
    press : Selection or None
        With a joint selected: the selection a press there would make (its cut is the part that would turn).
    radius : float or None
        The radius of the inscribed circle nearest to the cursor, when the cursor is on the figure.
    """

    x: float
    y: float
    joint: Selection | None
    press: Selection | None
    radius: float | None

    @property
    def joint_point(self) -> SkeletonPoint | None:
        """The point of the joint a click there would select."""
        return None if self.joint is None else self.joint.point

    @property
    def refusal(self) -> str:
        """Why what the cursor points at cannot bend ('' when it can, or when nothing is there): the joint a
        click would pick, else the side a press would turn."""
        if self.joint is not None:
            return self.joint.refusal
        return "" if self.press is None else self.press.refusal

    @property
    def cut(self) -> Cut | None:
        """The fragment a drag from here would turn (None without a selection, or when the joint is refused)."""
        return None if self.press is None else self.press.cut


class Picking:
    """The selected joint (a core :class:`~medialedit.core.deform.Selection`) and the hover state."""

    def __init__(self, model: ViewerModel) -> None:
        self._model = model
        self.selection: Selection | None = None
        self.hover: Hover | None = None
        #: Where the last click in rotate mode was (the object a binarization may keep), in pixels.
        self.last_click: tuple[float, float] | None = None

    # ------------------------------------------------------------------ selection
    def select(self, x: float, y: float) -> Selection:
        """Select the joint a click at (x, y) picks (the core's :func:`pick`, with the sides pruning shows).

        Raises :class:`~medialedit.core.errors.SkeletonError` when (x, y) is far from the skeleton.
        """
        document = self._model.doc.require()
        self._set(pick(document.skeleton, (x, y), shown=self._model.view.shown()))
        assert self.selection is not None
        return self.selection

    def click_at(self, x: float, y: float, tolerance: float) -> Selection | None:
        """A click in rotate mode: pick the joint near (x, y) (within ``tolerance`` pixels of the skeleton, or
        anywhere on the figure when nothing is selected), or the side of the selected joint that a press at
        (x, y) turns, or clear the selection when nothing is there."""
        m = self._model
        document = m.doc.document
        if document is None or m.doc.busy:
            return self.selection
        self.last_click = (float(x), float(y))
        inside = bool(figure_covers(document.figure, x, y))
        if document.skeleton.nearest_point(x, y).distance <= tolerance or (inside and self.selection is None):
            self.select(x, y)
        elif self.selection is not None and inside:
            self._set(self.selection.towards(x, y))
        else:
            self.clear()
        return self.selection

    def set_side(self, index: int) -> None:
        """Make side ``index`` of the selected joint the one to turn (should the core resolve that side at
        another point, the selection moves there)."""
        if self.selection is not None:
            self._set(self.selection.with_side(index))

    def clear(self) -> None:
        """Select nothing."""
        if self.selection is not None:
            self.selection = None
            self._model.events.selection_changed.emit()

    def rotation(self, angle: float) -> Rotation:
        """The :class:`Rotation` of the selected joint and side by ``angle`` degrees (at the click, towards
        the side's target: the core resolves it to the joint shown)."""
        sel = self.selection
        if sel is None:
            raise DeformationError(NO_SELECTION)
        return Rotation(
            x=sel.click[0], y=sel.click[1], tx=sel.target[0], ty=sel.target[1], angle=float(angle), snap=sel.snap
        )

    def press_at(self, x: float, y: float) -> Selection:
        """The selection a press at (x, y) makes (the hover's when it was there: no second question)."""
        if self.selection is None:
            raise DeformationError(NO_SELECTION)
        sel, hover = self.selection, self.hover
        press = None if hover is None else hover.press
        if press is not None and (hover.x, hover.y) == (x, y) and _same_question(press, sel):
            return press
        return sel.towards(x, y)

    def take(self, selection: Selection) -> None:
        """Make ``selection`` (from :meth:`press_at`) the selected one, if it names another joint or side."""
        self._set(selection)

    def reshown(self) -> None:
        """The sides shown changed (pruning): the selection keeps its joint and asks with the new ones."""
        if self.selection is not None:
            self.selection = dataclasses.replace(self.selection, shown=self._model.view.shown())

    def keep_after(self, selection: Selection, rotation: Rotation | float) -> None:
        """After ``rotation`` (or a turn by that many degrees at the joint, e.g. a bend's first) was applied with
        ``selection`` made on the previous skeleton: select the same joint (its centre does not move) and side
        (its target turned with it) on the document shown, if the core finds it there; otherwise nothing stays
        selected."""
        document = self._model.doc.document
        if document is None:
            return
        centre = selection.centre
        angle = float(rotation) if isinstance(rotation, int | float) else rotation.angle
        target = rotate_points([selection.target], centre, angle)[0]
        try:
            sel = pick(document.skeleton, centre, target=(float(target[0]), float(target[1])),
                       shown=self._model.view.shown())
        except MedialEditError:
            return
        self._set(sel)

    def _set(self, selection: Selection) -> None:
        if not selection.same_joint(self.selection):
            self.selection = selection
            self._model.events.selection_changed.emit()

    # ---------------------------------------------------------------------- hover
    def hover_at(self, x: float, y: float, tolerance: float) -> Hover | None:
        """Update the hover state for the cursor at (x, y) with one core call (:func:`hover`); ``tolerance`` is
        how near (pixels) the skeleton must be for a click to pick a joint there (anywhere on the figure while
        nothing is selected)."""
        m = self._model
        document = m.doc.document
        if document is None or m.doc.busy or m.mode is Mode.DRAW or m.drag.preview is not None or m.chain.preview:
            return self.hover
        seen = hover(document.skeleton, document.figure, (x, y), tolerance=tolerance, selection=self.selection,
                     shown=m.view.shown())
        self.hover = Hover(float(x), float(y), seen.joint, seen.press, seen.radius)
        m.events.hover_changed.emit()
        return self.hover

    def clear_hover(self) -> None:
        """The cursor left the canvas (or the skeleton is about to change)."""
        if self.hover is not None:
            self.hover = None
            self._model.events.hover_changed.emit()

    def forget(self) -> None:
        """A new document: nothing selected, nothing under the cursor."""
        self.selection = None
        self.hover = None
        self._model.events.selection_changed.emit()
        self._model.events.hover_changed.emit()

    def cuts(self) -> list[Cut]:
        """The distinct cuts this part keeps alive (its selections' shared cut caches)."""
        found: dict[int, Cut] = {}
        for sel in (self.selection, None if self.hover is None else self.hover.press):
            if sel is not None:
                for c in sel.cut_cache.values():
                    if isinstance(c, Cut):
                        found[id(c)] = c
        return list(found.values())


def _same_question(press: Selection, selection: Selection) -> bool:
    """Whether ``press`` was asked of ``selection`` as it is now (same skeleton, click and shown sides)."""
    return press.skeleton is selection.skeleton and press.click == selection.click and press.shown is selection.shown


__all__ = ["NO_SELECTION", "Hover", "Picking"]
