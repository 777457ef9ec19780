"""The main window: canvas, side panel, status bar, settings, drops; the work is the controllers'.

- :class:`~medialedit.gui.file_control.FileController` (``window.files``): open, save, export, recent files,
  the unsaved-changes question;
- :class:`~medialedit.gui.edit_control.EditController` (``window.edits``): rotations, drawn polygons,
  binarization, undo and redo; :class:`~medialedit.gui.edit_control.Renderer` draws missing pictures;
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
    QLabel,
    QMainWindow,
    QMessageBox,
    QProgressBar,
    QPushButton,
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

HELP = (
    "Rotate mode: hover near the skeleton to see the joint a click picks; click to select it. "
    "Then press on the figure and drag: the fragment beyond the joint turns (Shift snaps to 15 degrees, "
    "Escape cancels); release to apply. Alt+drag bends the limb smoothly from the joint up to the press.\n\n"
    "Reach mode (E): click a shoulder, then an elbow; the limb's end follows the mouse, a click applies.\n\n"
    "Draw mode: click vertices, Backspace removes the last, Enter or a double click closes, Escape discards.\n\n"
    "Wheel zooms, middle button or space + drag pans, Ctrl+0 fits, Ctrl+1 shows 100 %. Alt+1 to Alt+5 toggle layers."
)
#: How long (seconds) a job runs before its progress bar and Cancel button show.
PROGRESS_AFTER = 0.5
#: The default window size, shrunk to fit the available screen.
DEFAULT_SIZE = (1200, 800)
HINTS = {
    "start": "Open an image (Ctrl+O) or draw a polygon (Ctrl+N) to begin",
    "draw": "Draw: click to add vertices, Backspace removes the last, Enter or double click closes, Escape discards",
    "pick": "Rotate: click near the skeleton to pick a joint, or press on the figure and drag",
    "bend": "Drag the figure to bend it at the joint (Shift snaps to 15 deg, Escape cancels), Alt+drag to bend "
    "the limb up to the press; click elsewhere to pick another joint",
    "reach-first": "Reach: click the first joint of the limb (the shoulder)",
    "reach-second": "Reach: click the second joint further along the limb (the elbow); Escape starts again",
    "reach-target": "Reach: move the mouse to place the limb's end, click to apply; Escape starts again",
}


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
        self._make_status_bar()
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

    def _make_status_bar(self) -> None:
        bar = self.statusBar()
        self.coord_label = QLabel("")
        self.coord_label.setMinimumWidth(self.fontMetrics().horizontalAdvance("x 0000.0  y 0000.0  ") + 8)
        self.zoom_label = QLabel("100 %")
        self.zoom_label.setToolTip("Zoom (Ctrl+0 fits, Ctrl+1 shows 100 %)")
        self.busy_bar = QProgressBar()
        self.busy_bar.setRange(0, 1000)
        self.busy_bar.setMaximumWidth(160)
        self.busy_bar.setTextVisible(True)
        self.cancel_button = QPushButton("Cancel")
        self.cancel_button.setToolTip("Stop this job: the document stays as it was")
        self.cancel_button.clicked.connect(self.cancel_job)
        for widget in (self.busy_bar, self.cancel_button):
            policy = widget.sizePolicy()
            policy.setRetainSizeWhenHidden(True)  # the canvas must not jump when the bar shows
            widget.setSizePolicy(policy)
            widget.setVisible(False)
            bar.addPermanentWidget(widget)
        bar.addPermanentWidget(self.zoom_label)
        bar.addPermanentWidget(self.coord_label)
        self._progress_timer = QTimer(self)
        self._progress_timer.setInterval(50)
        self._progress_timer.timeout.connect(self._update_progress)

    def _connect(self) -> None:
        self.canvas.cursor_moved.connect(self._on_cursor)
        self.canvas.rotation_requested.connect(self.edits.apply_rotation)
        self.canvas.polygon_closed.connect(self.edits.draw_polygon)
        self.canvas.failed.connect(self.show_error)
        self.canvas.notice.connect(self._on_notice)
        self.canvas.zoom_changed.connect(self._on_zoom)
        self.statusBar().messageChanged.connect(self._on_message)
        for signal in (self.signals.selection_changed, self.signals.document_changed, self.signals.mode_changed):
            signal.connect(self.show_hint)
        self.signals.document_changed.connect(self.update_title)
        self.signals.hover_changed.connect(self._on_hover)
        self.signals.preview_changed.connect(self._on_preview)
        self.signals.layers_changed.connect(self._sync_layers)
        self.signals.document_changed.connect(self.update_actions)
        self.panel.apply_angle_requested.connect(self.edits.apply_angle)
        self.panel.binarize_requested.connect(self.edits.binarize)
        self.jobs.busy_changed.connect(self._on_busy)
        self.jobs.active_changed.connect(self._on_active)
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

    def hint(self) -> str:
        """What to do next, for the mode and state: the status bar's text when no remark is passing."""
        m = self.model
        if m.mode is Mode.DRAW:
            return HINTS["draw"]
        if m.document is None:
            return HINTS["start"]
        if m.mode is Mode.REACH:
            return HINTS[f"reach-{m.chain.stage}"]
        return HINTS["bend"] if m.selection is not None else HINTS["pick"]

    def show_hint(self) -> None:
        """Show the hint unless a remark (a notice, a status tip, a drag's angle) is showing."""
        bar = self.statusBar()
        if not bar.currentMessage() or bar.currentMessage() in HINTS.values():
            bar.showMessage(self.hint())

    def _on_message(self, text: str) -> None:
        if not text:  # a remark has ended (a timeout, a status tip left): the hint comes back
            QTimer.singleShot(0, self.show_hint)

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

    def _on_notice(self, text: str) -> None:
        self.notice(text, 6000)

    def _on_busy(self, busy: bool) -> None:
        self.model.doc.busy = busy
        self.update_actions()

    def _on_active(self, active: bool) -> None:
        if active:
            self._progress_timer.start()
            self._update_progress()
        else:
            self._progress_timer.stop()
            for widget in (self.busy_bar, self.cancel_button):
                widget.setVisible(False)

    def _update_progress(self) -> None:
        """The progress of the current job: the bar at once, its title and Cancel after :data:`PROGRESS_AFTER`."""
        job = self.jobs.current
        if job is None:
            return
        self.busy_bar.setVisible(True)
        if job.with_progress:
            self.busy_bar.setRange(0, 1000)
            self.busy_bar.setValue(int(round(1000 * job.fraction)))
        else:
            self.busy_bar.setRange(0, 0)  # no stages to report: a busy indicator
        self.busy_bar.setFormat(f"{job.title} %p%" if job.title else "%p%")
        self.busy_bar.setToolTip(job.title)
        self.cancel_button.setVisible(job.elapsed >= PROGRESS_AFTER)

    def cancel_job(self) -> None:
        """Cancel the current job (the document stays as it was)."""
        self.jobs.cancel()

    def _on_preview(self) -> None:
        p = self.model.preview
        bar = self.statusBar()
        if p is not None and not p.released:
            cx, cy = p.cut.centre
            bar.showMessage(
                f"Turning {p.angle:.1f} deg around ({cx:.0f}, {cy:.0f}): release to apply, Shift snaps to 15 deg, "
                "Escape cancels"
            )
        elif bar.currentMessage().startswith("Turning"):
            bar.clearMessage()

    def _on_hover(self) -> None:
        """Say in the status bar when what is under the cursor cannot bend (a loop, a corner)."""
        hover, bar = self.model.hover, self.statusBar()
        refusal = "" if hover is None else hover.refusal
        if refusal:
            bar.showMessage(f"Not bendable: {refusal}")
        elif bar.currentMessage().startswith("Not bendable"):
            bar.clearMessage()

    def _on_zoom(self, scale: float) -> None:
        self.zoom_label.setText(f"{100.0 * scale:.0f} %")

    def _sync_layers(self) -> None:
        layers = self.model.view.layers
        for name, act in self.layer_actions.items():
            for widget in (act, self.panel.layer_boxes[name]):
                widget.blockSignals(True)
                widget.setChecked(layers[name])
                widget.blockSignals(False)

    def _on_cursor(self, x: float, y: float) -> None:
        text = f"x {x:.1f}  y {y:.1f}"
        picture = self.model.doc.image
        if self.model.document is not None and picture is not None:
            c, r = int(round(x)), int(round(y))
            if 0 <= r < picture.shape[0] and 0 <= c < picture.shape[1]:
                text += "  rgba(" + ", ".join(str(v) for v in picture.pixel(r, c)) + ")"
        self.coord_label.setText(text)

    # ------------------------------------------------------------------ messages
    def notice(self, text: str, ms: int = 0) -> None:
        """A passing remark in the status bar (for ``ms`` milliseconds; 0: until the next one)."""
        self.statusBar().showMessage(text, ms)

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
