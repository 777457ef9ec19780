"""The canvas layers: graphics items that draw the model's image, figure, skeletons and circles, and the overlay
of what the user is doing (hover, selection, drag preview, polygon being drawn).

Every pen is cosmetic, so lines stay crisp and thin at any zoom; a cosmetic pen's width is in device pixels,
so widths are scaled by the device pixel ratio of what is painted on (:func:`cosmetic`), and lines keep their
on-screen width on a high-DPI screen. Handles are sized in (logical) screen pixels too. Scene coordinates are
image coordinates (pixel centres at integers).
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QLineF, QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QPainter, QPainterPath, QPen, QPixmap, QTransform
from PySide6.QtWidgets import QGraphicsItem

from medialedit.core.deform import Joint, fragment_segments
from medialedit.core.medial import Side, Skeleton, SkeletonPoint
from medialedit.gui import drawing
from medialedit.gui.model import ViewerModel
from medialedit.gui.state import Mode

SIDE_COLOURS = [
    QColor(230, 60, 60),
    QColor(40, 140, 230),
    QColor(40, 170, 80),
    QColor(220, 140, 20),
    QColor(160, 70, 200),
    QColor(0, 170, 170),
]
PRUNED_AWAY = QColor(235, 90, 40)
FULL_KEPT = QColor(120, 150, 200)
OUTLINE = QColor(200, 30, 30)
HOVER = QColor(255, 170, 0)
REFUSED = QColor(150, 150, 150)  # a joint that cannot bend (on a loop around a hole, a corner)
HALO = QColor(0, 0, 0, 110)


_PAINTING_RATIO = [1.0]  # the device pixel ratio of the layer being painted (painting is on the UI thread only)


def device_ratio(painter: QPainter) -> float:
    """The device pixel ratio of what ``painter`` paints on (1 when unknown)."""
    device = painter.device()
    try:
        return max(1.0, float(device.devicePixelRatioF())) if device is not None else 1.0
    except AttributeError:
        return 1.0


def cosmetic(
    colour: QColor, width: float = 1.0, style: Qt.PenStyle = Qt.PenStyle.SolidLine, ratio: float | None = None
) -> QPen:
    """A cosmetic pen ``width`` logical pixels wide on screen: scaled by ``ratio`` (by default the device pixel
    ratio of the layer being painted)."""
    pen = QPen(colour, width * (_PAINTING_RATIO[0] if ratio is None else ratio), style)
    pen.setCosmetic(True)
    pen.setCapStyle(Qt.PenCapStyle.RoundCap)
    pen.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
    return pen


def screen_scale(painter: QPainter) -> float:
    """Screen pixels per image pixel of the painter's current transform."""
    t = painter.worldTransform()
    return max(1e-9, float(np.hypot(t.m11(), t.m12())))


def draw_handles(painter: QPainter, points: np.ndarray, size_px: float, pen: QPen, brush: QBrush) -> None:
    """Squares of ``size_px`` screen pixels centred on ``points`` (N, 2)."""
    if len(points) == 0:
        return
    h = 0.5 * size_px / screen_scale(painter)
    painter.setPen(pen)
    painter.setBrush(brush)
    painter.drawRects([QRectF(x - h, y - h, 2 * h, 2 * h) for x, y in np.asarray(points).tolist()])


class _Layer(QGraphicsItem):
    """An item as large as the document, painted by :meth:`draw`."""

    def __init__(self, model: ViewerModel) -> None:
        super().__init__()
        self.model = model
        self._rect = QRectF()

    def set_rect(self, rect: QRectF) -> None:
        """The area the layer paints (the document's extent); its cached pixmap is painted afresh."""
        self.prepareGeometryChange()
        self._rect = QRectF(rect)
        # a device-coordinate cache made for the old rect would otherwise be stretched onto the new one
        mode = self.cacheMode()
        self.setCacheMode(QGraphicsItem.CacheMode.NoCache)
        self.setCacheMode(mode)
        self.update()

    def boundingRect(self) -> QRectF:  # noqa: D102
        return self._rect

    def paint(self, painter: QPainter, option, widget=None) -> None:  # noqa: D102
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        ratio = device_ratio(painter)
        if widget is not None:
            ratio = max(ratio, float(widget.devicePixelRatioF()))
        _PAINTING_RATIO[0] = ratio
        try:
            self.draw(painter)
        finally:
            _PAINTING_RATIO[0] = 1.0

    def draw(self, painter: QPainter) -> None:
        raise NotImplementedError


class SkeletonLayer(_Layer):
    """Skeleton edges. ``full=False``: the edges pruning keeps, coloured and widened by radius, with the graph
    vertices as handles. ``full=True``: every edge thin, the ones pruning removes in :data:`PRUNED_AWAY`."""

    def __init__(self, model: ViewerModel, *, full: bool) -> None:
        super().__init__(model)
        self.full = full
        self.kept: list[tuple[int, list[QLineF]]] = []
        self.removed: list[QLineF] = []
        self.kept_plain: list[QLineF] = []
        self.handles = np.zeros((0, 2))

    def rebuild(self) -> None:
        """Recompute the line lists from the model's skeleton and pruning."""
        self.kept, self.removed, self.kept_plain = [], [], []
        self.handles = np.zeros((0, 2))
        doc = self.model.document
        if doc is not None:
            sk = doc.skeleton
            shown = self.model.view.shown_edges
            n_edges = len(sk.edge_nodes)
            if len(shown) != n_edges:
                shown = np.ones(n_edges, dtype=bool)
            kept_edges = np.flatnonzero(shown)
            segs, radii = drawing.edge_segments(sk, kept_edges)
            r_max = float(np.max(sk.node_radius)) if len(sk.node_radius) else 1.0
            if self.full:
                self.kept_plain = drawing.lines_of(segs)
                rsegs, _ = drawing.edge_segments(sk, np.flatnonzero(~shown))
                self.removed = drawing.lines_of(rsegs)
            else:
                self.kept = drawing.binned_lines(segs, radii, r_max)
                # handles at the vertices of the shown graph: branch points and ends (degree != 2 there)
                ends = np.asarray(sk.edge_nodes)[kept_edges].ravel()
                degree = np.bincount(ends, minlength=len(sk.nodes))
                self.handles = np.asarray(sk.nodes)[(degree > 0) & (degree != 2)]
        self.update()

    def draw(self, painter: QPainter) -> None:
        if self.full:
            painter.setPen(cosmetic(FULL_KEPT, 1.0))
            painter.drawLines(self.kept_plain)
            painter.setPen(cosmetic(PRUNED_AWAY, 1.2))
            painter.drawLines(self.removed)
            return
        for b, lines in self.kept:
            t = (b + 0.5) / drawing.RADIUS_BINS
            painter.setPen(cosmetic(HALO, 3.5 + 3.0 * t))
            painter.drawLines(lines)
        for b, lines in self.kept:
            t = (b + 0.5) / drawing.RADIUS_BINS
            painter.setPen(cosmetic(drawing.radius_colour(t), 1.5 + 3.0 * t))
            painter.drawLines(lines)
        draw_handles(painter, self.handles, 6.0, cosmetic(QColor(20, 20, 20), 1.0), QBrush(QColor(255, 255, 255)))


class CirclesLayer(_Layer):
    """Inscribed circles of the pruned skeleton: at its vertices and at the samples of its edges, outlines only,
    so that their envelope (the figure, docs/method.md) shows."""

    def __init__(self, model: ViewerModel) -> None:
        super().__init__(model)
        self.circles = np.zeros((0, 3))
        self.vertex_circles = np.zeros((0, 3))

    def rebuild(self) -> None:
        doc = self.model.document
        self.circles = np.zeros((0, 3))
        self.vertex_circles = np.zeros((0, 3))
        if doc is not None:
            sk = doc.skeleton
            shown = self.model.view.shown_edges
            if len(shown) == len(sk.edge_nodes) and shown.any():
                offsets = np.asarray(sk.edge_offsets)
                points = np.asarray(sk.points)
                rows = [points[offsets[e] : offsets[e + 1]] for e in np.flatnonzero(shown)]
                xyr = np.vstack(rows)
                self.circles = xyr[xyr[:, 2] > 0.5]
                nodes = np.unique(np.asarray(sk.edge_nodes)[shown].ravel())
                vxyr = np.column_stack([np.asarray(sk.nodes)[nodes], np.asarray(sk.node_radius)[nodes]])
                self.vertex_circles = vxyr[vxyr[:, 2] > 0.5]
        self.update()

    def draw(self, painter: QPainter) -> None:
        painter.setBrush(Qt.BrushStyle.NoBrush)
        painter.setPen(cosmetic(QColor(60, 150, 255, 70), 1.0))
        for x, y, r in self.circles.tolist():
            painter.drawEllipse(QPointF(x, y), r, r)
        painter.setPen(cosmetic(QColor(60, 150, 255, 200), 1.0))
        for x, y, r in self.vertex_circles.tolist():
            painter.drawEllipse(QPointF(x, y), r, r)


class OverlayLayer(_Layer):
    """What the user is doing: the joint under the cursor, the selection with its sides, the fragment that would
    turn, the drag preview (image piece and outline), the polygon being drawn."""

    def __init__(self, model: ViewerModel) -> None:
        super().__init__(model)
        self.pixmap: QPixmap | None = None
        self.background = QColor(255, 255, 255)
        self.show_image = True
        self.side_lines: list[drawing.Strokes] = []
        self._paths: dict[int, tuple[object, QPainterPath]] = {}

    def set_image(self, pixmap: QPixmap | None, background: QColor) -> None:
        self.pixmap = pixmap
        self.background = background

    def rebuild_selection(self) -> None:
        """Line lists of each side's fragment of the skeleton (the core's polyline of it), as pruning shows it."""
        sel, doc = self.model.selection, self.model.document
        self.side_lines = []
        if sel is not None and doc is not None:
            shown = self.model.view.shown()
            self.side_lines = [side_lines(doc.skeleton, sel.point, side, shown) for side in sel.sides]
        self.update()

    def _path(self, geom) -> QPainterPath:
        """The painter path of ``geom``, cached while that very object lives (the entry keeps it alive, so that
        its id cannot be reused by another geometry)."""
        entry = self._paths.get(id(geom))
        if entry is None or entry[0] is not geom:
            if len(self._paths) > 32:
                self._paths.clear()
            entry = (geom, drawing.geometry_path(geom))
            self._paths[id(geom)] = entry
        return entry[1]

    def draw(self, painter: QPainter) -> None:
        m = self.model
        if m.mode is Mode.DRAW:
            self._draw_polygon(painter)
            return
        if m.chain.preview is not None:  # a bend or a reach in progress (imported here: it draws with this module)
            from medialedit.gui.chain_layer import draw_chain

            return draw_chain(self, painter)
        if m.preview is not None:
            self._draw_preview(painter)
        elif m.hover is not None and m.hover.cut is not None:
            colour = QColor(self._side_colour())
            colour.setAlpha(60)
            painter.setPen(cosmetic(self._side_colour(), 1.5, Qt.PenStyle.DashLine))
            painter.setBrush(QBrush(colour))
            painter.drawPath(self._path(m.hover.cut.moving))
        if m.selection is not None:
            sel = m.selection
            for i, lines in enumerate(self.side_lines):
                if m.preview is not None and not self._is_preview_side(sel.sides[i]):
                    continue
                painter.save()
                if m.preview is not None:  # the fragment's skeleton turns with it (display only)
                    cx, cy = m.preview.cut.centre
                    painter.setTransform(preview_transform(float(cx), float(cy), m.preview.angle), True)
                colour = QColor(SIDE_COLOURS[i % len(SIDE_COLOURS)])
                scale = screen_scale(painter)
                if i == sel.side_index:  # the side that turns: bold
                    painter.setPen(cosmetic(HALO, 6.0))
                    lines.draw(painter, scale)
                    painter.setPen(cosmetic(colour, 4.0))
                else:  # the others: thin, over the radius colours
                    colour.setAlpha(210)
                    painter.setPen(cosmetic(colour, 1.5, Qt.PenStyle.DashLine))
                lines.draw(painter, scale)
                painter.restore()
            joint = self.shown_joint()
            p = joint.point
            self._draw_joint(painter, p.x, p.y, p.r, QColor(230, 30, 30), joint.side.tangents)
        if m.hover is not None and m.hover.joint_point is not None and m.preview is None:
            p = m.hover.joint_point
            colour = REFUSED if m.hover.joint is not None and m.hover.joint.refusal else HOVER
            self._draw_joint(painter, p.x, p.y, p.r, colour, p.tangents)

    def shown_joint(self) -> Joint:
        """The joint drawn as selected: the one the core cuts at for the drag in progress, or for a press under
        the cursor, else the selection's (the model keeps it equal to the core's ``resolve_joint``)."""
        m = self.model
        if m.preview is not None:
            return m.preview.cut.joint
        if m.hover is not None and m.hover.cut is not None:
            return m.hover.cut.joint
        return m.selection.joint

    def _is_preview_side(self, side: Side) -> bool:
        s = self.model.preview.cut.joint.side
        return side.edge == s.edge and side.towards == s.towards  # (the preview's joint may be another point)

    def _side_colour(self) -> QColor:
        sel = self.model.selection
        hov = self.model.hover
        if sel is None or hov is None or hov.cut is None:
            return SIDE_COLOURS[0]
        side = hov.cut.joint.side
        for i, s in enumerate(sel.sides):
            if s.edge == side.edge and s.towards == side.towards:
                return SIDE_COLOURS[i % len(SIDE_COLOURS)]
        return SIDE_COLOURS[0]

    def _draw_joint(self, painter: QPainter, x: float, y: float, r: float, colour: QColor, tangents) -> None:
        fill = QColor(colour)
        fill.setAlpha(40)
        painter.setPen(cosmetic(colour, 2.0))
        painter.setBrush(QBrush(fill))
        painter.drawEllipse(QPointF(x, y), r, r)
        painter.setPen(cosmetic(colour, 1.0, Qt.PenStyle.DashLine))
        for tx, ty in np.asarray(tangents).reshape(-1, 2).tolist():
            painter.drawLine(QLineF(x, y, tx, ty))
        draw_handles(painter, np.array([[x, y]]), 9.0, cosmetic(QColor(0, 0, 0), 1.5), QBrush(colour))

    def _draw_preview(self, painter: QPainter) -> None:
        p = self.model.preview
        cut = p.cut
        cx, cy = float(cut.centre[0]), float(cut.centre[1])
        moving = self._path(cut.moving)
        if self.show_image and self.pixmap is not None:
            # display only: the old piece is painted over with the background, the joint's disk laid back, and
            # the piece of the picture drawn turned (the applied result is the core's render)
            painter.save()
            painter.setRenderHint(QPainter.RenderHint.Antialiasing, False)  # a fill under the moving piece
            painter.setPen(Qt.PenStyle.NoPen)
            painter.setBrush(QBrush(self.background))
            painter.drawPath(moving)
            painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
            painter.setClipPath(self._path(cut.disk))
            painter.drawPixmap(QPointF(-0.5, -0.5), self.pixmap)
            painter.restore()
            painter.save()
            painter.setTransform(preview_transform(cx, cy, p.angle), True)
            painter.setClipPath(moving)
            src = (
                moving.boundingRect()
                .adjusted(-1, -1, 1, 1)
                .intersected(QRectF(-0.5, -0.5, self.pixmap.width(), self.pixmap.height()))
            )
            painter.drawPixmap(src, self.pixmap, src.translated(0.5, 0.5))
            painter.restore()
        # the core's preview figure; a one-pixel cosmetic pen is the painter's fast (hairline) path
        painter.setBrush(Qt.BrushStyle.NoBrush)
        painter.setPen(cosmetic(QColor(255, 40, 40), 1.0))
        painter.drawPath(self._path(p.figure))
        draw_handles(painter, np.array([[cx, cy]]), 9.0, cosmetic(QColor(0, 0, 0), 1.5), QBrush(QColor(230, 30, 30)))

    def _draw_polygon(self, painter: QPainter) -> None:
        pts = list(self.model.draft.points)
        if not pts:
            return
        painter.setBrush(Qt.BrushStyle.NoBrush)
        painter.setPen(cosmetic(QColor(20, 120, 220), 2.0))
        painter.drawPolyline([QPointF(x, y) for x, y in pts])
        if self.model.draft.cursor is not None:
            painter.setPen(cosmetic(QColor(20, 120, 220), 1.0, Qt.PenStyle.DashLine))
            cx, cy = self.model.draft.cursor
            painter.drawLine(QLineF(pts[-1][0], pts[-1][1], cx, cy))
            painter.drawLine(QLineF(cx, cy, pts[0][0], pts[0][1]))
        draw_handles(painter, np.array(pts), 7.0, cosmetic(QColor(0, 0, 0), 1.0), QBrush(QColor(20, 120, 220)))


def preview_transform(cx: float, cy: float, angle: float) -> QTransform:
    """The display transform turning the scene by ``angle`` degrees counter-clockwise on screen about (cx, cy).

    Qt's ``rotate`` turns clockwise on a y-down screen for positive degrees, hence the minus sign.
    """
    t = QTransform()
    t.translate(cx, cy)
    t.rotate(-angle)
    t.translate(-cx, -cy)
    return t


def side_lines(skeleton: Skeleton, point: SkeletonPoint, side: Side, shown: np.ndarray | None) -> drawing.Strokes:
    """The lines of ``side``'s fragment beyond ``point`` (the core's :func:`fragment_segments`), without the
    chords of the whole edges that pruning hides (``shown``: the shown edges, None for all)."""
    a, b, _returned = fragment_segments(skeleton, point, side)
    chords = np.hstack([a, b])
    if shown is not None and len(chords):
        walk = skeleton.walk(point, side)
        hidden = [e for e in np.asarray(walk.edges, dtype=int).tolist() if e != walk.partial_edge and not shown[e]]
        if hidden:
            segs, _ = drawing.edge_segments(skeleton, np.array(hidden, dtype=int))
            drop = {tuple(row) for row in segs.tolist()}  # the very sample coordinates, so exact matches
            chords = chords[[tuple(row) not in drop for row in chords.tolist()]]
    return drawing.Strokes(chords)
