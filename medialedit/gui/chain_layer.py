"""The overlay's drawing of a bend or a reach in progress: the picture's pieces moved, the core's outline, the
chain of joints.

Display only: the pieces (the rest, every link, every joint disk, the tip) and their rigid motions come from the
core (``ChainCut`` and ``ChainCut.frames``); each piece of the picture is drawn clipped to its place and moved
by its motion, without the blending inside the disks that the applied result has (that is the core's render).
The painter paths of the pieces are made once per chain; a frame builds only the preview figure's path.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QPainter, QPainterPath, QTransform
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient

from medialedit.gui import drawing
from medialedit.gui.layers import cosmetic, draw_handles

if TYPE_CHECKING:
    from medialedit.core.deform.chain import ChainCut
    from medialedit.gui.layers import OverlayLayer

PREVIEW_OUTLINE = QColor(255, 40, 40)
CHAIN_LINE = QColor(255, 220, 0)
JOINT_FILL = QColor(230, 30, 30)


def union_path(*geoms: BaseGeometry) -> QPainterPath:
    """One painter path covering the union of ``geoms``' polygons: each ring oriented (exteriors one way, holes
    the other) under the non-zero winding rule, so overlapping pieces fill once and holes stay open."""
    path = QPainterPath()
    path.setFillRule(Qt.FillRule.WindingFill)
    for geom in geoms:
        for poly in getattr(geom, "geoms", [geom]):
            if poly.geom_type != "Polygon" or poly.is_empty:
                continue
            poly = orient(poly, 1.0)
            for ring in [poly.exterior, *poly.interiors]:
                coords = np.asarray(ring.coords)[:-1, :2]
                if len(coords) >= 3:
                    path.addPolygon(drawing.ring_polygon(coords))
                    path.closeSubpath()
    return path


class _ChainPaths:
    """The painter paths of one chain's pieces: the moving part, the first disk, and per frame G_1 .. G_n the
    piece it moves (a link with its far disk; the tip for the last)."""

    def __init__(self, chain: ChainCut) -> None:
        self.chain = chain
        self.moving = drawing.geometry_path(chain.moving)
        self.first_disk = drawing.geometry_path(chain.disks[0])
        pieces = [union_path(link, d) for link, d in zip(chain.links, chain.disks[1:], strict=True)]
        self.pieces = [*pieces, drawing.geometry_path(chain.tip)]


_CACHE: list[_ChainPaths | None] = [None]  # the chain drawn last (one drag at a time, on the UI thread)


def chain_paths(chain: ChainCut) -> _ChainPaths:
    """The paths of ``chain``'s pieces, made once while it is the one drawn."""
    entry = _CACHE[0]
    if entry is None or entry.chain is not chain:
        entry = _ChainPaths(chain)
        _CACHE[0] = entry
    return entry


def affine_transform(m: np.ndarray, t: np.ndarray) -> QTransform:
    """The Qt transform of the plane map x -> M x + t (scene = image coordinates)."""
    return QTransform(float(m[0, 0]), float(m[1, 0]), float(m[0, 1]), float(m[1, 1]), float(t[0]), float(t[1]))


def draw_chain(overlay: OverlayLayer, painter: QPainter) -> None:
    """Draw the model's bend or reach in progress on ``overlay``'s painter."""
    p = overlay.model.chain.preview
    if p is None:
        return
    chain = p.chain
    frames = chain.frames(p.angles)
    if overlay.show_image and overlay.pixmap is not None:
        _draw_pieces(overlay, painter, chain_paths(chain), frames)
    painter.setBrush(Qt.BrushStyle.NoBrush)
    painter.setPen(cosmetic(PREVIEW_OUTLINE, 1.0))  # a one-pixel cosmetic pen: the painter's hairline path
    painter.drawPath(drawing.geometry_path(p.figure))
    centres = np.array([m @ c + t for (m, t), c in zip(frames, chain.centres, strict=False)])
    if p.kind == "reach":  # and the limb's end, where the tip's motion takes it
        m, t = frames[-1]
        centres = np.vstack([centres, m @ np.asarray(p.cut.end, dtype=float) + t])
    painter.setPen(cosmetic(CHAIN_LINE, 2.0))
    painter.drawPolyline([QPointF(float(x), float(y)) for x, y in centres])
    handles = centres if len(centres) <= 3 else centres[[0, -1]]
    draw_handles(painter, handles, 9.0, cosmetic(QColor(0, 0, 0), 1.5), QBrush(JOINT_FILL))
    if len(centres) > 3:
        draw_handles(painter, centres[1:-1], 5.0, cosmetic(QColor(0, 0, 0), 1.0), QBrush(CHAIN_LINE))


def _draw_pieces(overlay: OverlayLayer, painter: QPainter, paths: _ChainPaths, frames) -> None:
    """The old moving part filled with the background, the first disk laid back, each piece moved."""
    pixmap = overlay.pixmap
    bounds = QRectF(-0.5, -0.5, pixmap.width(), pixmap.height())
    painter.save()
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, False)
    painter.setPen(Qt.PenStyle.NoPen)
    painter.setBrush(QBrush(overlay.background))
    painter.drawPath(paths.moving)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    _draw_clipped(painter, pixmap, paths.first_disk, bounds)
    painter.restore()
    for path, (m, t) in zip(paths.pieces, frames[1:], strict=True):
        painter.save()
        painter.setTransform(affine_transform(m, t), True)
        _draw_clipped(painter, pixmap, path, bounds)
        painter.restore()


def _draw_clipped(painter: QPainter, pixmap, path: QPainterPath, bounds: QRectF) -> None:
    """The part of ``pixmap`` under ``path`` (source coordinates), through the painter's transform."""
    src = path.boundingRect().adjusted(-1, -1, 1, 1).intersected(bounds)
    if src.isEmpty():
        return
    painter.setClipPath(path)
    painter.drawPixmap(src, pixmap, src.translated(0.5, 0.5))


__all__ = ["affine_transform", "chain_paths", "draw_chain"]
