"""The canvas's view behaviour, apart from what it shows: zoom about a point, pan, and the view's set-up.

The wheel zooms around the cursor; :meth:`ZoomView.pan_by` moves the view (the canvas pans with the middle
button, or space + left button). There are no scroll bars, so the view never jumps when one would appear.
"""

from __future__ import annotations

from PySide6.QtCore import QPointF, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QPainter, QWheelEvent
from PySide6.QtWidgets import QGraphicsView, QWidget

ZOOM_STEP = 1.25
MIN_SCALE, MAX_SCALE = 0.02, 200.0


class ZoomView(QGraphicsView):
    """A QGraphicsView that zooms about a point within :data:`MIN_SCALE` .. :data:`MAX_SCALE`."""

    zoom_changed = Signal(float)  # screen pixels per image pixel

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        self.setTransformationAnchor(QGraphicsView.ViewportAnchor.NoAnchor)
        self.setResizeAnchor(QGraphicsView.ViewportAnchor.AnchorViewCenter)
        self.setViewportUpdateMode(QGraphicsView.ViewportUpdateMode.FullViewportUpdate)
        self.setBackgroundBrush(QBrush(QColor(96, 96, 100)))
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setVerticalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)

    def scale_factor(self) -> float:
        """Screen pixels per image pixel."""
        return float(self.transform().m11())

    def actual_size(self) -> None:
        """Zoom to 100 % (one image pixel per screen pixel), about the centre of the view."""
        self.zoom(1.0 / max(self.scale_factor(), 1e-9))

    def zoom(self, factor: float, around: QPointF | None = None) -> None:
        """Zoom by ``factor`` (within limits), keeping the image point under viewport position ``around`` (by
        default the centre of the view) where it is."""
        s = self.scale_factor()
        factor = min(max(factor, MIN_SCALE / s), MAX_SCALE / s)
        pos = QPointF(self.viewport().rect().center()) if around is None else QPointF(around)
        fixed = self.mapToScene(pos.toPoint())
        self.setTransformationAnchor(QGraphicsView.ViewportAnchor.NoAnchor)
        self.scale(factor, factor)
        moved = QPointF(self.mapFromScene(fixed)) - pos
        self.pan_by(moved * -1.0)
        self.zoom_changed.emit(self.scale_factor())

    def wheelEvent(self, event: QWheelEvent) -> None:  # noqa: D102
        steps = event.angleDelta().y() / 120.0
        if steps:
            self.zoom(ZOOM_STEP**steps, event.position())
        event.accept()

    def pan_by(self, delta: QPointF) -> None:
        """Move the view by ``delta`` viewport pixels (the picture follows the mouse)."""
        h, v = self.horizontalScrollBar(), self.verticalScrollBar()
        h.setValue(h.value() - int(round(delta.x())))
        v.setValue(v.value() - int(round(delta.y())))


__all__ = ["MAX_SCALE", "MIN_SCALE", "ZOOM_STEP", "ZoomView"]
