"""Turning the core's data into Qt drawing objects: painter paths of figures, line lists of skeleton edges
coloured by radius, pixmaps of images. Display only: no geometry is decided here.

Scene coordinates are image coordinates (x = column, y = row, pixel centres at integers), so a pixel (r, c)
covers the square [c - 0.5, c + 0.5] x [r - 0.5, r + 0.5].
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from PySide6.QtCore import QLineF, QPointF, Qt
from PySide6.QtGui import QColor, QImage, QPainterPath, QPixmap, QPolygonF

from medialedit.core.raster import border_colour

# A bright ramp (blue -> cyan -> green -> yellow -> orange) for the radius of skeleton points: readable on black
# figures, and on light ones thanks to a dark halo under the lines.
_RAMP = np.array([[70, 140, 255], [0, 215, 230], [80, 225, 70], [255, 220, 0], [255, 110, 30]], dtype=float)
RADIUS_BINS = 12


def _probe_storage() -> bool:
    """Whether ``QPolygonF.data()`` points at the polygon's own points (so that they can be written at once).

    Only reads: a polygon of two distinct points, and the 32 bytes at its ``data()`` compared with them."""
    try:
        import shiboken6

        probe = QPolygonF([QPointF(1.25, -2.5), QPointF(1234.5, 6.75)])
        seen = np.frombuffer(shiboken6.VoidPtr(probe.data(), 32, False), dtype=np.float64)
        return bool(np.array_equal(seen, [1.25, -2.5, 1234.5, 6.75]))
    except Exception:  # noqa: BLE001 - no such access in this binding: points one by one
        return False


_DIRECT = _probe_storage()


def ring_polygon(ring: np.ndarray) -> QPolygonF:
    """A closed ``QPolygonF`` of an (N, 2) ring (first point not repeated).

    The points are written into the polygon's storage in one copy where the binding allows it (a frame of a
    drag builds the preview's outline this way, 0.01 ms instead of about 1.5 ms for 1300 points)."""
    pts = np.asarray(ring, dtype=np.float64).reshape(-1, 2)
    if len(pts) == 0:
        return QPolygonF()
    closed = np.ascontiguousarray(np.vstack([pts, pts[:1]]))
    if _DIRECT:
        import shiboken6

        poly = QPolygonF()
        poly.resize(len(closed))
        np.frombuffer(shiboken6.VoidPtr(poly.data(), closed.nbytes, True), dtype=np.float64)[:] = closed.ravel()
        return poly
    return QPolygonF([QPointF(x, y) for x, y in closed.tolist()])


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


#: How far (screen pixels) a drawn polyline of :class:`Strokes` may stray from its pieces.
STROKE_TOLERANCE_PX = 0.25


class Strokes:
    """Line pieces (K, 4) rows (x0, y0, x1, y1), drawn as polylines: consecutive pieces that meet are joined, and
    each polyline is simplified to within :data:`STROKE_TOLERANCE_PX` screen pixels at the zoom it is drawn at
    (made once per power of two of the zoom). A big image's skeleton has thousands of pieces a pixel long; wide
    pens with round caps on each of them would cost a drag frame tens of milliseconds. Display only."""

    def __init__(self, chords: np.ndarray) -> None:
        self.chords = np.asarray(chords, dtype=float).reshape(-1, 4)
        self._runs = _runs(self.chords)
        self._drawn: dict[int, list[QPolygonF]] = {}

    def __len__(self) -> int:
        return len(self.chords)

    def polylines(self, scale: float) -> list[QPolygonF]:
        """The polylines to draw at ``scale`` screen pixels per image pixel."""
        level = int(math.floor(math.log2(max(scale, 1e-6))))
        drawn = self._drawn.get(level)
        if drawn is None:
            tolerance = STROKE_TOLERANCE_PX / 2.0**level
            drawn = [_polygon(shapely.simplify(shapely.linestrings(run), tolerance, preserve_topology=False))
                     if len(run) > 2 else _polygon(run) for run in self._runs]
            self._drawn[level] = drawn
        return drawn

    def draw(self, painter, scale: float) -> None:
        """Draw with the painter's pen."""
        for poly in self.polylines(scale):
            painter.drawPolyline(poly)


def _runs(chords: np.ndarray) -> list[np.ndarray]:
    """The points of the runs of consecutive pieces that meet (each piece's end is the next one's start)."""
    if len(chords) == 0:
        return []
    breaks = np.flatnonzero(np.any(chords[1:, :2] != chords[:-1, 2:], axis=1)) + 1
    runs = []
    for part in np.split(chords, breaks):
        runs.append(np.vstack([part[:, :2], part[-1:, 2:]]))
    return runs


def _polygon(points) -> QPolygonF:
    coords = np.asarray(getattr(points, "coords", points), dtype=float).reshape(-1, 2)
    return QPolygonF([QPointF(x, y) for x, y in coords.tolist()])


#: The QImage format of 8-bit pixels by their number of channels (RGBA is straight alpha).
IMAGE_FORMATS = {
    1: QImage.Format.Format_Grayscale8,
    3: QImage.Format.Format_RGB888,
    4: QImage.Format.Format_RGBA8888,
}


def qimage(pixels: np.ndarray) -> QImage:
    """A QImage over 8-bit pixels, without copying them: (H, W) grey as ``Format_Grayscale8``, (H, W, 3) RGB,
    (H, W, 4) straight-alpha RGBA. The image keeps a reference to the array, whose rows must be contiguous
    (a copy is made only when they are not)."""
    a = np.asarray(pixels)
    if a.dtype != np.uint8 or not (a.ndim == 2 or (a.ndim == 3 and a.shape[2] in (3, 4))):
        raise ValueError(f"no image format for pixels of shape {a.shape} and type {a.dtype}")
    if not a.flags.c_contiguous:
        a = np.ascontiguousarray(a)
    h, w = a.shape[:2]
    channels = 1 if a.ndim == 2 else int(a.shape[2])
    return QImage(a.data, w, h, int(a.strides[0]), IMAGE_FORMATS[channels])


def upload(image: QImage) -> QPixmap:
    """The pixmap of a whole image: the one full-size conversion the canvas makes, when a picture of another
    image is shown."""
    return QPixmap.fromImage(image)


def background_colour(pixels: np.ndarray) -> QColor:
    """The median colour of the border pixels of 8-bit grey, RGB or RGBA pixels: what shows where a moving
    piece leaves the picture during a drag (display only; the applied result comes from the core's render)."""
    c = np.round(np.atleast_1d(border_colour(pixels))).astype(int)
    if len(c) == 1:
        return QColor(int(c[0]), int(c[0]), int(c[0]))
    return QColor(int(c[0]), int(c[1]), int(c[2]), int(c[3]) if len(c) > 3 else 255)
