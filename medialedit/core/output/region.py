"""Windows of the picture and polygon fills inside them: what rendering touches, and nothing more.

A :class:`Box` is a window of whole pixels (x = column, y = row, pixel centres at integers; ends exclusive).
Figures are rasterized with Pillow's polygon fill inside a box, so the cost follows the box and the outline,
not the image; :func:`figure_raster` makes the fill exact (pixel centres in the closed figure) by testing only
the pixels within 2 px of the outline.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from scipy import ndimage
from shapely.geometry.base import BaseGeometry

from medialedit.core.shape import polygonal_part

#: Sub-samples per pixel side for antialiased edges.
SUPERSAMPLE = 4
#: The changed region is grown by this many pixels (the soft edge of what moved).
GROW = 2


@dataclass(frozen=True)
class Box:
    """A window of pixels: columns x0 <= x < x1, rows y0 <= y < y1."""

    x0: int
    y0: int
    x1: int
    y1: int

    @property
    def width(self) -> int:
        return max(0, self.x1 - self.x0)

    @property
    def height(self) -> int:
        return max(0, self.y1 - self.y0)

    @property
    def empty(self) -> bool:
        return self.width == 0 or self.height == 0

    @property
    def slices(self) -> tuple[slice, slice]:
        """(rows, columns) to index an (H, W, ...) array with."""
        return slice(self.y0, self.y1), slice(self.x0, self.x1)

    def grow(self, n: int, size: tuple[int, int]) -> Box:
        """The box grown by ``n`` px on every side, clipped to an image of ``size`` (width, height)."""
        w, h = size
        return Box(max(0, self.x0 - n), max(0, self.y0 - n), min(w, self.x1 + n), min(h, self.y1 + n))

    def union(self, other: Box | None) -> Box:
        if other is None or other.empty:
            return self
        if self.empty:
            return other
        return Box(min(self.x0, other.x0), min(self.y0, other.y0), max(self.x1, other.x1), max(self.y1, other.y1))

    def intersection(self, other: Box) -> Box:
        x0, y0 = max(self.x0, other.x0), max(self.y0, other.y0)
        return Box(x0, y0, max(x0, min(self.x1, other.x1)), max(y0, min(self.y1, other.y1)))

    def as_tuple(self) -> tuple[int, int, int, int]:
        return (self.x0, self.y0, self.x1, self.y1)

    @classmethod
    def around(cls, bounds: tuple[float, float, float, float], margin: int, size: tuple[int, int]) -> Box:
        """The pixels within ``margin`` px of the (minx, miny, maxx, maxy) ``bounds``, inside ``size``."""
        w, h = size
        minx, miny, maxx, maxy = bounds
        if not all(math.isfinite(v) for v in bounds):
            return cls(0, 0, 0, 0)
        return cls(
            max(0, math.floor(minx) - margin),
            max(0, math.floor(miny) - margin),
            min(w, math.ceil(maxx) + margin + 1),
            min(h, math.ceil(maxy) + margin + 1),
        )


def disk_structure(radius: int = GROW) -> np.ndarray:
    """The pixels within ``radius`` px (Euclidean) of the centre, as a structuring element."""
    r = int(radius)
    yy, xx = np.mgrid[-r : r + 1, -r : r + 1]
    return xx * xx + yy * yy <= r * r


def grow(mask: np.ndarray, radius: int = GROW) -> np.ndarray:
    """``mask`` (h, w) bool dilated by a disk of ``radius`` px (as ``binary_dilation`` with
    :func:`disk_structure`, by shifted copies: a few passes over the array)."""
    m = np.asarray(mask, dtype=bool)
    out = m.copy()
    if radius <= 0 or not m.any():
        return out
    h, w = m.shape
    # for each row offset dy, the row-dilated mask by the widest dx the disk allows there
    rows = {}
    for dy in range(-radius, radius + 1):
        half = int(np.floor(np.sqrt(radius * radius - dy * dy)))
        if half not in rows:
            r = m.copy()
            for dx in range(1, half + 1):
                r[:, dx:] |= m[:, :-dx] if dx < w else False
                r[:, :-dx] |= m[:, dx:] if dx < w else False
            rows[half] = r
        r = rows[half]
        if dy > 0 and dy < h:
            out[dy:] |= r[:-dy]
        elif dy < 0 and -dy < h:
            out[:dy] |= r[-dy:]
        elif dy == 0:
            out |= r
    return out


def _polygons(geom: BaseGeometry) -> list[BaseGeometry]:
    parts = shapely.get_parts(polygonal_part(geom))
    # parts surrounding others through their holes are larger: draw them first, islands after
    return sorted((p for p in parts if not p.is_empty), key=lambda p: -p.area)


class _Canvas:
    """An (h, w) uint8 array and a Pillow image drawing straight into its memory (no copy out), or, where Pillow
    would not share it, an image whose pixels are copied out at the end."""

    def __init__(self, w: int, h: int) -> None:
        from PIL import Image, ImageDraw

        self.array = np.zeros((h, w), dtype=np.uint8)
        image = Image.frombuffer("L", (w, h), self.array, "raw", "L", 0, 1)
        image.readonly = 0  # draw into the array's memory (it is ours and writable)
        image.putpixel((0, 0), 1)
        self.shared = bool(self.array[0, 0] == 1)
        image.putpixel((0, 0), 0)
        if not self.shared:
            image = Image.new("L", (w, h), 0)
        self.image = image
        self.draw = ImageDraw.Draw(image)

    def mask(self) -> np.ndarray:
        """The drawn pixels (nonzero) as (h, w) bool."""
        if self.shared:
            return self.array.view(bool)
        return np.asarray(self.image, dtype=np.uint8).astype(bool)


def fill_polygons(geom: BaseGeometry | None, box: Box, *, outline: int = 0) -> np.ndarray | tuple:
    """(h, w) bool of ``box``: the pixels Pillow's polygon fill puts in ``geom`` (exact away from the outline).

    With ``outline`` > 0, also returns the pixels within about ``outline`` / 2 px of the outline (a line of
    that width drawn along every ring), as ``(inside, band)``.
    """
    h, w = box.height, box.width
    if geom is None or geom.is_empty or box.empty:
        inside = np.zeros((h, w), dtype=bool)
        return (inside, inside.copy()) if outline else inside
    fill = _Canvas(w, h)
    edge = _Canvas(w, h) if outline else None
    origin = np.array([box.x0, box.y0], dtype=float)
    for part in _polygons(geom):
        for k, ring in enumerate([part.exterior, *part.interiors]):
            xy = (np.asarray(ring.coords) - origin).ravel().tolist()
            fill.draw.polygon(xy, fill=1 if k == 0 else 0)
            if edge is not None:
                edge.draw.line(xy, fill=1, width=outline)
    if edge is not None:
        return fill.mask(), edge.mask()
    return fill.mask()


def figure_raster(figure: BaseGeometry, shape: tuple[int, int], box: Box | None = None) -> np.ndarray:
    """Pixel centres in the closed ``figure``: (H, W) bool of the image, or (h, w) of ``box`` when given.

    Pillow's scanline fill classifies the pixels; those within 2 px of the outline, where a fill rule may
    differ from the exact predicate, are tested exactly with shapely.
    """
    h, w = shape
    window = Box(0, 0, w, h) if box is None else box
    inside, band = fill_polygons(figure, window, outline=5)
    rows, cols = np.nonzero(band)
    if rows.size:
        shapely.prepare(figure)
        inside[rows, cols] = shapely.intersects_xy(figure, cols + float(window.x0), rows + float(window.y0))
    return inside


def changed_region(parts: list[tuple[list[BaseGeometry], tuple[float, float], float]], box: Box) -> np.ndarray:
    """(h, w) bool of ``box``: the pixel centres within :data:`GROW` px (closed) of some part, exactly.

    Each part is (polygons, disk centre, disk radius): a rotation's turned part and its place before, and its
    joint disk. For each polygon, its buffers by :data:`GROW` px and by :data:`GROW` + 0.01 px (whose arcs are
    chords: the first lies inside the exact offset, the second around it) split the pixels: Pillow's fill of
    the wider buffer, away from its outline, is in the region; near that outline, a centre strictly inside the
    narrower buffer is in, one outside the wider is out, and the few in between are tested with shapely's
    exact distance. The disk is tested analytically (distance from its centre at most radius + :data:`GROW`).
    """
    region = np.zeros((box.height, box.width), dtype=bool)
    if box.empty:
        return region
    for geoms, centre, radius in parts:
        for geom in geoms:
            if geom is not None and not geom.is_empty:
                _offset_into(region, box, polygonal_part(geom))
        _disk_into(region, box, centre, radius + GROW)
    return region


def _offset_into(region: np.ndarray, box: Box, geom: BaseGeometry) -> None:
    """Set the pixels of ``region`` (of ``box``) whose centres lie within :data:`GROW` px of ``geom``."""
    narrow = geom.buffer(GROW, quad_segs=16)
    wide = geom.buffer(GROW + 0.01, quad_segs=16)  # chords at >= 2.0076 px: around the exact offset
    inside, band = fill_polygons(wide, box, outline=5)
    region |= inside & ~band
    rows, cols = np.nonzero(band)
    if not rows.size:
        return
    x, y = cols + float(box.x0), rows + float(box.y0)
    shapely.prepare(narrow)
    shapely.prepare(wide)
    sure = shapely.contains_xy(narrow, x, y)
    maybe = np.flatnonzero(~sure & shapely.intersects_xy(wide, x, y))
    if maybe.size:
        shapely.prepare(geom)
        sure[maybe] = shapely.dwithin(geom, shapely.points(x[maybe], y[maybe]), GROW)
    region[rows[sure], cols[sure]] = True


def _disk_into(region: np.ndarray, box: Box, centre: tuple[float, float], radius: float) -> None:
    """Set the pixels of ``region`` (of ``box``) whose centres lie in the closed disk."""
    cx, cy = centre
    sub = Box(math.floor(cx - radius), math.floor(cy - radius), math.ceil(cx + radius) + 1,
              math.ceil(cy + radius) + 1).intersection(box)
    if sub.empty:
        return
    yy, xx = np.ogrid[sub.y0 : sub.y1, sub.x0 : sub.x1]
    disk_px = (xx - cx) ** 2 + (yy - cy) ** 2 <= radius * radius
    region[sub.y0 - box.y0 : sub.y1 - box.y0, sub.x0 - box.x0 : sub.x1 - box.x0] |= disk_px


def coverage(
    figure: BaseGeometry, shape: tuple[int, int], inside: np.ndarray | None = None, box: Box | None = None
) -> np.ndarray:
    """The share of each pixel's square covered by the figure (4 x 4 sub-samples), computed only near the
    outline; (H, W) float of the image or (h, w) of ``box``; ``inside`` is :func:`figure_raster` if known."""
    h, w = shape
    window = Box(0, 0, w, h) if box is None else box
    if inside is None:
        inside = figure_raster(figure, shape, window)
    cov = inside.astype(float)
    band = ndimage.binary_dilation(inside, iterations=1) & ~ndimage.binary_erosion(inside, iterations=1)
    band |= ndimage.binary_dilation(band)  # pixels just outside the figure test but touched by the outline
    rows, cols = np.nonzero(band)
    if rows.size:
        n = SUPERSAMPLE
        off = (np.arange(n) + 0.5) / n - 0.5
        ox, oy = np.meshgrid(off, off)
        sx = cols[:, None] + window.x0 + ox.ravel()[None, :]
        sy = rows[:, None] + window.y0 + oy.ravel()[None, :]
        hit = shapely.contains_xy(figure, sx.ravel(), sy.ravel()).reshape(sx.shape)
        cov[rows, cols] = hit.mean(axis=1)
    return cov


__all__ = ["GROW", "Box", "changed_region", "coverage", "disk_structure", "figure_raster", "fill_polygons", "grow"]
