"""The main window: canvas, side panel, menus, toolbar, shortcuts, undo stack, settings, status bar, jobs.

Every operation that can take long (opening and tracing an image, rotating and rebuilding, rendering,
exporting) runs as a job off the UI thread with a busy indicator; every failure is a message box and leaves the
document as it was.
"""

from __future__ import annotations

import os
import sys
import time
import traceback
from pathlib import Path

import numpy as np
from PySide6.QtCore import QCoreApplication, QSettings, Qt, QTimer
from PySide6.QtGui import QUndoStack
from PySide6.QtWidgets import (
    QDockWidget,
    QFileDialog,
    QLabel,
    QMainWindow,
    QMessageBox,
    QProgressBar,
    QScrollArea,
)

from medialedit.core.edit.document import EditDocument, Rotation
from medialedit.core.errors import MedialEditError
from medialedit.core.output.export import export_png, export_svg
from medialedit.core.output.render import render
from medialedit.core.raster.image import MaskOptions
from medialedit.gui.canvas import Canvas
from medialedit.gui.commands import DocumentCommand, RotateCommand, rotation_text
from medialedit.gui.jobs import JobRunner
from medialedit.gui.menus import ActionsMixin
from medialedit.gui.model import Mode, ViewerModel
from medialedit.gui.panel import EPS_STEPS_PER_PX, Panel

APP_NAME = "medialedit"
MAX_RECENT = 10
OPEN_FILTER = (
    "Images and sessions (*.png *.jpg *.jpeg *.bmp *.gif *.tif *.tiff *.webp *.pbm *.pgm *.ppm *.json);;"
    "Images (*.png *.jpg *.jpeg *.bmp *.gif *.tif *.tiff *.webp *.pbm *.pgm *.ppm);;"
    "Sessions (*.json);;All files (*)"
)


class MainWindow(ActionsMixin, QMainWindow):
    """The editor window. ``settings`` defaults to the user's QSettings (tests pass their own)."""

    def __init__(self, settings: QSettings | None = None) -> None:
        super().__init__()
        self.settings = settings if settings is not None else QSettings(APP_NAME, APP_NAME)
        self.model = ViewerModel(self)
        self.jobs = JobRunner(self)
        self.undo_stack = QUndoStack(self)
        self.current_path: str | None = None
        self._image_generation = 0

        self.canvas = Canvas(self.model, self)
        self.setCentralWidget(self.canvas)
        self.panel = Panel(self.model)
        scroll = QScrollArea()
        scroll.setWidget(self.panel)
        scroll.setWidgetResizable(True)
        scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        scroll.setMinimumWidth(self.panel.sizeHint().width() + scroll.verticalScrollBar().sizeHint().width() + 4)
        dock = QDockWidget("Tools", self)
        dock.setObjectName("tools")
        dock.setWidget(scroll)
        dock.setFeatures(
            QDockWidget.DockWidgetFeature.DockWidgetMovable | QDockWidget.DockWidgetFeature.DockWidgetFloatable
        )
        self.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, dock)
        self.dock = dock

        self._make_actions()
        self._make_status_bar()
        self.setAcceptDrops(True)
        self.resize(1200, 800)
        self._restore_settings()

        self.canvas.cursor_moved.connect(self._on_cursor)
        self.canvas.rotation_requested.connect(self.apply_rotation)
        self.canvas.polygon_closed.connect(self.draw_polygon)
        self.canvas.failed.connect(self.show_error)
        self.canvas.notice.connect(self._notice)
        self.model.preview_changed.connect(self._on_preview)
        self.panel.apply_angle_requested.connect(self.apply_angle)
        self.panel.binarize_requested.connect(self.binarize)
        self.jobs.busy_changed.connect(self._on_busy)
        self.jobs.active_changed.connect(self._on_active)
        self.undo_stack.cleanChanged.connect(self._on_clean)
        self.undo_stack.indexChanged.connect(self._on_index)
        self._update_title()
        self._update_actions()

    # ------------------------------------------------------------------ set-up
    def _make_status_bar(self) -> None:
        bar = self.statusBar()
        self.coord_label = QLabel("")
        self.coord_label.setMinimumWidth(220)
        self.busy_bar = QProgressBar()
        self.busy_bar.setRange(0, 0)  # indeterminate: a busy indicator
        self.busy_bar.setMaximumWidth(140)
        policy = self.busy_bar.sizePolicy()
        policy.setRetainSizeWhenHidden(True)  # the canvas must not jump when the indicator shows
        self.busy_bar.setSizePolicy(policy)
        self.busy_bar.setVisible(False)
        bar.addPermanentWidget(self.busy_bar)
        bar.addPermanentWidget(self.coord_label)

    def _restore_settings(self) -> None:
        geometry = self.settings.value("window/geometry")
        if geometry is not None:
            self.restoreGeometry(geometry)
        state = self.settings.value("window/state")
        if state is not None:
            self.restoreState(state)
        for name in self.model.layers:
            value = self.settings.value(f"layers/{name}")
            if value is not None:
                self.model.set_layer(name, str(value).lower() in ("true", "1"))
        eps = self.settings.value("prune/eps")
        if eps is not None:
            try:
                self.panel.eps_slider.setValue(int(round(float(eps) * EPS_STEPS_PER_PX)))
            except (TypeError, ValueError):
                pass  # a damaged settings file: keep the default

    def closeEvent(self, event) -> None:  # noqa: D102
        if not self.confirm_discard("quitting"):
            event.ignore()
            return
        self.settings.setValue("window/geometry", self.saveGeometry())
        self.settings.setValue("window/state", self.saveState())
        for name, visible in self.model.layers.items():
            self.settings.setValue(f"layers/{name}", bool(visible))
        self.settings.setValue("prune/eps", float(self.model.prune_eps))
        self.settings.sync()
        super().closeEvent(event)

    # ------------------------------------------------------------------- state
    @property
    def busy(self) -> bool:
        """A job is running (the document must not be touched)."""
        return self.jobs.busy

    @property
    def idle(self) -> bool:
        """No job at all is running (nor a picture being rendered)."""
        return not self.jobs.active

    def _on_active(self, active: bool) -> None:
        self.busy_bar.setVisible(active)

    def _on_busy(self, busy: bool) -> None:
        self.model.busy = busy
        if busy:
            self.statusBar().showMessage("Working...")
        elif self.statusBar().currentMessage() == "Working...":
            self.statusBar().clearMessage()
        self._update_actions()

    def _on_preview(self) -> None:
        p = self.model.preview
        if p is not None and not p.released:
            cx, cy = p.cut.centre
            self.statusBar().showMessage(
                f"Turning {p.angle:.1f} deg around ({cx:.0f}, {cy:.0f}): release to apply, Shift snaps to 15 deg, "
                "Escape cancels"
            )

    def _notice(self, text: str) -> None:
        self.statusBar().showMessage(text, 6000)

    def _on_clean(self, clean: bool) -> None:
        self.setWindowModified(not clean)

    def _on_index(self, _index: int) -> None:
        self._update_actions()

    def _update_actions(self) -> None:
        has_doc = self.model.document is not None
        idle = not self.busy
        self.act_undo.setEnabled(idle and self.undo_stack.canUndo())
        self.act_redo.setEnabled(idle and self.undo_stack.canRedo())
        self.act_undo.setText(f"&Undo {self.undo_stack.undoText()}".rstrip())
        self.act_redo.setText(f"&Redo {self.undo_stack.redoText()}".rstrip())
        for act in (self.act_save, self.act_png, self.act_svg, self.act_apply):
            act.setEnabled(idle and has_doc)
        self.act_open.setEnabled(idle)
        self.act_new.setEnabled(idle)

    def _update_title(self) -> None:
        name = Path(self.current_path).name if self.current_path else "untitled"
        self.setWindowTitle(f"{name}[*] - {APP_NAME}")

    def _sync_layers(self) -> None:
        for name, act in self.layer_actions.items():
            act.blockSignals(True)
            act.setChecked(self.model.layers[name])
            act.blockSignals(False)
            box = self.panel.layer_boxes[name]
            box.blockSignals(True)
            box.setChecked(self.model.layers[name])
            box.blockSignals(False)

    def _on_cursor(self, x: float, y: float) -> None:
        text = f"x {x:.1f}  y {y:.1f}"
        doc = self.model.document
        rgba = self.model.image_rgba
        if doc is not None and rgba is not None:
            c, r = int(round(x)), int(round(y))
            if 0 <= r < rgba.shape[0] and 0 <= c < rgba.shape[1]:
                text += "  rgba(" + ", ".join(str(int(v)) for v in rgba[r, c]) + ")"
        self.coord_label.setText(text)

    def set_mode(self, mode: Mode) -> None:
        """Rotate or draw mode."""
        self.model.set_mode(mode)
        (self.act_rotate if mode is Mode.ROTATE else self.act_draw).setChecked(True)
        msg = (
            "Draw: click to add vertices, Backspace removes the last, Enter or double click closes, Escape discards"
            if mode is Mode.DRAW
            else "Rotate: click near the skeleton to pick a joint, then drag the figure"
        )
        self.statusBar().showMessage(msg)

    # ------------------------------------------------------------ unsaved edits
    def has_unsaved_changes(self) -> bool:
        """The document is not as it was opened or last saved as a session: rotations (or a drawn polygon, a new
        binarization) that a session would keep and that would be lost."""
        return self.model.document is not None and not self.undo_stack.isClean()

    def confirm_discard(self, before: str) -> bool:
        """Ask, when there are unsaved changes, whether to save them (as a session), discard them or cancel
        ``before`` (e.g. "quitting"); True when the caller may go on."""
        if self.busy:  # a rotation being applied: let it land first, so that the question is about all of it
            self.jobs.pool.waitForDone(60_000)
            QCoreApplication.processEvents()
        if not self.has_unsaved_changes():
            return True
        buttons = QMessageBox.StandardButton
        name = Path(self.current_path).name if self.current_path else "the drawing"
        count = len(self.model.document.operations)
        what = f"{count} rotation{'s' if count != 1 else ''}" if count else "changes"
        answer = QMessageBox.question(
            self,
            APP_NAME,
            f"The edit of {name} has {what} not saved in a session. Save them before {before}?",
            buttons.Save | buttons.Discard | buttons.Cancel,
            buttons.Save,
        )
        if answer == buttons.Save:
            return self._save_session_now()
        return answer == buttons.Discard

    def _save_session_now(self) -> bool:
        """Ask for a session file and write it at once (the caller is about to drop the document); False when
        the user cancels the dialog or the file cannot be written (a message says why)."""
        default = str(Path(self._dialog_folder()) / f"{self._stem()}-session.json")
        path, _ = QFileDialog.getSaveFileName(self, "Save Session", default, "Sessions (*.json)")
        if not path:
            return False
        try:
            self.model.document.save_session(path)
        except (MedialEditError, OSError) as err:
            self.show_error(" ".join(str(err).split()) or type(err).__name__)
            return False
        self.undo_stack.setClean()
        self.statusBar().showMessage(f"Saved {path}", 5000)
        return True

    def new_drawing(self) -> None:
        """Start afresh on a blank sheet in draw mode (after asking about unsaved changes)."""
        if self.busy or not self.confirm_discard("starting a new drawing"):
            return
        self.undo_stack.clear()
        self.current_path = None
        self._image_generation += 1
        self.show_document(None)
        self.undo_stack.setClean()
        self._update_title()
        self.canvas.fit()
        self.set_mode(Mode.DRAW)

    # ------------------------------------------------------------------ errors
    def show_error(self, message: str) -> None:
        """A warning box with a one-line message."""
        QMessageBox.warning(self, APP_NAME, message)

    def _failed(self, err: BaseException, what: str) -> None:
        self.statusBar().showMessage(f"{what} failed", 4000)
        if isinstance(err, MedialEditError):
            self.show_error(" ".join(str(err).split()) or type(err).__name__)
        else:
            traceback.print_exception(err, file=sys.stderr)
            self.show_error(f"{what} failed: internal error {type(err).__name__}: {err}")
        # the document is as it was: show it again (clears a half-finished drag)
        self.model.set_document(self.model.document)

    # --------------------------------------------------------------- documents
    def show_document(self, document: EditDocument | None, *, rebuild_ms: float | None = None) -> None:
        """Show ``document`` and start rendering its picture."""
        self.model.set_document(document, rebuild_ms=rebuild_ms)
        self.refresh_image()
        self._update_actions()

    def refresh_image(self) -> None:
        """Render the document's picture off the UI thread (the latest request wins)."""
        doc = self.model.document
        self._image_generation += 1
        generation = self._image_generation
        if doc is None:
            self.model.set_image(None)
            return

        def done(rgba):
            if generation == self._image_generation:
                self.model.set_image(rgba)

        self.jobs.start(lambda: render(doc), done, lambda err: self._failed(err, "Rendering"), blocking=False)

    def open_path(self, path: str, *, confirm: bool = True) -> None:
        """Open an image or a saved session (``.json``) off the UI thread; errors become a message box.

        With unsaved changes the user is first asked to save or discard them (unless ``confirm`` is False: the
        caller asked already)."""
        if self.busy:
            self.statusBar().showMessage("Busy: try again in a moment", 3000)
            return
        if confirm and not self.confirm_discard("opening another file"):
            return
        path = str(path)

        def load():
            t0 = time.perf_counter()
            if path.lower().endswith(".json"):
                doc = EditDocument.load_session(path)
            else:
                doc = EditDocument.from_image(path)
            ms = (time.perf_counter() - t0) * 1000.0
            return doc, ms, render(doc)

        def done(result):
            doc, ms, rgba = result
            self.current_path = path
            self.undo_stack.clear()
            self._image_generation += 1
            self.model.set_document(doc, rebuild_ms=ms)
            self.model.set_image(rgba)
            self._push_loaded_operations(doc)
            self.undo_stack.setClean()
            self._add_recent(path)
            self._update_title()
            self._update_actions()
            self.canvas.fit()
            self.statusBar().showMessage(f"Opened {path} ({ms:.0f} ms)", 5000)

        self.statusBar().showMessage(f"Opening {path}...")
        self.jobs.start(load, done, lambda err: self._failed(err, f"Opening {Path(path).name}"))

    def _push_loaded_operations(self, doc: EditDocument) -> None:
        """A session's rotations become undo entries, so they can be undone as if made just now."""
        if not getattr(doc, "can_undo", False):
            return
        for rotation in doc.operations:
            self.undo_stack.push(RotateCommand(self, rotation_text(rotation)))

    def apply_rotation(self, rotation: Rotation) -> None:
        """Apply a rotation (from a drag or the angle box) off the UI thread, then push it on the undo stack."""
        doc = self.model.document
        if doc is None or self.busy:
            return
        sel = self.model.selection
        joint = (sel.joint_point.x, sel.joint_point.y) if sel is not None else None
        text = rotation_text(rotation, joint)
        self.model.clear_hover()  # the skeleton is about to change; a released drag's preview stays shown

        def work():
            t0 = time.perf_counter()
            doc.apply(rotation)
            ms = (time.perf_counter() - t0) * 1000.0
            return ms, render(doc)

        def done(result):
            ms, rgba = result
            self._image_generation += 1
            self.model.set_document(doc, rebuild_ms=ms)
            self.model.set_image(rgba)
            self.undo_stack.push(RotateCommand(self, text))
            self.statusBar().showMessage(f"{text}: rebuilt in {ms:.0f} ms", 5000)

        self.statusBar().showMessage(f"{text}...")
        self.jobs.start(work, done, lambda err: self._failed(err, "Rotation"))

    def apply_angle(self, angle: float) -> None:
        """The panel's Apply: turn the selected joint's side by ``angle`` degrees."""
        try:
            rotation = self.model.rotation_for_selection(float(angle))
        except MedialEditError as err:
            self.show_error(str(err))
            return
        self.apply_rotation(rotation)

    def draw_polygon(self, points: np.ndarray) -> None:
        """A closed hand-drawn polygon becomes the figure (repaired by the core, or refused with a message)."""
        if self.busy:
            return
        size = self.model.draw_size()
        self._replace_document(
            lambda: EditDocument.from_polygon(points, size=size),
            f"Draw polygon of {len(points)} vertices",
            "Drawing",
            then=lambda: self.set_mode(Mode.ROTATE),
        )

    def binarize(self, threshold: float | None, invert: bool) -> None:
        """Trace the source image again with other mask options (undoable; the rotations start afresh)."""
        old = self.model.document
        if old is None or old.source is None or old.source.path is None or self.busy:
            return
        options = MaskOptions(threshold=threshold, invert=invert)
        path = old.source.path
        t = "auto" if threshold is None else f"{threshold:g}"
        self._replace_document(
            lambda: EditDocument.from_image(path, mask_options=options),
            f"Binarize (threshold {t}{', inverted' if invert else ''})",
            "Binarization",
        )

    def _replace_document(self, build, label: str, what: str, then=None) -> None:
        """Build a new document off the UI thread, show it and push an undoable entry ``label``; a failure
        becomes a message box about ``what`` and leaves the document as it was."""
        old = self.model.document

        def work():
            t0 = time.perf_counter()
            doc = build()
            return doc, (time.perf_counter() - t0) * 1000.0

        def done(result):
            doc, ms = result
            self.show_document(doc, rebuild_ms=ms)
            self.undo_stack.push(DocumentCommand(self, old, doc, label))
            if then is not None:
                then()

        self.jobs.start(work, done, lambda err: self._failed(err, what))

    def undo(self) -> None:
        if not self.busy and self.undo_stack.canUndo():
            self._guarded(self.undo_stack.undo, "Undo")

    def redo(self) -> None:
        if not self.busy and self.undo_stack.canRedo():
            self._guarded(self.undo_stack.redo, "Redo")

    def _guarded(self, fn, what: str) -> None:
        try:
            fn()
        except Exception as err:  # noqa: BLE001 - a message, never a crash
            self._failed(err, what)

    # ---------------------------------------------------------------- writing
    def save_session(self, path: str) -> None:
        """Save the session to ``path`` (off the UI thread)."""
        doc = self._document_or_message()
        if doc is None:
            return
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
        full, circles, eps = self.model.layers["full"], self.model.layers["circles"], self.model.prune_eps
        self._write(lambda: export_svg(doc, path, full=full, circles=circles, prune_eps=eps), path, "Exporting SVG")

    def _write(self, fn, path: str, what: str, clean: bool = False) -> None:
        if self.busy:
            return

        def done(_result):
            if clean:
                self.undo_stack.setClean()
            self.statusBar().showMessage(f"Saved {path}", 5000)

        self.jobs.start(fn, done, lambda err: self._failed(err, what))

    def _document_or_message(self) -> EditDocument | None:
        if self.model.document is None:
            self.show_error("nothing to save: open an image or draw a polygon first")
        return self.model.document

    # ----------------------------------------------------------------- dialogs
    def _dialog_folder(self) -> str:
        return str(Path(self.current_path).parent) if self.current_path else os.getcwd()

    def _stem(self) -> str:
        return Path(self.current_path).stem if self.current_path else "figure"

    def open_dialog(self) -> None:
        if self.busy or not self.confirm_discard("opening another file"):
            return
        path, _ = QFileDialog.getOpenFileName(self, "Open", self._dialog_folder(), OPEN_FILTER)
        if path:
            self.open_path(path, confirm=False)

    def save_session_dialog(self) -> None:
        default = str(Path(self._dialog_folder()) / f"{self._stem()}-session.json")
        path, _ = QFileDialog.getSaveFileName(self, "Save Session", default, "Sessions (*.json)")
        if path:
            self.save_session(path)

    def export_png_dialog(self) -> None:
        default = str(Path(self._dialog_folder()) / f"{self._stem()}-bent.png")
        path, _ = QFileDialog.getSaveFileName(self, "Export PNG", default, "PNG images (*.png)")
        if path:
            self.export_png(path)

    def export_svg_dialog(self) -> None:
        default = str(Path(self._dialog_folder()) / f"{self._stem()}-bent.svg")
        path, _ = QFileDialog.getSaveFileName(self, "Export SVG", default, "SVG drawings (*.svg)")
        if path:
            self.export_svg(path)

    def _show_help(self) -> None:
        QMessageBox.information(
            self,
            APP_NAME,
            "Rotate mode: hover near the skeleton to see the joint a click picks; click to select it. "
            "Then press on the figure and drag: the fragment beyond the joint turns (Shift snaps to 15 degrees, "
            "Escape cancels); release to apply.\n\nDraw mode: click vertices, Backspace removes the last, "
            "Enter or a double click closes, Escape discards.\n\nWheel zooms, middle button or space + drag pans, "
            "Ctrl+0 fits.",
        )

    # ----------------------------------------------------------------- recent
    def recent_files(self) -> list[str]:
        value = self.settings.value("recent", [])
        if isinstance(value, str):
            value = [value]
        return [str(v) for v in (value or [])]

    def _add_recent(self, path: str) -> None:
        path = os.path.abspath(path)
        recent = [p for p in self.recent_files() if p != path]
        self.settings.setValue("recent", [path, *recent][:MAX_RECENT])
        self.settings.sync()

    def _fill_recent(self) -> None:
        self.recent_menu.clear()
        recent = self.recent_files()
        if not recent:
            self.recent_menu.addAction("(none)").setEnabled(False)
        for p in recent:
            act = self.recent_menu.addAction(p)
            act.triggered.connect(lambda _c=False, p=p: self.open_path(p))

    # ------------------------------------------------------------ drag and drop
    def dragEnterEvent(self, event) -> None:  # noqa: D102
        if _local_files(event.mimeData()):
            event.acceptProposedAction()
        else:
            event.ignore()

    def dropEvent(self, event) -> None:  # noqa: D102
        files = _local_files(event.mimeData())
        if files:
            event.acceptProposedAction()
            QTimer.singleShot(0, lambda: self.open_path(files[0]))


def _local_files(mime) -> list[str]:
    if mime is None or not mime.hasUrls():
        return []
    return [u.toLocalFile() for u in mime.urls() if u.isLocalFile() and u.toLocalFile()]


__all__ = ["MainWindow", "rotation_text"]
