"""The canvas: a QGraphicsView of the model in image coordinates, with zoom, pan and the mouse interaction.

Wheel: zoom around the cursor. Middle button, or space + left button: pan. Rotate mode: hover shows the joint a
click would pick and the fragment a drag would turn; click selects; press on the figure and drag turns the
fragment (Shift snaps to 15 degrees, Escape cancels); release asks the window to apply the rotation; Alt+drag
bends the limb and Reach mode reaches (:mod:`medialedit.gui.chain_input`). Draw mode: click adds a vertex,
Backspace removes the last, Enter or a double click closes, Escape discards.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QKeyEvent, QMouseEvent, QPen
from PySide6.QtWidgets import QGraphicsItem, QGraphicsPathItem, QGraphicsRectItem, QGraphicsScene

from medialedit.core.errors import MedialEditError
from medialedit.gui import drawing
from medialedit.gui.chain_input import ChainInput
from medialedit.gui.image_layer import ImageLayer
from medialedit.gui.layers import OUTLINE, CirclesLayer, OverlayLayer, SkeletonLayer, cosmetic
from medialedit.gui.model import ViewerModel
from medialedit.gui.signals import ModelSignals
from medialedit.gui.state import Mode
from medialedit.gui.view import MAX_SCALE, MIN_SCALE, ZOOM_STEP, ZoomView

PICK_PIXELS = 10.0  # how near (screen pixels) the skeleton a click picks a joint
DRAG_PIXELS = 4.0  # how far (screen pixels) the mouse must move with the button down to start a drag
SHEET_LIMITS = (256, 4096)  # the smallest and largest side (px) of a new drawing's blank sheet


class Canvas(ZoomView):
    """The view of a :class:`ViewerModel` (refreshed on its ``signals``); scene coordinates are image
    coordinates."""

    cursor_moved = Signal(float, float)  # image coordinates under the cursor
    rotation_requested = Signal(object)  # a core Rotation, at the end of a drag
    polygon_closed = Signal(object)  # (N, 2) vertices of a drawn polygon
    failed = Signal(str)  # a one-line message for the user (a message box)
    notice = Signal(str)  # a passing remark (the status bar)

    def __init__(self, model: ViewerModel, signals: ModelSignals, parent=None) -> None:
        super().__init__(parent)
        self.model = model
        self.setScene(QGraphicsScene(self))
        self.setMouseTracking(True)
        self.viewport().setMouseTracking(True)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setAcceptDrops(False)
        self.viewport().setAcceptDrops(False)

        # a blank sheet to draw on when there is no image
        self.paper_item = QGraphicsRectItem(QRectF(-0.5, -0.5, *model.doc.blank_size))
        self.paper_item.setBrush(QBrush(QColor(255, 255, 255)))
        self.paper_item.setPen(QPen(Qt.PenStyle.NoPen))
        self.paper_item.setZValue(-1)
        self.scene().addItem(self.paper_item)
        self.image_item = ImageLayer()  # after an edit, only the changed window is uploaded again
        self.outline_item = QGraphicsPathItem()
        self.outline_item.setPen(cosmetic(OUTLINE, 1.5, ratio=self.devicePixelRatioF()))
        self.circles_item = CirclesLayer(model)
        self.full_item = SkeletonLayer(model, full=True)
        self.pruned_item = SkeletonLayer(model, full=False)
        self.overlay = OverlayLayer(model)
        # the static layers are painted once into pixmaps of their on-screen size and blitted while the overlay
        # changes (a drag frame then repaints only the preview)
        for item in (self.outline_item, self.circles_item, self.full_item, self.pruned_item):
            item.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)
        for z, item in enumerate(
            [self.image_item, self.outline_item, self.circles_item, self.full_item, self.pruned_item, self.overlay]
        ):
            item.setZValue(z)
            self.scene().addItem(item)

        self._pressed: tuple[QPointF, QPointF] | None = None  # (scene, viewport) of a left press
        self._dragging = False
        self._panning: QPointF | None = None
        self._space = False
        self._last: tuple[float, float] | None = None  # the cursor during a drag (image coordinates)
        self._stale: set[str] = set()  # hidden skeleton layers not rebuilt since the document or pruning changed
        self.chain_input = ChainInput(self, DRAG_PIXELS)  # Alt+drag bends, Reach mode's clicks

        signals.document_changed.connect(self._on_document)
        signals.image_changed.connect(self._on_image)
        signals.prune_changed.connect(self._on_prune)
        signals.layers_changed.connect(self._on_layers)
        signals.selection_changed.connect(self.overlay.rebuild_selection)
        for signal in (signals.hover_changed, signals.preview_changed, signals.draw_changed, signals.mode_changed):
            signal.connect(self.overlay.update)
        self._on_layers()
        self._on_document()

    # ------------------------------------------------------------- model to view
    def _on_document(self) -> None:
        doc = self.model.document
        self.paper_item.setVisible(doc is None or doc.source is None)
        if doc is None:
            sheet = QRectF(-0.5, -0.5, *self.model.doc.blank_size)
            self.paper_item.setRect(sheet)
            self.outline_item.setPath(drawing.geometry_path(None))
            w, h = self.model.doc.blank_size
            self.scene().setSceneRect(sheet.adjusted(-w, -h, w, h))
            return
        self.paper_item.setRect(QRectF(-0.5, -0.5, *(int(v) for v in doc.size)))
        w, h = (int(v) for v in doc.size)
        rect = QRectF(-0.5, -0.5, w, h)
        x0, y0, x1, y1 = doc.figure.bounds
        r_max = float(np.max(doc.skeleton.node_radius)) if len(doc.skeleton.node_radius) else 0.0
        extent = rect.united(QRectF(x0, y0, x1 - x0, y1 - y0)).adjusted(-r_max - 4, -r_max - 4, r_max + 4, r_max + 4)
        for item in (self.circles_item, self.full_item, self.pruned_item):
            item.set_rect(extent)
        self.overlay.set_rect(rect.adjusted(-2 * w, -2 * h, 2 * w, 2 * h))
        self.scene().setSceneRect(rect.adjusted(-w, -h, w, h))
        self.outline_item.setPath(drawing.geometry_path(doc.figure))
        self.outline_item.setPen(cosmetic(OUTLINE, 1.5, ratio=self.devicePixelRatioF()))
        self.overlay.rebuild_selection()
        self.viewport().update()

    def _on_image(self) -> None:
        picture = self.model.doc.image
        self.image_item.show(picture)
        if picture is None:
            self.overlay.set_image(None, QColor(255, 255, 255))
        else:
            self.overlay.set_image(self.image_item.pixmap(), self.image_item.background)
        self.viewport().update()

    def _skeleton_layers(self) -> dict[str, SkeletonLayer | CirclesLayer]:
        return {"pruned": self.pruned_item, "full": self.full_item, "circles": self.circles_item}

    def _on_prune(self) -> None:
        """The skeleton layers follow the document and the pruning; hidden ones are rebuilt when next shown."""
        layers = self.model.view.layers
        for name, item in self._skeleton_layers().items():
            self._stale.discard(name)
            if layers[name]:
                item.rebuild()
            else:
                self._stale.add(name)

    def _on_layers(self) -> None:
        layers = self.model.view.layers
        self.image_item.setVisible(layers["image"])
        self.overlay.show_image = layers["image"]
        self.outline_item.setVisible(layers["outline"])
        for name, item in self._skeleton_layers().items():
            if layers[name] and name in self._stale:
                self._stale.discard(name)
                item.rebuild()
            item.setVisible(layers[name])

    # -------------------------------------------------------------- zoom and pan
    def sheet_size(self) -> tuple[int, int]:
        """A blank sheet for a new drawing: the view's size in pixels at 100 % (within :data:`SHEET_LIMITS`)."""
        lo, hi = SHEET_LIMITS
        vp = self.viewport().size()
        return (min(hi, max(lo, vp.width() - 16)), min(hi, max(lo, vp.height() - 16)))

    def fit(self) -> None:
        """Fit the image (or the blank sheet) to the window."""
        doc = self.model.document
        w, h = self.model.doc.blank_size if doc is None else (int(v) for v in doc.size)
        self.fitInView(QRectF(-0.5, -0.5, w, h).adjusted(-4, -4, 4, 4), Qt.AspectRatioMode.KeepAspectRatio)
        self.zoom_changed.emit(self.scale_factor())

    # -------------------------------------------------------------------- mouse
    def tolerance(self) -> float:
        """The picking distance in image pixels."""
        return PICK_PIXELS / max(self.scale_factor(), 1e-9)

    def _scene_xy(self, event: QMouseEvent) -> tuple[QPointF, float, float]:
        pos = event.position()
        sp = self.mapToScene(pos.toPoint())
        return pos, sp.x(), sp.y()

    def mousePressEvent(self, event: QMouseEvent) -> None:
        pos, x, y = self._scene_xy(event)
        button = event.button()
        if button == Qt.MouseButton.MiddleButton or (button == Qt.MouseButton.LeftButton and self._space):
            self._panning = pos
            self.viewport().setCursor(Qt.CursorShape.ClosedHandCursor)
            event.accept()
            return
        if button != Qt.MouseButton.LeftButton or self.model.doc.busy:
            event.accept()
            return
        self.setFocus()
        if self.chain_input.press(x, y, pos, event.modifiers()):
            pass
        elif self.model.mode is Mode.DRAW:
            self.model.draft.add(x, y)
        else:
            self._pressed = (QPointF(x, y), QPointF(pos))
            self._dragging = False
        event.accept()

    def mouseMoveEvent(self, event: QMouseEvent) -> None:
        pos, x, y = self._scene_xy(event)
        self.cursor_moved.emit(x, y)
        if self._panning is not None:
            self.pan_by(pos - self._panning)
            self._panning = pos
            return
        if self.chain_input.move(x, y, pos, event.modifiers()):
            return
        m = self.model
        if m.mode is Mode.DRAW:
            m.draft.move(x, y)
            self._update_cursor()
            return
        if self._pressed is not None and not self._dragging:
            d = pos - self._pressed[1]
            if np.hypot(d.x(), d.y()) >= DRAG_PIXELS:
                start = self._pressed[0]
                self._pressed = None
                if not self._begin_drag(start.x(), start.y()):
                    return
                self._pressed = (start, pos)
                self._dragging = True
        if self._dragging:
            snap = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
            self._last = (x, y)
            try:
                m.drag.to(x, y, snap=snap)
            except Exception:  # noqa: BLE001 - a frame the core cannot make: keep showing the last one
                pass
        elif self._pressed is None:
            try:
                m.picking.hover_at(x, y, self.tolerance())
            except Exception:  # noqa: BLE001 - nothing to highlight there
                m.picking.clear_hover()
        self._update_cursor()

    def _begin_drag(self, x: float, y: float) -> bool:
        """Start turning what a press at (x, y) turns; with no joint selected, the joint nearest to the press is
        picked first. A refusal (nothing there, a loop, a corner) is said in the status bar: no box."""
        m = self.model
        try:
            if m.selection is None:
                m.picking.select(x, y)
            m.drag.begin(x, y)
        except Exception as err:  # noqa: BLE001 - a remark, never a crash
            self.notice.emit(_message(err))
            return False
        m.picking.clear_hover()  # the radius under the cursor is not followed during a drag
        return True

    def _update_cursor(self) -> None:
        """The mouse cursor says what a press would do: pick a joint, turn a fragment, add a vertex, pan."""
        m = self.model
        if self._panning is not None or self._space:
            return
        if m.mode is Mode.DRAW:
            shape = Qt.CursorShape.CrossCursor
        elif self._dragging:
            shape = Qt.CursorShape.ClosedHandCursor
        elif m.hover is not None and m.hover.refusal:
            shape = Qt.CursorShape.ForbiddenCursor
        elif m.hover is not None and m.hover.joint_point is not None:
            shape = Qt.CursorShape.PointingHandCursor
        elif m.hover is not None and m.hover.cut is not None:
            shape = Qt.CursorShape.OpenHandCursor
        else:
            shape = Qt.CursorShape.ArrowCursor
        if self.viewport().cursor().shape() != shape:
            self.viewport().setCursor(shape)

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:
        pos, x, y = self._scene_xy(event)
        if self._panning is not None and event.button() in (Qt.MouseButton.MiddleButton, Qt.MouseButton.LeftButton):
            self._panning = None
            self.viewport().unsetCursor()
            return
        if event.button() == Qt.MouseButton.LeftButton and self.chain_input.release(x, y, event.modifiers()):
            return
        if event.button() != Qt.MouseButton.LeftButton or self._pressed is None:
            return
        pressed, self._pressed = self._pressed, None
        if self._dragging:
            self._dragging = False
            snap = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
            try:
                self.model.drag.to(x, y, snap=snap)
            except Exception:  # noqa: BLE001 - release at the last angle the core could make
                pass
            rotation = self.model.drag.finish()
            if rotation is not None:
                self.rotation_requested.emit(rotation)
            return
        try:
            selection = self.model.picking.click_at(pressed[0].x(), pressed[0].y(), self.tolerance())
        except Exception as err:  # noqa: BLE001 - a message, never a crash
            self.failed.emit(_message(err))
            return
        if selection is None:
            self.notice.emit("nothing under the cursor: click on the figure, near its skeleton, to pick a joint")
        else:
            p = selection.point
            self.notice.emit(f"joint at ({p.x:.1f}, {p.y:.1f}), radius {p.r:.1f}: drag the figure to bend it")

    def mouseDoubleClickEvent(self, event: QMouseEvent) -> None:
        if self.model.mode is Mode.DRAW and event.button() == Qt.MouseButton.LeftButton:
            # the press of a double click has normally added this vertex already; add it if not
            _pos, x, y = self._scene_xy(event)
            pts = self.model.draft.points
            if not pts or np.hypot(pts[-1][0] - x, pts[-1][1] - y) * self.scale_factor() > 2.0:
                self.model.draft.add(x, y)
            self.close_polygon()
            event.accept()
            return
        super().mouseDoubleClickEvent(event)

    def leaveEvent(self, event) -> None:
        self.model.picking.clear_hover()
        super().leaveEvent(event)

    # ---------------------------------------------------------------------- keys
    def keyPressEvent(self, event: QKeyEvent) -> None:
        key = event.key()
        m = self.model
        if self.chain_input.key(key, True):
            pass
        elif key == Qt.Key.Key_Shift and self._dragging and self._last is not None:
            self._redrag(snap=True)  # snap at once, without waiting for the mouse to move
        elif key == Qt.Key.Key_Space and not event.isAutoRepeat():
            self._space = True
            self.viewport().setCursor(Qt.CursorShape.OpenHandCursor)
        elif key == Qt.Key.Key_Escape:
            if self._dragging or m.preview is not None:
                self._dragging = False
                self._pressed = None
                m.drag.cancel()
            elif m.mode is Mode.DRAW:
                m.draft.discard()
            else:
                m.picking.clear()
        elif m.mode is Mode.DRAW and key == Qt.Key.Key_Backspace:
            m.draft.pop()
        elif m.mode is Mode.DRAW and key in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
            self.close_polygon()
        else:
            super().keyPressEvent(event)
            return
        event.accept()

    def _redrag(self, *, snap: bool) -> None:
        try:
            self.model.drag.to(*self._last, snap=snap)
        except Exception:  # noqa: BLE001 - keep the last frame
            pass

    def keyReleaseEvent(self, event: QKeyEvent) -> None:
        if self.chain_input.key(event.key(), False):
            event.accept()
            return
        if event.key() == Qt.Key.Key_Shift and self._dragging and self._last is not None:
            self._redrag(snap=False)
            event.accept()
            return
        if event.key() == Qt.Key.Key_Space and not event.isAutoRepeat():
            self._space = False
            self._panning = None
            self.viewport().unsetCursor()
            event.accept()
            return
        super().keyReleaseEvent(event)

    def close_polygon(self) -> None:
        """Close the polygon being drawn and hand it to the window (at least three vertices)."""
        if len(self.model.draft.points) < 3:
            self.failed.emit("a polygon needs at least three vertices: click to add more, Escape discards")
            return
        self.polygon_closed.emit(self.model.draft.take())


__all__ = ["DRAG_PIXELS", "MAX_SCALE", "MIN_SCALE", "PICK_PIXELS", "SHEET_LIMITS", "ZOOM_STEP", "Canvas"]


def _message(err: BaseException) -> str:
    """One line for the user: the core's message, or the kind of an unexpected error."""
    if isinstance(err, MedialEditError):
        return " ".join(str(err).split()) or type(err).__name__
    return f"internal error {type(err).__name__}: {' '.join(str(err).split())}"
