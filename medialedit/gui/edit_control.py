"""The edit controller of the editor window: rotations (a drag's release, the panel's angle), a drawn polygon,
a new binarization, undo and redo; and the renderer that draws the picture of a document shown without one.

Every edit is a job that reads the document shown and returns a new one with its picture
(:mod:`medialedit.gui.edits`); on the UI thread it becomes an undo entry that shows both at once
(:class:`~medialedit.gui.commands.SwapCommand`), so the picture, the outline and the skeleton always show the
same document: the old ones until the new ones are ready. Undo and redo render the picture first when it is not
kept, then swap. A cancelled job leaves everything as it was. The status bar reports each job's total time.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.errors import ImageError, MedialEditError
from medialedit.core.raster import MaskError, MaskOptions
from medialedit.gui.commands import SwapCommand, rotation_text
from medialedit.gui.edits import Built, Operation, apply_rotation, build, render_picture
from medialedit.gui.jobs import Job
from medialedit.gui.pictures import Picture
from medialedit.gui.state import Mode

if TYPE_CHECKING:
    from medialedit.gui.window import MainWindow


def editor_words(err: BaseException) -> BaseException:
    """``err`` in the editor's terms: a mask refused for its alpha channel names the panel's checkbox, not the
    command line's flag."""
    if isinstance(err, MaskError) and "--ignore-alpha" in err.options:
        return ImageError(f"{err.finding}: tick Binarization > Ignore alpha, then Rebuild figure")
    return err


def total_ms(job: Job | None) -> float:
    """How long ``job`` has run, in milliseconds (its result shown: the time the user waited)."""
    return 0.0 if job is None else job.elapsed * 1000.0


class EditController:
    """Edits of the document shown in ``window``."""

    def __init__(self, window: MainWindow) -> None:
        self.window = window
        self.model = window.model

    def apply_rotation(self, rotation: Rotation) -> None:
        """Apply a rotation (from a drag or the angle box) off the UI thread, then push it on the undo stack; the
        joint stays selected on the new figure."""
        sel = self.model.selection
        text = rotation_text(rotation, None if sel is None else sel.centre)
        keep = None if sel is None else (lambda: self.model.picking.keep_after(sel, rotation))
        self.apply_operation(rotation, text, "Rotation", keep=keep)

    def apply_operation(self, op: Operation, text: str, what: str, keep: Callable[[], None] | None = None) -> None:
        """Apply ``op`` (a rotation, a bend or a reach) off the UI thread as one undo entry named ``text``.

        Parameters
        ----------
        op : Rotation, Bend or Reach
            What to apply.
        text : str
            The undo entry's name and the status bar's.
        what : str
            What a failure's message names.
        keep : callable, optional
            Called once the new document shows (to select the joint again).
        """
        w, doc = self.window, self.model.document
        if doc is None or w.busy:
            return
        self.model.picking.clear_hover()  # the skeleton is about to change; a released drag's preview stays
        job: Job | None = None

        def done(built: Built) -> None:
            ms = total_ms(job)
            if not built.changed:  # a turn by 0 degrees or a whole turn: the core records no step, nor do we
                self._drop_previews()
                w.notice(f"{text}: nothing to do (a turn by 0 degrees or a whole turn changes nothing)", 5000)
                return
            command = SwapCommand(self.model, doc, built.document, text, image=built.image, rebuild_ms=ms,
                                  pictures=w.pictures)
            w.files.inherit(doc, built.document)
            w.undo_stack.push(command)
            if keep is not None:
                keep()
            w.notice(f"{text}: done in {ms:.0f} ms", 5000)

        def cancelled() -> None:
            self._drop_previews()
            w.notice(f"{what} cancelled: the figure is as it was", 5000)

        w.notice(f"{text}...")
        job = w.jobs.start(lambda report: apply_rotation(doc, op, progress=report), done,
                           lambda err: w.failed(err, what), title="Bending", progress=True, on_cancelled=cancelled)

    def _drop_previews(self) -> None:
        self.model.drag.cancel()
        self.model.chain.cancel()

    def apply_angle(self, angle: float) -> None:
        """The panel's Apply: turn the selected joint's side by ``angle`` degrees."""
        try:
            rotation = self.model.picking.rotation(float(angle))
        except MedialEditError as err:
            self.window.show_error(str(err))
            return
        self.apply_rotation(rotation)

    def draw_polygon(self, points: np.ndarray) -> None:
        """A closed hand-drawn polygon becomes the figure of a new document, "Untitled drawing" (repaired by the
        core, or refused with a message); the view is fitted to it."""
        if self.window.busy:
            return
        size = self.model.doc.draw_size()

        def then(built: Built) -> None:
            self.window.set_mode(Mode.ROTATE)
            self.window.canvas.fit()

        self._replace(
            lambda _report: EditDocument.from_polygon(points, size=size),
            f"Draw polygon of {len(points)} vertices",
            "Drawing",
            then=then,
            drawing=True,
        )

    def binarize(self, threshold: float | None, invert: bool) -> None:
        """Trace the source image again with other mask options (undoable; the rotations start afresh)."""
        old = self.model.document
        if old is None or old.source is None or old.source.path is None or self.window.busy:
            return
        panel = self.window.panel
        pick = self.model.picking.last_click if panel.only_picked.isChecked() else None
        ignore = panel.ignore_alpha.isChecked()
        options = MaskOptions(threshold=threshold, invert=invert, ignore_alpha=ignore, pick=pick)
        path, limit = old.source.path, self.window.files.pixel_limit
        t = "auto" if threshold is None else f"{threshold:g}"
        at = "" if pick is None else f", the object at ({pick[0]:.0f}, {pick[1]:.0f})"
        self._replace(
            lambda report: EditDocument.from_image(path, mask_options=options, max_pixels=limit, progress=report),
            f"Binarize (threshold {t}{', inverted' if invert else ''}{', alpha ignored' if ignore else ''}{at})",
            "Binarization",
        )

    def _replace(self, make: Callable, label: str, what: str, then=None, drawing: bool = False) -> None:
        """Build a new document and its picture off the UI thread, then show both through an undo entry
        ``label``; a failure becomes a message box about ``what`` and leaves the document as it was."""
        w, old = self.window, self.model.document
        job: Job | None = None

        def done(built: Built) -> None:
            ms = total_ms(job)
            if not drawing:
                w.files.inherit(old, built.document)
            w.undo_stack.push(SwapCommand(self.model, old, built.document, label, image=built.image,
                                          rebuild_ms=ms, pictures=w.pictures))
            w.notice(f"{label}: done in {ms:.0f} ms", 5000)
            if then is not None:
                then(built)

        job = w.jobs.start(lambda report: build(make, with_image=True, progress=report), done,
                           lambda err: w.failed(editor_words(err), what), title=what, progress=True,
                           on_cancelled=lambda: w.notice(f"{what} cancelled: the document is as it was", 5000))

    def undo(self) -> None:
        """Undo the last edit (not while a job is busy), once the picture to show is ready."""
        stack = self.window.undo_stack
        if not self.window.busy and stack.canUndo():
            command = stack.command(stack.index() - 1)
            self._present(getattr(command, "before", None), stack.undo, "Undo")

    def redo(self) -> None:
        """Redo the last undone edit (not while a job is busy), once the picture to show is ready."""
        stack = self.window.undo_stack
        if not self.window.busy and stack.canRedo():
            command = stack.command(stack.index())
            self._present(getattr(command, "after", None), stack.redo, "Redo")

    def _present(self, document: EditDocument | None, step: Callable[[], None], what: str) -> None:
        """Run ``step`` (an undo or redo that shows ``document``) once ``document``'s picture is ready: at once
        when it is kept, else after rendering it in a job (cancelling that job undoes nothing)."""
        w = self.window
        if document is None or w.pictures.get(document) is not None:
            self._guarded(step, what)
            return

        def done(picture: Picture) -> None:
            w.pictures.put(document, picture)
            self._guarded(step, what)

        def failed(err: BaseException) -> None:
            w.renderer.refuse(document)
            self._guarded(step, what)
            w.failed(err, "Rendering")

        w.jobs.start(lambda: render_picture(document), done, failed, title=f"{what}: rendering the picture",
                     on_cancelled=lambda: w.notice(f"{what} cancelled", 4000))

    def _guarded(self, fn, what: str) -> None:
        try:
            fn()
        except Exception as err:  # noqa: BLE001 - a message, never a crash
            self.window.failed(err, what)


class Renderer:
    """Renders, off the UI thread, the picture of a document the model shows without one (a document shown
    other than through an undo entry's job); the latest document wins, a late picture of another one is
    dropped."""

    def __init__(self, window: MainWindow) -> None:
        self.window = window
        self.model = window.model
        self._refused: weakref.ref[EditDocument] | None = None  # a document whose picture failed: not again
        window.signals.document_changed.connect(self.refresh)

    def refuse(self, document: EditDocument) -> None:
        """``document``'s picture failed: do not try again while it is shown."""
        self._refused = weakref.ref(document)

    def refresh(self) -> None:
        """Start rendering the shown document's picture, if it has none yet."""
        doc_state = self.model.doc
        doc = doc_state.document
        if doc is None or not doc_state.image_is_stale or (self._refused is not None and self._refused() is doc):
            return

        def done(picture: Picture) -> None:
            self.window.pictures.put(doc, picture)
            doc_state.set_image(picture, doc)

        def failed(err: BaseException) -> None:
            self.refuse(doc)
            self.window.failed(err, "Rendering")

        self.window.jobs.start(lambda: render_picture(doc), done, failed, blocking=False,
                               title="Rendering the picture")


__all__ = ["EditController", "Renderer", "editor_words", "total_ms"]
