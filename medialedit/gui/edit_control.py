"""The edit controller of the editor window: rotations (a drag's release, the panel's angle), a drawn polygon,
a new binarization, undo and redo; and the renderer that draws the picture of a document shown without one.

Every edit is a job that reads the document shown and returns a new one (:mod:`medialedit.gui.edits`); on the
UI thread it becomes an undo entry that shows it (:class:`~medialedit.gui.commands.SwapCommand`). Undo and redo
only swap documents in the model; the views follow its change events.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from medialedit.core.edit.document import EditDocument, Rotation
from medialedit.core.errors import MedialEditError
from medialedit.core.output.render import render
from medialedit.core.raster.image import MaskOptions
from medialedit.gui.commands import SwapCommand, rotation_text
from medialedit.gui.edits import Built, apply_rotation, build
from medialedit.gui.state import Mode

if TYPE_CHECKING:
    from medialedit.gui.window import MainWindow


class EditController:
    """Edits of the document shown in ``window``."""

    def __init__(self, window: MainWindow) -> None:
        self.window = window
        self.model = window.model

    def apply_rotation(self, rotation: Rotation) -> None:
        """Apply a rotation (from a drag or the angle box) off the UI thread, then push it on the undo stack."""
        w, doc = self.window, self.model.document
        if doc is None or w.busy:
            return
        sel = self.model.selection
        text = rotation_text(rotation, None if sel is None else sel.centre)
        self.model.picking.clear_hover()  # the skeleton is about to change; a released drag's preview stays

        def done(built: Built) -> None:
            command = SwapCommand(self.model, doc, built.document, text, image=built.image, rebuild_ms=built.ms)
            w.undo_stack.push(command)
            w.notice(f"{text}: rebuilt in {built.ms:.0f} ms", 5000)

        w.notice(f"{text}...")
        w.jobs.start(lambda: apply_rotation(doc, rotation), done, lambda err: w.failed(err, "Rotation"))

    def apply_angle(self, angle: float) -> None:
        """The panel's Apply: turn the selected joint's side by ``angle`` degrees."""
        try:
            rotation = self.model.picking.rotation(float(angle))
        except MedialEditError as err:
            self.window.show_error(str(err))
            return
        self.apply_rotation(rotation)

    def draw_polygon(self, points: np.ndarray) -> None:
        """A closed hand-drawn polygon becomes the figure (repaired by the core, or refused with a message)."""
        if self.window.busy:
            return
        size = self.model.doc.draw_size()
        self._replace(
            lambda: EditDocument.from_polygon(points, size=size),
            f"Draw polygon of {len(points)} vertices",
            "Drawing",
            then=lambda: self.window.set_mode(Mode.ROTATE),
        )

    def binarize(self, threshold: float | None, invert: bool) -> None:
        """Trace the source image again with other mask options (undoable; the rotations start afresh)."""
        old = self.model.document
        if old is None or old.source is None or old.source.path is None or self.window.busy:
            return
        options = MaskOptions(threshold=threshold, invert=invert)
        path = old.source.path
        t = "auto" if threshold is None else f"{threshold:g}"
        self._replace(
            lambda: EditDocument.from_image(path, mask_options=options),
            f"Binarize (threshold {t}{', inverted' if invert else ''})",
            "Binarization",
        )

    def _replace(self, make: Callable[[], EditDocument], label: str, what: str, then=None) -> None:
        """Build a new document off the UI thread, then show it through an undo entry ``label``; a failure
        becomes a message box about ``what`` and leaves the document as it was."""
        w, old = self.window, self.model.document

        def done(built: Built) -> None:
            w.undo_stack.push(SwapCommand(self.model, old, built.document, label, rebuild_ms=built.ms))
            if then is not None:
                then()

        w.jobs.start(lambda: build(make), done, lambda err: w.failed(err, what))

    def undo(self) -> None:
        """Undo the last edit (not while a job is busy)."""
        stack = self.window.undo_stack
        if not self.window.busy and stack.canUndo():
            self._guarded(stack.undo, "Undo")

    def redo(self) -> None:
        """Redo the last undone edit (not while a job is busy)."""
        stack = self.window.undo_stack
        if not self.window.busy and stack.canRedo():
            self._guarded(stack.redo, "Redo")

    def _guarded(self, fn, what: str) -> None:
        try:
            fn()
        except Exception as err:  # noqa: BLE001 - a message, never a crash
            self.window.failed(err, what)


class Renderer:
    """Renders, off the UI thread, the picture of a document the model shows without one (after an undo, a
    redo, a drawn polygon); the latest document wins, a late picture of another one is dropped."""

    def __init__(self, window: MainWindow) -> None:
        self.window = window
        self.model = window.model
        self._refused: weakref.ref[EditDocument] | None = None  # a document whose picture failed: not again
        window.signals.document_changed.connect(self.refresh)

    def refresh(self) -> None:
        """Start rendering the shown document's picture, if it has none yet."""
        doc_state = self.model.doc
        doc = doc_state.document
        if doc is None or not doc_state.image_is_stale or (self._refused is not None and self._refused() is doc):
            return

        def done(rgba: np.ndarray) -> None:
            doc_state.set_image(rgba, doc)

        def failed(err: BaseException) -> None:
            self._refused = weakref.ref(doc)
            self.window.failed(err, "Rendering")

        self.window.jobs.start(lambda: render(doc), done, failed, blocking=False)


__all__ = ["EditController", "Renderer"]
