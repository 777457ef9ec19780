"""Undo entries of the editor: rotations (through the document's own history) and document swaps."""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtGui import QUndoCommand

from medialedit.core.edit.document import EditDocument, Rotation

if TYPE_CHECKING:
    from medialedit.gui.window import MainWindow


def rotation_text(rotation: Rotation, joint: tuple[float, float] | None = None) -> str:
    """The undo entry of a rotation, e.g. ``Rotate 30 deg at (120, 88)``."""
    x, y = joint if joint is not None else (rotation.x, rotation.y)
    angle = f"{rotation.angle:.1f}".removesuffix(".0")
    return f"Rotate {angle} deg at ({x:.0f}, {y:.0f})"


class RotateCommand(QUndoCommand):
    """A rotation already applied to the document; undo and redo go through the document's own history."""

    def __init__(self, window: MainWindow, text: str) -> None:
        super().__init__(text)
        self.window = window
        self._applied = True

    def redo(self) -> None:  # noqa: D102
        if self._applied:  # pushed after the job applied it
            self._applied = False
            return
        self.window.model.redo()
        self.window.refresh_image()

    def undo(self) -> None:  # noqa: D102
        self.window.model.undo()
        self.window.refresh_image()


class DocumentCommand(QUndoCommand):
    """Replacing the whole document (a drawn polygon, a new binarization); undo brings the old one back."""

    def __init__(self, window: MainWindow, old: EditDocument | None, new: EditDocument, text: str) -> None:
        super().__init__(text)
        self.window, self.old, self.new = window, old, new
        self._applied = True

    def redo(self) -> None:  # noqa: D102
        if self._applied:
            self._applied = False
            return
        self.window.show_document(self.new)

    def undo(self) -> None:  # noqa: D102
        self.window.show_document(self.old)  # None: back to the blank sheet of a new drawing
