"""The file controller of the editor window: open (dialog, recent files, drops, images above the pixel limit,
images whose alpha channel carries nothing), new drawing, and the unsaved-changes question; saving and exporting
are its base's, :class:`~medialedit.gui.file_writer.FileWriter` (which also keeps each document's
:class:`~medialedit.gui.file_writer.Origin`). The reading and writing run as jobs off the UI thread on the
document shown, which they only read.
"""

from __future__ import annotations

import os
from pathlib import Path

from PySide6.QtCore import QCoreApplication
from PySide6.QtWidgets import QFileDialog, QInputDialog, QMessageBox

from medialedit.core.edit import EditDocument
from medialedit.core.errors import MedialEditError
from medialedit.core.raster import MAX_PIXELS, MaskError, MaskOptions
from medialedit.gui.commands import SwapCommand, rotation_text
from medialedit.gui.edits import Built, TooBig, probe_and_open
from medialedit.gui.file_writer import UNTITLED_DRAWING, FileWriter, Origin, default_name, with_extension
from medialedit.gui.jobs import Job
from medialedit.gui.state import Mode

APP_NAME = "medialedit"
MAX_RECENT = 10
OPEN_FILTER = (
    "Images and sessions (*.png *.jpg *.jpeg *.bmp *.gif *.tif *.tiff *.webp *.pbm *.pgm *.ppm *.json);;"
    "Images (*.png *.jpg *.jpeg *.bmp *.gif *.tif *.tiff *.webp *.pbm *.pgm *.ppm);;"
    "Sessions (*.json);;All files (*)"
)


class FileController(FileWriter):
    """Files in and out of the window ``window`` (its model, jobs, undo stack and settings): opening, the
    unsaved-changes question, preferences and recent files here, origins and writing in :class:`FileWriter`."""

    # ------------------------------------------------------------------ preferences
    @property
    def pixel_limit(self) -> int:
        """The largest image (width x height) opened as it is; larger ones are offered reduced (a preference)."""
        try:
            value = int(float(self.window.settings.value("open/max_pixels", MAX_PIXELS)))
        except (TypeError, ValueError):
            return MAX_PIXELS
        return value if value > 0 else MAX_PIXELS

    def set_pixel_limit(self, pixels: int) -> None:
        """Change the pixel limit preference (kept in the settings)."""
        self.window.settings.setValue("open/max_pixels", int(max(1, pixels)))
        self.window.settings.sync()

    def pixel_limit_dialog(self) -> None:
        """Ask for the pixel limit, in megapixels."""
        value, ok = QInputDialog.getDouble(
            self.window, APP_NAME, "Open images up to this many megapixels as they are (larger ones are offered "
            "reduced):", self.pixel_limit / 1e6, 0.1, 10_000.0, 1)
        if ok:
            self.set_pixel_limit(int(round(value * 1e6)))
            self.window.notice(f"Pixel limit: {value:g} megapixels", 5000)

    # ------------------------------------------------------------------ unsaved edits
    def has_unsaved_changes(self) -> bool:
        """The document is not as it was opened or last saved as a session: rotations (or a drawn polygon, a new
        binarization) that a session would keep and that would be lost."""
        return self.model.document is not None and not self.window.undo_stack.isClean()

    def confirm_discard(self, before: str) -> bool:
        """Ask, when there are unsaved changes, whether to save them (as a session), discard them or cancel
        ``before`` (e.g. "quitting"); True when the caller may go on."""
        w = self.window
        if w.busy:  # a rotation being applied: let it land first, so that the question is about all of it
            w.jobs.pool.waitForDone(60_000)
            QCoreApplication.processEvents()
        document = self.model.document
        if document is None or not self.has_unsaved_changes():
            return True
        buttons = QMessageBox.StandardButton
        name = self.display_name() if self.origin().path else "the drawing"
        count = len(document.operations)
        what = f"{count} rotation{'s' if count != 1 else ''}" if count else "changes"
        answer = QMessageBox.question(
            w,
            APP_NAME,
            f"The edit of {name} has {what} not saved in a session. Save them before {before}?",
            buttons.Save | buttons.Discard | buttons.Cancel,
            buttons.Save,
        )
        if answer == buttons.Save:
            return self._save_session_now(document)
        return answer == buttons.Discard

    def _save_session_now(self, document: EditDocument) -> bool:
        """Write the session at once (in place, or asking for a file): the caller is about to drop the document;
        False when the user cancels the dialog or the file cannot be written (a message says why)."""
        path = self.origin(document).session or self._ask_save("Save Session", "-session.json", "Sessions (*.json)")
        if not path:
            return False
        path = with_extension(path, ".json")
        try:
            document.save_session(path)
        except (MedialEditError, OSError) as err:
            self.window.show_error(" ".join(str(err).split()) or type(err).__name__)
            return False
        self._saved_as(document, path)
        return True

    # ------------------------------------------------------------------ opening
    def new_drawing(self) -> None:
        """Start afresh on a blank sheet in draw mode (after asking about unsaved changes): a sheet the size of
        the view, centred and fitted, and an empty panel."""
        w = self.window
        if w.busy or not self.confirm_discard("starting a new drawing"):
            return
        w.undo_stack.clear()
        self.model.doc.blank_size = w.canvas.sheet_size()
        self.model.doc.show(None)
        w.undo_stack.setClean()
        w.update_title()
        w.canvas.fit()
        w.set_mode(Mode.DRAW)

    def open_dialog(self) -> None:
        """Ask for a file to open (after asking about unsaved changes)."""
        if self.window.busy or not self.confirm_discard("opening another file"):
            return
        path, _ = QFileDialog.getOpenFileName(self.window, "Open", self._folder(), OPEN_FILTER)
        if path:
            self.open_path(path, confirm=False)

    def open_path(self, path: str, *, confirm: bool = True, reduce: int = 1, ignore_alpha: bool = False) -> None:
        """Open an image or a saved session (``.json``) off the UI thread; errors become a message box.

        With unsaved changes the user is first asked to save or discard them (unless ``confirm`` is False: the
        caller asked already). An image above the pixel limit is offered reduced (``reduce`` is that factor,
        once the user agreed); one whose alpha channel carries nothing (0 everywhere) is offered with its
        figure told by its colours (``ignore_alpha``)."""
        w = self.window
        if w.busy:
            w.notice("Busy: try again in a moment", 3000)
            return
        if confirm and not self.confirm_discard("opening another file"):
            return
        path = str(path)
        limit = self.pixel_limit
        job: Job | None = None

        def done(result: Built | TooBig) -> None:
            if isinstance(result, TooBig):
                self._offer_reduced(result)
            else:
                self._opened(path, result, reduce, 0.0 if job is None else job.elapsed * 1000.0)

        w.notice(f"Opening {path}...")
        options = MaskOptions(ignore_alpha=True) if ignore_alpha else None

        def failed(err: BaseException) -> None:
            if not ignore_alpha and isinstance(err, MaskError) and "--ignore-alpha" in err.options:
                self._offer_colours(path, err, reduce)
            else:
                w.failed(err, f"Opening {Path(path).name}")

        job = w.jobs.start(
            lambda report: probe_and_open(path, limit, reduce=reduce, progress=report, mask_options=options),
            done,
            failed,
            title=f"Opening {Path(path).name}",
            progress=True,
            on_cancelled=lambda: w.notice(f"Opening {Path(path).name} cancelled", 5000),
        )

    def _opened(self, path: str, built: Built, reduce: int, ms: float) -> None:
        w = self.window
        origin = Origin(path, path if path.lower().endswith(".json") else None, reduce)
        for doc in (*built.history, built.document):
            self._origins[doc] = origin
        w.undo_stack.clear()
        w.pictures.put(built.document, built.image)
        self.model.doc.show(built.document, rebuild_ms=ms, image=built.image)
        # a session's rotations become undo entries, so they can be undone as if made just now
        after = (*built.history[1:], built.document) if built.history else ()
        for before, now, rotation in zip(built.history, after, built.document.operations, strict=True):
            w.undo_stack.push(SwapCommand(self.model, before, now, rotation_text(rotation), shown=True,
                                          pictures=w.pictures))
        w.undo_stack.setClean()
        self._add_recent(path)
        w.update_title()
        w.update_actions()
        w.canvas.fit()
        notes = [] if built.document.objects is None else list(built.document.objects.lines())
        hint = "; ".join(note.replace(" with --object X,Y (in the editor: click it)", ": click it, then Binarization "
                                      "> Object > only the one last clicked, Rebuild figure") for note in notes)
        w.notice(f"Opened {Path(path).name} in {ms:.0f} ms" + (f" - {hint}" if hint else ""), 8000)

    def _offer_colours(self, path: str, err: MaskError, reduce: int) -> None:
        """The alpha channel of ``path`` tells no figure: offer to tell it by the colours (Ignore alpha)."""
        buttons = QMessageBox.StandardButton
        answer = QMessageBox.question(
            self.window, APP_NAME, f"In {Path(path).name}, {err.finding}. Open it with the figure told by its "
            "colours (Binarization > Ignore alpha)?", buttons.Yes | buttons.No, buttons.Yes)
        if answer == buttons.Yes:
            self.open_path(path, confirm=False, reduce=reduce, ignore_alpha=True)
        else:
            self.window.notice(f"{Path(path).name} not opened", 5000)

    def _offer_reduced(self, big: TooBig) -> None:
        buttons = QMessageBox.StandardButton
        w, h, k = big.width, big.height, big.factor
        answer = QMessageBox.question(
            self.window,
            APP_NAME,
            f"{Path(big.path).name} is {w:,} x {h:,} pixels ({w * h / 1e6:.1f} megapixels), above the limit of "
            f"{big.limit / 1e6:g} megapixels (Edit > Pixel Limit). Open it reduced by a factor of {k}, as "
            f"{-(-w // k):,} x {-(-h // k):,} pixels?",
            buttons.Yes | buttons.No,
            buttons.Yes,
        )
        if answer == buttons.Yes:
            self.open_path(big.path, confirm=False, reduce=k)
        else:
            self.window.notice(f"{Path(big.path).name} not opened", 5000)

    # ------------------------------------------------------------------ recent files
    def recent_files(self) -> list[str]:
        """The files opened last, newest first."""
        value = self.window.settings.value("recent", [])
        if isinstance(value, str):
            value = [value]
        return [str(v) for v in (value or [])]

    def _add_recent(self, path: str) -> None:
        path = os.path.abspath(path)
        recent = [p for p in self.recent_files() if p != path]
        self.window.settings.setValue("recent", [path, *recent][:MAX_RECENT])
        self.window.settings.sync()

    def fill_recent(self) -> None:
        """Fill the Open Recent menu (just before it shows)."""
        menu = self.window.recent_menu
        menu.clear()
        recent = self.recent_files()
        if not recent:
            menu.addAction("(none)").setEnabled(False)
        for p in recent:
            act = menu.addAction(p)
            act.triggered.connect(lambda _c=False, p=p: self.open_path(p))


__all__ = ["APP_NAME", "OPEN_FILTER", "UNTITLED_DRAWING", "FileController", "Origin", "default_name",
           "with_extension"]
