"""The canvas's mouse and keys for the chained edits: Alt+drag bends along a limb, Reach mode's clicks.

Rotate mode, a joint selected: Alt + press on the figure and drag bends the limb from the joint up to the
skeleton point nearest the press (Shift snaps the total angle to 15 degrees, Escape cancels, the release asks
for one undoable step). Reach mode: a click picks the first joint, a second click the second joint further
along; then the limb's end follows the mouse and a click (the release) applies; Escape starts again. Refusals
(a press far from the skeleton, an end not beyond the joint, a loop) are said in the status bar.

The canvas hands its events here first (:meth:`ChainInput.press`, ``move``, ``release``, ``key``); each returns
whether it took the event. Coordinates are image coordinates.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
from PySide6.QtCore import QObject, QPointF, Qt, Signal

from medialedit.core.errors import MedialEditError
from medialedit.gui.state import Mode

if TYPE_CHECKING:
    from medialedit.gui.canvas import Canvas

ALT = Qt.KeyboardModifier.AltModifier
SHIFT = Qt.KeyboardModifier.ShiftModifier


def message(err: BaseException) -> str:
    """One line for the user: the core's message, or the kind of an unexpected error."""
    if isinstance(err, MedialEditError):
        return " ".join(str(err).split()) or type(err).__name__
    return f"internal error {type(err).__name__}: {' '.join(str(err).split())}"


class ChainInput(QObject):
    """What the canvas's mouse does for a bend or a reach (see the module's description)."""

    requested = Signal(object)  # a core Bend or Reach to apply, at a release
    notice = Signal(str)  # a refusal or a remark, for the status bar

    def __init__(self, canvas: Canvas, drag_pixels: float) -> None:
        super().__init__(canvas)
        self.canvas = canvas
        self.model = canvas.model
        self.drag_pixels = float(drag_pixels)  # how far (screen pixels) the mouse moves before a bend starts
        #: The panel's number of links for a bend (None: automatic); the window connects it.
        self.links: Callable[[], int | None] = lambda: None
        self._press: tuple[tuple[float, float], QPointF] | None = None  # (image point, viewport point)
        self._bending = False
        self._last: tuple[float, float] | None = None

    @property
    def bending(self) -> bool:
        """An Alt+drag bend is in progress."""
        return self._bending

    def press(self, x: float, y: float, pos: QPointF, modifiers: Qt.KeyboardModifier) -> bool:
        """A left press at (x, y): taken in Reach mode, and with Alt in Rotate mode."""
        m = self.model
        if m.mode is Mode.REACH or (m.mode is Mode.ROTATE and modifiers & ALT):
            self._press = ((float(x), float(y)), QPointF(pos))
            self._bending = False
            return True
        return False

    def move(self, x: float, y: float, pos: QPointF, modifiers: Qt.KeyboardModifier) -> bool:
        """The mouse at (x, y): a bend follows it once it has moved far enough, a reach's end follows it."""
        m = self.model
        chain = m.chain
        if m.mode is Mode.REACH and chain.stage == "target":
            self._quietly(chain.reach_to, x, y)
            return True
        if self._press is None or m.mode is not Mode.ROTATE:
            return False
        if not self._bending:
            d = pos - self._press[1]
            if np.hypot(d.x(), d.y()) < self.drag_pixels:
                return True
            if not self._begin_bend(*self._press[0]):
                self._press = None
                return True
        self._last = (float(x), float(y))
        self._quietly(chain.bend_to, x, y, snap=bool(modifiers & SHIFT))
        return True

    def _begin_bend(self, x: float, y: float) -> bool:
        m = self.model
        try:
            m.chain.begin_bend(x, y, links=self.links())
        except Exception as err:  # noqa: BLE001 - a remark, never a crash
            self.notice.emit(f"Cannot bend: {message(err)}")
            return False
        self._bending = True
        m.picking.clear_hover()
        self.canvas.viewport().setCursor(Qt.CursorShape.ClosedHandCursor)
        return True

    def release(self, x: float, y: float, modifiers: Qt.KeyboardModifier) -> bool:
        """The left button up at (x, y): a bend or a reach applies; a click in Reach mode picks a joint."""
        m = self.model
        if self._press is None:
            return m.mode is Mode.REACH
        (px, py), self._press = self._press[0], None
        if self._bending:
            self._bending = False
            self._quietly(m.chain.bend_to, x, y, snap=bool(modifiers & SHIFT))
            self.canvas.viewport().unsetCursor()
            self._emit(m.chain.finish())
            return True
        if m.mode is not Mode.REACH:
            self.notice.emit("Alt+drag from the selected joint along the limb to bend it up to the press")
            return True
        if m.chain.stage == "target":
            self._quietly(m.chain.reach_to, x, y)
            self._emit(m.chain.finish())
            return True
        self._reach_click(px, py)
        return True

    def _reach_click(self, x: float, y: float) -> None:
        try:
            self.model.chain.reach_click(x, y, self.canvas.tolerance())
        except Exception as err:  # noqa: BLE001 - a remark, never a crash
            self.notice.emit(f"Cannot reach: {message(err)}")

    def _emit(self, op: object) -> None:
        if op is None:
            self.notice.emit("Nothing turned: the figure is as it was")
        else:
            self.requested.emit(op)

    def key(self, key: int, pressed: bool) -> bool:
        """Escape cancels a bend or a reach; Shift snaps (or frees) a bend at once."""
        m = self.model
        if key == Qt.Key.Key_Escape and pressed:
            busy = self._bending or self._press is not None or m.chain.preview is not None or m.chain.first
            if not busy:
                return False
            if self._bending:
                self.canvas.viewport().unsetCursor()
            self._press, self._bending = None, False
            m.chain.cancel()
            return True
        if key == Qt.Key.Key_Shift and self._bending and self._last is not None:
            self._quietly(m.chain.bend_to, *self._last, snap=pressed)
            return True
        return False

    @staticmethod
    def _quietly(fn, *args, **kwargs) -> None:
        try:
            fn(*args, **kwargs)
        except Exception:  # noqa: BLE001 - a frame the core cannot make: keep showing the last one
            pass


__all__ = ["ChainInput", "message"]
