"""The drag part of the view model: the live preview of a rotation while the mouse turns a fragment.

The cut comes from the core (the selection a press makes, :meth:`Picking.press_at`); the model only turns mouse
positions into angles (atan2) and snaps them to 15 degrees. Plain Python (no Qt). Angles are degrees,
counter-clockwise on screen (y grows down).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from medialedit.core.deform import Cut
from medialedit.core.edit import Rotation
from medialedit.core.errors import DeformationError
from medialedit.core.shape import Figure, wrap_angle

if TYPE_CHECKING:
    from medialedit.gui.model import ViewerModel

SNAP_DEGREES = 15.0


@dataclass(frozen=True)
class Preview:
    """A drag in progress.

    Parameters
    ----------
    cut : Cut
        The core's cut being turned.
    start : (float, float)
        Where the press was, in pixels.
    angle : float
        The current angle, degrees.
    figure : Figure
        The core's preview figure at ``angle`` (``cut.figure_at``).
    target : (float, float)
        The (tx, ty) of the rotation that releasing applies.
    click : (float, float)
        The (x, y) of that rotation: the selected click.
    released : bool
        The button is up: the preview stays until the document has applied it.
    snap : float
        The snap radius of that rotation (the selection's: 0 when it names a joint of the shown skeleton).
    """

    cut: Cut
    start: tuple[float, float]
    angle: float
    figure: Figure
    target: tuple[float, float]
    click: tuple[float, float]
    released: bool = False
    snap: float = 4.0


def mouse_angle(centre: tuple[float, float], point: tuple[float, float]) -> float:
    """The direction from ``centre`` to ``point`` in degrees, counter-clockwise on screen (y grows down)."""
    return math.degrees(math.atan2(-(point[1] - centre[1]), point[0] - centre[0]))


def snap_angle(angle: float, step: float = SNAP_DEGREES) -> float:
    """``angle`` rounded to a multiple of ``step`` degrees."""
    return float(step * round(angle / step))


class Dragging:
    """The preview of the drag in progress (``preview`` is None when there is none)."""

    def __init__(self, model: ViewerModel) -> None:
        self._model = model
        self.preview: Preview | None = None

    def begin(self, x: float, y: float) -> Preview:
        """Start turning, about the selected click, the fragment that a press at (x, y) turns.

        The selection becomes that press's joint and side. Raises :class:`MedialEditError` (no selection, a
        joint on a loop, a corner); nothing changes then.
        """
        self._model.doc.require()
        picking = self._model.picking
        press = picking.press_at(x, y)
        cut = press.cut
        if cut is None:
            raise DeformationError(press.cut_error or "this joint cannot bend")
        picking.take(press)
        start = (float(x), float(y))
        self._show(Preview(cut, start, 0.0, cut.figure_at(0.0), press.target, press.click, snap=press.snap))
        assert self.preview is not None
        return self.preview

    def to(self, x: float, y: float, *, snap: bool = False) -> float:
        """Follow the mouse at (x, y): the angle turned since the press, snapped to 15 degrees with ``snap``."""
        p = self.preview
        if p is None or p.released:
            return 0.0 if p is None else p.angle
        centre = (float(p.cut.centre[0]), float(p.cut.centre[1]))
        if math.hypot(x - centre[0], y - centre[1]) < 1e-9:
            return p.angle
        angle = wrap_angle(mouse_angle(centre, (x, y)) - mouse_angle(centre, p.start))
        if snap:
            angle = wrap_angle(snap_angle(angle))
        if angle != p.angle:
            self._show(dataclasses.replace(p, angle=angle, figure=p.cut.figure_at(angle)))
        return angle

    def finish(self) -> Rotation | None:
        """End the drag: the :class:`Rotation` to apply (None for no drag or a zero angle).

        The preview stays, marked ``released``, until a document is shown (the result, or the old one after a
        failure): no flash of the old pose."""
        p = self.preview
        if p is None or p.released:
            return None
        if p.angle == 0.0:
            self._show(None)
            return None
        self._show(dataclasses.replace(p, released=True))
        return Rotation(x=p.click[0], y=p.click[1], tx=p.target[0], ty=p.target[1], angle=p.angle, snap=p.snap)

    def cancel(self) -> None:
        """Escape during a drag: drop the preview, change nothing."""
        if self.preview is not None:
            self._show(None)

    def forget(self) -> None:
        """A new document: no drag."""
        self.preview = None
        self._model.events.preview_changed.emit()

    def _show(self, preview: Preview | None) -> None:
        self.preview = preview
        self._model.events.preview_changed.emit()


__all__ = ["SNAP_DEGREES", "Dragging", "Preview", "mouse_angle", "snap_angle"]
