"""Undo entries of the editor. Each swaps the document the model shows: the one before the edit and the one
after (documents are never changed once shown, so both stay valid). The views follow the model's change events;
a document is shown with its picture when :class:`~medialedit.gui.pictures.Pictures` keeps one (the edit
controller renders it before undoing or redoing), else :class:`~medialedit.gui.edit_control.Renderer` draws it."""

from __future__ import annotations

from PySide6.QtGui import QUndoCommand

from medialedit.core.edit import Bend, EditDocument, Reach, Rotation
from medialedit.gui.model import ViewerModel
from medialedit.gui.pictures import Picture, Pictures


def rotation_text(rotation: Rotation, joint: tuple[float, float] | None = None) -> str:
    """The undo entry of a rotation, e.g. ``Rotate 30 deg at (120, 88)``."""
    x, y = joint if joint is not None else (rotation.x, rotation.y)
    angle = f"{rotation.angle:.1f}".removesuffix(".0")
    return f"Rotate {angle} deg at ({x:.0f}, {y:.0f})"


def chain_text(op: Bend | Reach, joint: tuple[float, float] | None = None) -> str:
    """The undo entry of a bend or a reach, e.g. ``Bend 90 deg over 18 links from (120, 88)`` or ``Reach to
    (200, 40) from (120, 88)``."""
    x, y = joint if joint is not None else ((op.x, op.y) if isinstance(op, Bend) else (op.x1, op.y1))
    if isinstance(op, Bend):
        angle = f"{op.angle:.1f}".removesuffix(".0")
        return f"Bend {angle} deg over {op.links} links from ({x:.0f}, {y:.0f})"
    return f"Reach to ({op.tx:.0f}, {op.ty:.0f}) from ({x:.0f}, {y:.0f})"


class SwapCommand(QUndoCommand):
    """An edit from document ``before`` (None: the blank sheet) to ``after``.

    Pushing it shows ``after`` (with ``image`` and ``rebuild_ms`` when given: the job made them), unless
    ``shown`` says the model shows it already (a loaded session's rotations). ``pictures`` keeps the pictures
    that undo and redo show with their documents.
    """

    def __init__(
        self,
        model: ViewerModel,
        before: EditDocument | None,
        after: EditDocument,
        text: str,
        *,
        image: Picture | None = None,
        rebuild_ms: float | None = None,
        shown: bool = False,
        pictures: Pictures | None = None,
    ) -> None:
        super().__init__(text)
        self.model, self.before, self.after = model, before, after
        self.pictures = pictures
        self._first: tuple[Picture | None, float | None] | None = (image, rebuild_ms)
        self._skip = shown
        if pictures is not None and image is not None:
            pictures.put(after, image)

    def _picture(self, document: EditDocument | None) -> Picture | None:
        return None if self.pictures is None else self.pictures.get(document)

    def redo(self) -> None:  # noqa: D102
        first, self._first = self._first, None  # the picture is the job's, once: later redos render again
        if self._skip:
            self._skip = False
            return
        image, ms = first if first is not None else (None, None)
        self.model.doc.show(self.after, rebuild_ms=ms, image=image if image is not None else self._picture(self.after))

    def undo(self) -> None:  # noqa: D102
        self.model.doc.show(self.before, image=self._picture(self.before))
