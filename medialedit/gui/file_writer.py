"""The writing half of the editor's file controller, and where documents come from.

Each document remembers where it came from (:class:`Origin`): the file opened, the session file that Save
writes, and the reduction it was opened with. Edits inherit their document's origin; a drawn polygon is a
document of its own, "Untitled drawing". :class:`FileWriter` saves sessions (in place once the session has a
file, or as) and exports PNG and SVG, as jobs off the UI thread on the document shown, which they only read;
default names never double a suffix, and a name without an extension gets the format's.
"""

from __future__ import annotations

import os
import weakref
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtWidgets import QFileDialog

from medialedit.core.edit import EditDocument
from medialedit.core.output import export_png, export_svg
from medialedit.gui.jobs import Job

if TYPE_CHECKING:
    from medialedit.gui.window import MainWindow

UNTITLED_DRAWING = "Untitled drawing"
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


class FileWriter:
    """Origins and writing for the window ``window`` (the base of
    :class:`~medialedit.gui.file_control.FileController`)."""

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

    def _saved_as(self, document: EditDocument, path: str) -> None:
        self._origins[document] = replace(self.origin(document), session=path)
        self.window.undo_stack.setClean()
        self.window.update_title()
        self.window.notice(f"Saved {path}", 5000)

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


def _reported(report, write) -> object:
    """Run ``write`` between two progress reports (the start, where a cancel stops it, and the end)."""
    report(0.0)
    out = write()
    report(1.0)
    return out


__all__ = ["NAME_SUFFIXES", "UNTITLED_DRAWING", "FileWriter", "Origin", "default_name", "with_extension"]
