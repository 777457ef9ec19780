"""The editor's status bar: the hint of what to do next, passing remarks, a job's progress bar and Cancel, the
zoom and the cursor's position and pixel. Part of :class:`~medialedit.gui.window.MainWindow` (``window.status``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QLabel, QProgressBar, QPushButton

from medialedit.gui.state import Mode

if TYPE_CHECKING:
    from medialedit.gui.window import MainWindow

#: How long (seconds) a job runs before its progress bar and Cancel button show.
PROGRESS_AFTER = 0.5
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


class StatusController:
    """The status bar's widgets and what they show, driven by the window's signals."""

    def __init__(self, window: MainWindow) -> None:
        self.window = window
        bar = window.statusBar()
        self.coord_label = QLabel("")
        self.coord_label.setMinimumWidth(window.fontMetrics().horizontalAdvance("x 0000.0  y 0000.0  ") + 8)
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
        self._progress_timer = QTimer(window)
        self._progress_timer.setInterval(50)
        self._progress_timer.timeout.connect(self._update_progress)

    def hint(self) -> str:
        """What to do next, for the mode and state: the status bar's text when no remark is passing."""
        m = self.window.model
        if m.mode is Mode.DRAW:
            return HINTS["draw"]
        if m.document is None:
            return HINTS["start"]
        if m.mode is Mode.REACH:
            return HINTS[f"reach-{m.chain.stage}"]
        return HINTS["bend"] if m.selection is not None else HINTS["pick"]

    def show_hint(self) -> None:
        """Show the hint unless a remark (a notice, a status tip, a drag's angle) is showing."""
        bar = self.window.statusBar()
        if not bar.currentMessage() or bar.currentMessage() in HINTS.values():
            bar.showMessage(self.hint())

    def on_message(self, text: str) -> None:
        if not text:  # a remark has ended (a timeout, a status tip left): the hint comes back
            QTimer.singleShot(0, self.show_hint)

    def on_notice(self, text: str) -> None:
        self.notice(text, 6000)

    def on_active(self, active: bool) -> None:
        if active:
            self._progress_timer.start()
            self._update_progress()
        else:
            self._progress_timer.stop()
            for widget in (self.busy_bar, self.cancel_button):
                widget.setVisible(False)

    def _update_progress(self) -> None:
        """The progress of the current job: the bar at once, its title and Cancel after :data:`PROGRESS_AFTER`."""
        job = self.window.jobs.current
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
        self.window.jobs.cancel()

    def on_preview(self) -> None:
        p = self.window.model.preview
        bar = self.window.statusBar()
        if p is not None and not p.released:
            cx, cy = p.cut.centre
            bar.showMessage(
                f"Turning {p.angle:.1f} deg around ({cx:.0f}, {cy:.0f}): release to apply, Shift snaps to 15 deg, "
                "Escape cancels"
            )
        elif bar.currentMessage().startswith("Turning"):
            bar.clearMessage()

    def on_hover(self) -> None:
        """Say in the status bar when what is under the cursor cannot bend (a loop, a corner)."""
        hover, bar = self.window.model.hover, self.window.statusBar()
        refusal = "" if hover is None else hover.refusal
        if refusal:
            bar.showMessage(f"Not bendable: {refusal}")
        elif bar.currentMessage().startswith("Not bendable"):
            bar.clearMessage()

    def on_zoom(self, scale: float) -> None:
        self.zoom_label.setText(f"{100.0 * scale:.0f} %")

    def on_cursor(self, x: float, y: float) -> None:
        text = f"x {x:.1f}  y {y:.1f}"
        picture = self.window.model.doc.image
        if self.window.model.document is not None and picture is not None:
            c, r = int(round(x)), int(round(y))
            if 0 <= r < picture.shape[0] and 0 <= c < picture.shape[1]:
                text += "  rgba(" + ", ".join(str(v) for v in picture.pixel(r, c)) + ")"
        self.coord_label.setText(text)

    def notice(self, text: str, ms: int = 0) -> None:
        """A passing remark in the status bar (for ``ms`` milliseconds; 0: until the next one)."""
        self.window.statusBar().showMessage(text, ms)


__all__ = ["HINTS", "PROGRESS_AFTER", "StatusController"]
