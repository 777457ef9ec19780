"""The file controller of the editor window: open (dialog, recent files, drops, images above the pixel limit),
new drawing, save (in place once the session has a file) and save as, export PNG and SVG, and the
unsaved-changes question. The reading and writing run as jobs off the UI thread on the document shown, which
they only read.

Each document remembers where it came from (:class:`Origin`): the file opened, the session file that Save
writes, and the reduction it was opened with. Edits inherit their document's origin; a drawn polygon is a
document of its own, "Untitled drawing".
"""

from __future__ import annotations

import os
import weakref
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import QCoreApplication
from PySide6.QtWidgets import QFileDialog, QInputDialog, QMessageBox

from medialedit.core.edit import EditDocument
from medialedit.core.errors import MedialEditError
from medialedit.core.output import export_png, export_svg
from medialedit.core.raster import MAX_PIXELS
from medialedit.gui.commands import SwapCommand, rotation_text
from medialedit.gui.edits import Built, TooBig, probe_and_open
from medialedit.gui.jobs import Job
from medialedit.gui.state import Mode

if TYPE_CHECKING:
    from medialedit.gui.window import MainWindow

APP_NAME = "medialedit"
MAX_RECENT = 10
UNTITLED_DRAWING = "Untitled drawing"
OPEN_FILTER = (
    "Images and sessions (*.png *.jpg *.jpeg *.bmp *.gif *.tif *.tiff *.webp *.pbm *.pgm *.ppm *.json);;"
    "Images (*.png *.jpg *.jpeg *.bmp *.gif *.tif *.tiff *.webp *.pbm *.pgm *.ppm);;"
    "Sessions (*.json);;All files (*)"
)
#: The suffixes the editor's default names add (stripped first, so that names never double them).
NAME_SUFFIXES = ("-session", "-bent")


@dataclass(frozen=True)
class Origin:
    """Where a document came from.

    Parameters
    ----------
    path : str or None
        The file opened (an image or a session); None for a drawing.
    session : str or None
        The session file that Save writes in place (opened or saved as); None: Save asks.
    reduce : int
        The factor the image was reduced by when opened.
    """

    path: str | None = None
    session: str | None = None
    reduce: int = 1


def default_name(stem: str, suffix: str) -> str:
    """``stem`` + ``suffix`` without doubling a suffix of the editor's (``horse-session`` -> ``horse-session.json``,
    not ``horse-session-session.json``)."""
    for known in NAME_SUFFIXES:
        if stem.endswith(known) and len(stem) > len(known):
            stem = stem[: -len(known)]
            break
    return f"{stem}{suffix}"


def with_extension(path: str, extension: str) -> str:
    """``path`` with ``extension`` (e.g. ``.png``) added when its name has no extension."""
    return path if Path(path).suffix else path + extension


class FileController:
    """Files in and out of the window ``window`` (its model, jobs, undo stack and settings)."""

    def __init__(self, window: MainWindow) -> None:
        self.window = window
        self.model = window.model
        self._origins: weakref.WeakKeyDictionary[EditDocument, Origin] = weakref.WeakKeyDictionary()

    # ------------------------------------------------------------------ where documents come from
    def origin(self, document: EditDocument | None = None) -> Origin:
        """The origin of ``document`` (by default the one shown)."""
        document = self.model.document if document is None else document
        return Origin() if document is None else self._origins.get(document, Origin())

    def inherit(self, before: EditDocument | None, after: EditDocument) -> None:
        """``after`` is an edit of ``before``: it comes from the same file."""
        if before is not None:
            self._origins[after] = self.origin(before)

    @property
    def current_path(self) -> str | None:
        """The file the shown document came from (an image or a session), None for a drawing."""
        return self.origin().path

    def display_name(self) -> str:
        """The shown document's name for the title bar."""
        doc = self.model.document
        if doc is None:
            return "untitled"
        o = self.origin(doc)
        if o.session is not None:
            return Path(o.session).name
        if o.path is None:
            return UNTITLED_DRAWING
        reduced = f" (reduced 1/{o.reduce})" if o.reduce > 1 else ""
        return Path(o.path).name + reduced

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

    def _saved_as(self, document: EditDocument, path: str) -> None:
        self._origins[document] = replace(self.origin(document), session=path)
        self.window.undo_stack.setClean()
        self.window.update_title()
        self.window.notice(f"Saved {path}", 5000)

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

    def open_path(self, path: str, *, confirm: bool = True, reduce: int = 1) -> None:
        """Open an image or a saved session (``.json``) off the UI thread; errors become a message box.

        With unsaved changes the user is first asked to save or discard them (unless ``confirm`` is False: the
        caller asked already). An image above the pixel limit is offered reduced (``reduce`` is that factor,
        once the user agreed)."""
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
        job = w.jobs.start(
            lambda report: probe_and_open(path, limit, reduce=reduce, progress=report),
            done,
            lambda err: w.failed(err, f"Opening {Path(path).name}"),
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

    # ------------------------------------------------------------------ writing
    def save_session(self, path: str) -> None:
        """Save the session to ``path`` (off the UI thread); Save then writes there."""
        doc = self._document_or_message()
        if doc is None:
            return
        path = with_extension(path, ".json")
        self._write(lambda: doc.save_session(path), path, "Saving the session",
                    then=lambda: self._saved_as(doc, path))

    def export_png(self, path: str) -> None:
        """Export the bent image as PNG through the core."""
        doc = self._document_or_message()
        if doc is not None:
            path = with_extension(path, ".png")
            self._write(lambda report: _reported(report, lambda: export_png(doc, path)), path, "Exporting PNG")

    def export_svg(self, path: str) -> None:
        """Export the figure and skeleton as SVG through the core, with the layers shown now."""
        doc = self._document_or_message()
        if doc is None:
            return
        path = with_extension(path, ".svg")
        view = self.model.view
        full, circles, eps = view.layers["full"], view.layers["circles"], view.prune_eps
        self._write(lambda report: _reported(report, lambda: export_svg(doc, path, full=full, circles=circles,
                                                                        prune_eps=eps)), path, "Exporting SVG")

    def save(self) -> None:
        """Save the session in place when it has a file, else ask for one (Save As)."""
        session = self.origin().session
        if session is not None and self.model.document is not None:
            self.save_session(session)
        else:
            self.save_session_as_dialog()

    def save_session_as_dialog(self) -> None:  # noqa: D102
        path = self._ask_save("Save Session As", "-session.json", "Sessions (*.json)")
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

    def _write(self, fn, path: str, what: str, then=None) -> None:
        w = self.window
        if w.busy:
            return
        job: Job | None = None

        def done(_result: object) -> None:
            if then is not None:
                then()
            ms = 0.0 if job is None else job.elapsed * 1000.0
            w.notice(f"Saved {path} in {ms:.0f} ms", 5000)

        takes_report = what.startswith("Exporting")
        job = w.jobs.start(fn, done, lambda err: w.failed(err, what), title=what, progress=takes_report,
                           on_cancelled=lambda: w.notice(f"{what} cancelled", 5000))

    def _document_or_message(self) -> EditDocument | None:
        if self.model.document is None:
            self.window.notice("nothing to save: open an image or draw a polygon first", 6000)
        return self.model.document

    def _ask_save(self, title: str, suffix: str, kinds: str) -> str:
        o = self.origin()
        named = o.session or o.path
        stem = Path(named).stem if named else ("drawing" if self.model.document is not None else "figure")
        default = str(Path(self._folder()) / default_name(stem, suffix))
        path, _ = QFileDialog.getSaveFileName(self.window, title, default, kinds)
        return path

    def _folder(self) -> str:
        o = self.origin()
        named = o.session or o.path
        if named and o.reduce > 1 and o.session is None:
            return os.getcwd()
        return str(Path(named).parent) if named else os.getcwd()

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


def _reported(report, write) -> object:
    """Run ``write`` between two progress reports (the start, where a cancel stops it, and the end)."""
    report(0.0)
    out = write()
    report(1.0)
    return out


__all__ = ["APP_NAME", "OPEN_FILTER", "UNTITLED_DRAWING", "FileController", "Origin", "default_name",
           "with_extension"]
