"""The file controller of the editor window: open (dialog, recent files, drops), new drawing, save session,
export PNG and SVG, and the unsaved-changes question. The reading and writing run as jobs off the UI thread
on the document shown, which they only read."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import QCoreApplication
from PySide6.QtWidgets import QFileDialog, QMessageBox

from medialedit.core.edit.document import EditDocument
from medialedit.core.errors import MedialEditError
from medialedit.core.output.export import export_png, export_svg
from medialedit.gui.commands import SwapCommand, rotation_text
from medialedit.gui.edits import Built, build, open_document
from medialedit.gui.state import Mode

if TYPE_CHECKING:
    from medialedit.gui.window import MainWindow

APP_NAME = "medialedit"
MAX_RECENT = 10
OPEN_FILTER = (
    "Images and sessions (*.png *.jpg *.jpeg *.bmp *.gif *.tif *.tiff *.webp *.pbm *.pgm *.ppm *.json);;"
    "Images (*.png *.jpg *.jpeg *.bmp *.gif *.tif *.tiff *.webp *.pbm *.pgm *.ppm);;"
    "Sessions (*.json);;All files (*)"
)


class FileController:
    """Files in and out of the window ``window`` (its model, jobs, undo stack and settings)."""

    def __init__(self, window: MainWindow) -> None:
        self.window = window
        self.model = window.model
        self.current_path: str | None = None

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
        name = Path(self.current_path).name if self.current_path else "the drawing"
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
        """Ask for a session file and write it at once (the caller is about to drop the document); False when
        the user cancels the dialog or the file cannot be written (a message says why)."""
        path = self._ask_save("Save Session", "-session.json", "Sessions (*.json)")
        if not path:
            return False
        try:
            document.save_session(path)
        except (MedialEditError, OSError) as err:
            self.window.show_error(" ".join(str(err).split()) or type(err).__name__)
            return False
        self.window.undo_stack.setClean()
        self.window.notice(f"Saved {path}", 5000)
        return True

    # ------------------------------------------------------------------ opening
    def new_drawing(self) -> None:
        """Start afresh on a blank sheet in draw mode (after asking about unsaved changes)."""
        w = self.window
        if w.busy or not self.confirm_discard("starting a new drawing"):
            return
        w.undo_stack.clear()
        self.current_path = None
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

    def open_path(self, path: str, *, confirm: bool = True) -> None:
        """Open an image or a saved session (``.json``) off the UI thread; errors become a message box.

        With unsaved changes the user is first asked to save or discard them (unless ``confirm`` is False: the
        caller asked already)."""
        w = self.window
        if w.busy:
            w.notice("Busy: try again in a moment", 3000)
            return
        if confirm and not self.confirm_discard("opening another file"):
            return
        path = str(path)

        def done(built: Built) -> None:
            self.current_path = path
            w.undo_stack.clear()
            self.model.doc.show(built.document, rebuild_ms=built.ms, image=built.image)
            # a session's rotations become undo entries, so they can be undone as if made just now
            after = (*built.history[1:], built.document) if built.history else ()
            for before, now, rotation in zip(built.history, after, built.document.operations, strict=True):
                w.undo_stack.push(SwapCommand(self.model, before, now, rotation_text(rotation), shown=True))
            w.undo_stack.setClean()
            self._add_recent(path)
            w.update_title()
            w.update_actions()
            w.canvas.fit()
            w.notice(f"Opened {path} ({built.ms:.0f} ms)", 5000)

        w.notice(f"Opening {path}...")
        w.jobs.start(
            lambda: build(lambda: open_document(path), with_image=True),
            done,
            lambda err: w.failed(err, f"Opening {Path(path).name}"),
        )

    # ------------------------------------------------------------------ writing
    def save_session(self, path: str) -> None:
        """Save the session to ``path`` (off the UI thread)."""
        doc = self._document_or_message()
        if doc is not None:
            self._write(lambda: doc.save_session(path), path, "Saving the session", clean=True)

    def export_png(self, path: str) -> None:
        """Export the bent image as PNG through the core."""
        doc = self._document_or_message()
        if doc is not None:
            self._write(lambda: export_png(doc, path), path, "Exporting PNG")

    def export_svg(self, path: str) -> None:
        """Export the figure and skeleton as SVG through the core, with the layers shown now."""
        doc = self._document_or_message()
        if doc is None:
            return
        view = self.model.view
        full, circles, eps = view.layers["full"], view.layers["circles"], view.prune_eps
        self._write(lambda: export_svg(doc, path, full=full, circles=circles, prune_eps=eps), path, "Exporting SVG")

    def save_session_dialog(self) -> None:  # noqa: D102
        path = self._ask_save("Save Session", "-session.json", "Sessions (*.json)")
        if path:
            self.save_session(path)

    def export_png_dialog(self) -> None:  # noqa: D102
        path = self._ask_save("Export PNG", "-bent.png", "PNG images (*.png)")
        if path:
            self.export_png(path)

    def export_svg_dialog(self) -> None:  # noqa: D102
        path = self._ask_save("Export SVG", "-bent.svg", "SVG drawings (*.svg)")
        if path:
            self.export_svg(path)

    def _write(self, fn, path: str, what: str, clean: bool = False) -> None:
        w = self.window
        if w.busy:
            return

        def done(_result: object) -> None:
            if clean:
                w.undo_stack.setClean()
            w.notice(f"Saved {path}", 5000)

        w.jobs.start(fn, done, lambda err: w.failed(err, what))

    def _document_or_message(self) -> EditDocument | None:
        if self.model.document is None:
            self.window.show_error("nothing to save: open an image or draw a polygon first")
        return self.model.document

    def _ask_save(self, title: str, suffix: str, kinds: str) -> str:
        stem = Path(self.current_path).stem if self.current_path else "figure"
        default = str(Path(self._folder()) / f"{stem}{suffix}")
        path, _ = QFileDialog.getSaveFileName(self.window, title, default, kinds)
        return path

    def _folder(self) -> str:
        return str(Path(self.current_path).parent) if self.current_path else os.getcwd()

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


__all__ = ["APP_NAME", "OPEN_FILTER", "FileController"]
