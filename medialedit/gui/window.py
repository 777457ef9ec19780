"""The main window: canvas, side panel, status bar, settings, drops; the work is the controllers'.

- :class:`~medialedit.gui.file_control.FileController` (``window.files``): open, save, export, recent files,
  the unsaved-changes question;
- :class:`~medialedit.gui.edit_control.EditController` (``window.edits``): rotations, drawn polygons,
  binarization, undo and redo; :class:`~medialedit.gui.edit_control.Renderer` draws missing pictures;
- :class:`~medialedit.gui.status.StatusController` (``window.status``): the hint, remarks, progress and Cancel,
  zoom and cursor;
- :func:`~medialedit.gui.menus.make_actions`: menus, toolbar, shortcuts.

Every operation that can take long runs as a job off the UI thread; one that lasts over half a second shows a
determinate progress bar and a Cancel button in the status bar (Cancel leaves the document as it was). Every
failure is a message box and leaves the document as it was. The status bar always says what to do next (the
hint of the mode and state), with the zoom and the cursor on its right.
"""

from __future__ import annotations

import sys
import traceback

from PySide6.QtCore import QSettings, Qt, QTimer
from PySide6.QtGui import QGuiApplication, QUndoStack
from PySide6.QtWidgets import (
    QDockWidget,
    QMainWindow,
    QMessageBox,
    QScrollArea,
)

from medialedit.core.errors import MedialEditError
from medialedit.gui.canvas import Canvas
from medialedit.gui.chain_control import ChainController
from medialedit.gui.edit_control import EditController, Renderer
from medialedit.gui.file_control import APP_NAME, FileController
from medialedit.gui.jobs import JobRunner
from medialedit.gui.menus import make_actions
from medialedit.gui.model import ViewerModel
from medialedit.gui.panel import EPS_STEPS_PER_PX, Panel
from medialedit.gui.pictures import Pictures
from medialedit.gui.signals import ModelSignals
from medialedit.gui.state import Mode
from medialedit.gui.status import StatusController

HELP = (
    "Rotate mode: hover near the skeleton to see the joint a click picks; click to select it. "
    "Then press on the figure and drag: the fragment beyond the joint turns (Shift snaps to 15 degrees, "
    "Escape cancels); release to apply. Alt+drag bends the limb smoothly from the joint up to the press.\n\n"
    "Reach mode (E): click a shoulder, then an elbow; the limb's end follows the mouse, a click applies.\n\n"
    "Draw mode: click vertices, Backspace removes the last, Enter or a double click closes, Escape discards.\n\n"
    "Wheel zooms, middle button or space + drag pans, Ctrl+0 fits, Ctrl+1 shows 100 %. Alt+1 to Alt+5 toggle layers."
)

#: The default window size, shrunk to fit the available screen.
DEFAULT_SIZE = (1200, 800)


class MainWindow(QMainWindow):
    """The editor window. ``settings`` defaults to the user's QSettings (tests pass their own)."""

    def __init__(self, settings: QSettings | None = None) -> None:
        super().__init__()
        self.settings = settings if settings is not None else QSettings(APP_NAME, APP_NAME)
        self.model = ViewerModel()
        self.signals = ModelSignals(self.model, self)
        self.jobs = JobRunner(self)
        self.pictures = Pictures()
        self.undo_stack = QUndoStack(self)
        self.canvas = Canvas(self.model, self.signals, self)
        self.setCentralWidget(self.canvas)
        self.panel = Panel(self.model, self.signals)
        self._make_dock()
        self.files = FileController(self)
        self.edits = EditController(self)
        self.chains = ChainController(self)
        self.renderer = Renderer(self)
        make_actions(self)
        self.status = StatusController(self)
        # what the controllers and tests use, kept under the window's names
        self.notice, self.hint, self.show_hint = self.status.notice, self.status.hint, self.status.show_hint
        self.cancel_job, self.cancel_button = self.status.cancel_job, self.status.cancel_button
        self.busy_bar, self.zoom_label = self.status.busy_bar, self.status.zoom_label
        self.coord_label = self.status.coord_label
        self.setAcceptDrops(True)
        self.resize(*self.default_size())
        self._connect()
        self._restore_settings()
        self.update_title()
        self.update_actions()
        self.show_hint()

    def default_size(self) -> tuple[int, int]:
        """:data:`DEFAULT_SIZE`, or less so that the window fits the available area of its screen."""
        screen = self.screen() or QGuiApplication.primaryScreen()
        w, h = DEFAULT_SIZE
        if screen is not None:
            area = screen.availableGeometry()
            w, h = min(w, int(area.width() * 0.95)), min(h, int(area.height() * 0.9))
        return max(w, 320), max(h, 240)

    # ------------------------------------------------------------------ set-up
    def _make_dock(self) -> None:
        scroll = QScrollArea()
        scroll.setWidget(self.panel)
        scroll.setWidgetResizable(True)
        scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        scroll.setMinimumWidth(self.panel.sizeHint().width() + scroll.verticalScrollBar().sizeHint().width() + 4)
        self.dock = QDockWidget("Tools", self)
        self.dock.setObjectName("tools")
        self.dock.setWidget(scroll)
        self.dock.setFeatures(
            QDockWidget.DockWidgetFeature.DockWidgetMovable | QDockWidget.DockWidgetFeature.DockWidgetFloatable
        )
        self.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, self.dock)

    def _connect(self) -> None:
        self.canvas.cursor_moved.connect(self.status.on_cursor)
        self.canvas.rotation_requested.connect(self.edits.apply_rotation)
        self.canvas.polygon_closed.connect(self.edits.draw_polygon)
        self.canvas.failed.connect(self.show_error)
        self.canvas.notice.connect(self.status.on_notice)
        self.canvas.zoom_changed.connect(self.status.on_zoom)
        self.statusBar().messageChanged.connect(self.status.on_message)
        for signal in (self.signals.selection_changed, self.signals.document_changed, self.signals.mode_changed):
            signal.connect(self.show_hint)
        self.signals.document_changed.connect(self.update_title)
        self.signals.hover_changed.connect(self.status.on_hover)
        self.signals.preview_changed.connect(self.status.on_preview)
        self.signals.layers_changed.connect(self._sync_layers)
        self.signals.document_changed.connect(self.update_actions)
        self.panel.apply_angle_requested.connect(self.edits.apply_angle)
        self.panel.binarize_requested.connect(self.edits.binarize)
        self.jobs.busy_changed.connect(self._on_busy)
        self.jobs.active_changed.connect(self.status.on_active)
        # bound methods, not lambdas: Qt disconnects them when the window goes (the stack signals as it is deleted)
        self.undo_stack.cleanChanged.connect(self._on_clean)
        self.undo_stack.indexChanged.connect(self._on_index)

    def _restore_settings(self) -> None:
        geometry = self.settings.value("window/geometry")
        if geometry is not None:
            self.restoreGeometry(geometry)
        state = self.settings.value("window/state")
        if state is not None:
            self.restoreState(state)
        for name in self.model.view.layers:
            value = self.settings.value(f"layers/{name}")
            if value is not None:
                self.model.view.set_layer(name, str(value).lower() in ("true", "1"))
        eps = self.settings.value("prune/eps")
        if eps is not None:
            try:
                self.panel.eps_slider.setValue(int(round(float(eps) * EPS_STEPS_PER_PX)))
            except (TypeError, ValueError):
                pass  # a damaged settings file: keep the default

    def closeEvent(self, event) -> None:  # noqa: D102
        if not self.files.confirm_discard("quitting"):
            event.ignore()
            return
        self.settings.setValue("window/geometry", self.saveGeometry())
        self.settings.setValue("window/state", self.saveState())
        for name, visible in self.model.view.layers.items():
            self.settings.setValue(f"layers/{name}", bool(visible))
        self.settings.setValue("prune/eps", float(self.model.view.prune_eps))
        self.settings.sync()
        super().closeEvent(event)

    # ------------------------------------------------------------------- state
    @property
    def busy(self) -> bool:
        """A job that changes the document is running (no edits meanwhile)."""
        return self.jobs.busy

    @property
    def idle(self) -> bool:
        """No job at all is running (nor a picture being rendered)."""
        return not self.jobs.active

    def open_path(self, path: str, *, confirm: bool = True) -> None:
        """Open an image or a session (see :meth:`FileController.open_path`)."""
        self.files.open_path(path, confirm=confirm)

    def set_mode(self, mode: Mode) -> None:
        """Rotate, reach or draw mode."""
        self.model.set_mode(mode)
        {Mode.ROTATE: self.act_rotate, Mode.DRAW: self.act_draw, Mode.REACH: self.act_reach}[mode].setChecked(True)
        self.statusBar().clearMessage()  # the mode's hint shows, for as long as the mode lasts
        self.show_hint()

    def update_actions(self) -> None:
        """Enable what can be done now (nothing that edits while a job is busy)."""
        has_doc = self.model.document is not None
        idle = not self.busy
        self.act_undo.setEnabled(idle and self.undo_stack.canUndo())
        self.act_redo.setEnabled(idle and self.undo_stack.canRedo())
        self.act_undo.setText(f"&Undo {self.undo_stack.undoText()}".rstrip())
        self.act_redo.setText(f"&Redo {self.undo_stack.redoText()}".rstrip())
        for act in (self.act_save, self.act_save_as, self.act_png, self.act_svg, self.act_apply):
            act.setEnabled(idle and has_doc)
        self.act_open.setEnabled(idle)
        self.act_new.setEnabled(idle)

    def update_title(self) -> None:
        """The file's name in the title bar (with the unsaved-changes mark)."""
        self.setWindowTitle(f"{self.files.display_name()}[*] - {APP_NAME}")

    def _on_clean(self, clean: bool) -> None:
        self.setWindowModified(not clean)

    def _on_index(self, _index: int) -> None:
        self.update_actions()

    def _on_busy(self, busy: bool) -> None:
        self.model.doc.busy = busy
        self.update_actions()

    def _sync_layers(self) -> None:
        layers = self.model.view.layers
        for name, act in self.layer_actions.items():
            for widget in (act, self.panel.layer_boxes[name]):
                widget.blockSignals(True)
                widget.setChecked(layers[name])
                widget.blockSignals(False)

    # ------------------------------------------------------------------ messages
    def show_error(self, message: str) -> None:
        """A warning box with a one-line message."""
        QMessageBox.warning(self, APP_NAME, message)

    def show_help(self) -> None:
        """How to edit."""
        QMessageBox.information(self, APP_NAME, HELP)

    def failed(self, err: BaseException, what: str) -> None:
        """A job or an undo entry failed: say so (one line for the core's refusals); the document is as it was
        and is shown again (which drops a half-finished drag)."""
        self.statusBar().showMessage(f"{what} failed", 4000)
        if isinstance(err, MedialEditError):
            self.show_error(" ".join(str(err).split()) or type(err).__name__)
        else:
            traceback.print_exception(err, file=sys.stderr)
            self.show_error(f"{what} failed: internal error {type(err).__name__}: {err}")
        self.model.doc.show(self.model.document)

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
            QTimer.singleShot(0, lambda: self.files.open_path(files[0]))


def _local_files(mime) -> list[str]:
    if mime is None or not mime.hasUrls():
        return []
    return [u.toLocalFile() for u in mime.urls() if u.isLocalFile() and u.toLocalFile()]


__all__ = ["APP_NAME", "MainWindow"]
