"""Turning the core's data into Qt drawing objects: painter paths of figures, line lists of skeleton edges
coloured by radius, pixmaps of images. Display only: no geometry is decided here.

Scene coordinates are image coordinates (x = column, y = row, pixel centres at integers), so a pixel (r, c)
covers the square [c - 0.5, c + 0.5] x [r - 0.5, r + 0.5].
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QLineF, QPointF, Qt
from PySide6.QtGui import QColor, QImage, QPainterPath, QPixmap, QPolygonF

from medialedit.core.raster import border_colour

# A bright ramp (blue -> cyan -> green -> yellow -> orange) for the radius of skeleton points: readable on black
# figures, and on light ones thanks to a dark halo under the lines.
_RAMP = np.array([[70, 140, 255], [0, 215, 230], [80, 225, 70], [255, 220, 0], [255, 110, 30]], dtype=float)
RADIUS_BINS = 12


def ring_polygon(ring: np.ndarray) -> QPolygonF:
    """A closed ``QPolygonF`` of an (N, 2) ring (first point not repeated)."""
    pts = [QPointF(float(x), float(y)) for x, y in ring]
    if pts:
        pts.append(pts[0])
    return QPolygonF(pts)


def geometry_path(geom) -> QPainterPath:
    """A painter path (odd-even fill) of a shapely Polygon / MultiPolygon / LinearRing-bearing geometry."""
    path = QPainterPath()
    path.setFillRule(Qt.FillRule.OddEvenFill)
    if geom is None or geom.is_empty:
        return path
    for poly in getattr(geom, "geoms", [geom]):
        if poly.geom_type != "Polygon":
            continue
        for ring in [poly.exterior, *poly.interiors]:
            coords = np.asarray(ring.coords)[:-1, :2]
            if len(coords) >= 3:
                path.addPolygon(ring_polygon(coords))
                path.closeSubpath()
    return path


def radius_colour(t: float) -> QColor:
    """The ramp colour at ``t`` in [0, 1]."""
    t = min(1.0, max(0.0, float(t))) * (len(_RAMP) - 1)
    i = min(int(t), len(_RAMP) - 2)
    c = _RAMP[i] + (t - i) * (_RAMP[i + 1] - _RAMP[i])
    return QColor(int(c[0]), int(c[1]), int(c[2]))


def edge_segments(skeleton, edges: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The straight pieces between consecutive samples of the given edges: (K, 4) rows (x0, y0, x1, y1) and the
    mean radius of each piece (K,)."""
    offsets = np.asarray(skeleton.edge_offsets)
    points = np.asarray(skeleton.points)
    chunks, radii = [], []
    for e in np.asarray(edges, dtype=int):
        seg = points[offsets[e] : offsets[e + 1]]
        if len(seg) < 2:
            continue
        chunks.append(np.hstack([seg[:-1, :2], seg[1:, :2]]))
        radii.append(0.5 * (seg[:-1, 2] + seg[1:, 2]))
    if not chunks:
        return np.zeros((0, 4)), np.zeros(0)
    return np.vstack(chunks), np.concatenate(radii)


def binned_lines(segments: np.ndarray, radii: np.ndarray, r_max: float) -> list[tuple[int, list[QLineF]]]:
    """Group segments into :data:`RADIUS_BINS` bins of radius (0 .. ``r_max``): [(bin, lines)]."""
    if len(segments) == 0:
        return []
    scale = RADIUS_BINS / max(r_max, 1e-9)
    bins = np.clip((radii * scale).astype(int), 0, RADIUS_BINS - 1)
    out = []
    for b in np.unique(bins):
        rows = segments[bins == b]
        out.append((int(b), [QLineF(a, c, d, e) for a, c, d, e in rows.tolist()]))
    return out


def lines_of(segments: np.ndarray) -> list[QLineF]:
    return [QLineF(a, b, c, d) for a, b, c, d in np.asarray(segments).tolist()]


def rgba_pixmap(rgba: np.ndarray) -> QPixmap:
    """A pixmap of an (H, W, 4) uint8 straight-alpha image (the data is copied)."""
    rgba = np.ascontiguousarray(rgba, dtype=np.uint8)
    h, w = rgba.shape[:2]
    image = QImage(rgba.data, w, h, 4 * w, QImage.Format.Format_RGBA8888)
    return QPixmap.fromImage(image.copy())


def background_colour(rgba: np.ndarray) -> QColor:
    """The median colour of the image's border pixels: what shows where a moving piece leaves the picture
    during a drag (display only; the applied result comes from the core's render)."""
    c = np.round(border_colour(rgba)).astype(int)
    return QColor(int(c[0]), int(c[1]), int(c[2]), int(c[3]))
