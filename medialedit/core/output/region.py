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
    would not share it, an image whose pixels are copied out at the end. With ``array`` (h, w) uint8, C-contiguous,
    the drawing goes into that array (copied in and out if Pillow would not share it)."""

    def __init__(self, w: int, h: int, array: np.ndarray | None = None) -> None:
        from PIL import Image, ImageDraw

        self.array = np.zeros((h, w), dtype=np.uint8) if array is None else array
        image = Image.frombuffer("L", (w, h), self.array, "raw", "L", 0, 1)
        image.readonly = 0  # draw into the array's memory (it is ours and writable)
        first = int(self.array[0, 0])
        image.putpixel((0, 0), 1 if first != 1 else 2)
        self.shared = bool(self.array[0, 0] != first)
        self.array[0, 0] = first
        if not self.shared:
            image = Image.frombuffer("L", (w, h), self.array.tobytes(), "raw", "L", 0, 1).copy()
        self.image = image
        self.draw = ImageDraw.Draw(image)

    def mask(self) -> np.ndarray:
        """The drawn pixels (nonzero) as (h, w) bool (with ``array``: that array's memory, when shared)."""
        if self.shared:
            return self.array.view(bool)
        self.array[...] = np.asarray(self.image, dtype=np.uint8) != 0
        return self.array.view(bool)


def nonzero(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rows, columns) of the True pixels of (h, w) ``mask``, as ``np.nonzero`` (row-major order), by one flat
    scan: several times faster than ``np.nonzero`` on a large, sparse mask."""
    m = np.asarray(mask, dtype=bool)
    flat = np.flatnonzero(m)
    return np.divmod(flat, max(1, m.shape[1]))


def _draw(fill: _Canvas | None, edge: _Canvas | None, geom: BaseGeometry, box: Box, outline: int) -> None:
    """Draw ``geom``'s fill (exteriors 1, holes 0, largest first) into ``fill`` and a line of width ``outline``
    along every ring into ``edge`` (either may be None), in ``box``'s pixels."""
    origin = np.array([box.x0, box.y0], dtype=float)
    for part in _polygons(geom):
        for k, ring in enumerate([part.exterior, *part.interiors]):
            xy = (np.asarray(ring.coords) - origin).ravel().tolist()
            if fill is not None:
                fill.draw.polygon(xy, fill=1 if k == 0 else 0)
            if edge is not None:
                edge.draw.line(xy, fill=1, width=outline)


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
    _draw(fill, edge, geom, box, outline)
    if edge is not None:
        return fill.mask(), edge.mask()
    return fill.mask()


def figure_raster(figure: BaseGeometry, shape: tuple[int, int], box: Box | None = None) -> np.ndarray:
    """Pixel centres in the closed ``figure``: (H, W) bool of the image, or (h, w) of ``box`` when given.

    Pillow's scanline fill classifies the pixels; those within 2 px of the outline, where a fill rule may
    differ from the exact predicate, are tested exactly with shapely.
    """
    return figure_raster_band(figure, shape, box)[0]


def figure_raster_band(
    figure: BaseGeometry, shape: tuple[int, int], box: Box | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`figure_raster` and the flat indices (row-major, in the window) of the pixels near the outline that
    were tested exactly: every pixel whose centre lies on the outline is among them."""
    h, w = shape
    window = Box(0, 0, w, h) if box is None else box
    inside, band = fill_polygons(figure, window, outline=5)
    flat = np.flatnonzero(band)
    if flat.size:
        rows, cols = np.divmod(flat, window.width)
        shapely.prepare(figure)
        inside[rows, cols] = shapely.intersects_xy(figure, cols + float(window.x0), rows + float(window.y0))
    return inside, flat


def changed_region(parts: list[tuple[list[BaseGeometry], tuple[float, float], float]], box: Box) -> np.ndarray:
    """(h, w) bool of ``box``: the pixel centres within :data:`GROW` px (closed) of some part, exactly.

    Each part is (polygons, disk centre, disk radius): a rotation's turned part and its place before, and its
    joint disk. For each polygon, its buffers by :data:`GROW` px and by :data:`GROW` + 0.01 px (whose arcs are
    chords: the first lies inside the exact offset, the second around it) split the pixels: Pillow's fill of
    the wider buffer, away from its outline, is in the region; near that outline, a centre strictly inside the
    narrower buffer is in, one outside the wider is out, and the few in between are tested with shapely's
    exact distance. The disk is tested analytically (distance from its centre at most radius + :data:`GROW`).
    An outline pixel is tested only against the polygons whose outline it is near, and only when no other
    polygon or disk holds it already.
    """
    region = np.zeros((box.height, box.width), dtype=bool)
    if box.empty:
        return region
    geoms = [polygonal_part(g) for polys, _, _ in parts for g in polys if g is not None and not g.is_empty]
    disks = [(centre, radius + GROW) for _, centre, radius in parts]
    _offsets_into(region, box, [g for g in geoms if not g.is_empty], disks)  # the disks are set after
    for centre, radius in disks:
        _disk_into(region, box, centre, radius)
    return region


def _offsets_into(region: np.ndarray, box: Box, geoms: list[BaseGeometry], disks: list) -> None:
    """Set the pixels of ``region`` (of ``box``) whose centres lie within :data:`GROW` px of some of ``geoms``.

    Each polygon's fill and outline band are drawn in canvases of their own, over its own bounds only; an
    outline pixel is tested exactly only against the polygons whose band holds it (elsewhere their fill is
    exact), and not at all when some other polygon's fill or one of ``disks`` ((centre, radius): set
    afterwards) already holds it.
    """
    pieces = []
    for geom in geoms:
        wide = geom.buffer(GROW + 0.01, quad_segs=16)  # chords at >= 2.0076 px: around the exact offset
        if wide.is_empty:
            continue
        minx, miny, maxx, maxy = wide.bounds  # (not Box.around: a box may start below 0)
        sub = Box(math.floor(minx) - 3, math.floor(miny) - 3, math.ceil(maxx) + 4, math.ceil(maxy) + 4)
        sub = sub.intersection(box)
        if sub.empty:
            continue
        fill, band = _Canvas(sub.width, sub.height), _Canvas(sub.width, sub.height)
        _draw(fill, band, wide, sub, 5)
        win = (slice(sub.y0 - box.y0, sub.y1 - box.y0), slice(sub.x0 - box.x0, sub.x1 - box.x0))
        np.bitwise_or(region[win], fill.mask(), out=region[win])
        r, c = nonzero(band.mask())
        pieces.append((geom, wide, sub, fill.mask(), (r + win[0].start) * box.width + c + win[1].start))
    if not pieces:
        return
    flat = np.sort(np.concatenate([p[4] for p in pieces]))
    flat = flat[np.concatenate([[True], flat[1:] != flat[:-1]])]  # the union (np.unique hashes: slower)
    rows, cols = np.divmod(flat, box.width)
    x, y = cols + float(box.x0), rows + float(box.y0)
    inside = np.zeros(len(flat), dtype=bool)
    for (cx, cy), radius in disks:
        inside |= (x - cx) ** 2 + (y - cy) ** 2 <= radius * radius
    held = [np.isin(flat, p[4], assume_unique=True) for p in pieces]
    for (_, _, sub, fill, _), in_band in zip(pieces, held, strict=True):
        r, c = rows + (box.y0 - sub.y0), cols + (box.x0 - sub.x0)
        k = np.flatnonzero(~in_band & ~inside & (r >= 0) & (r < sub.height) & (c >= 0) & (c < sub.width))
        inside[k] = fill[r[k], c[k]]  # away from its own outline, a polygon's fill is exact
    for (geom, wide, _, _, _), in_band in zip(pieces, held, strict=True):
        k = np.flatnonzero(in_band & ~inside)
        if k.size:
            inside[k] = _within(geom, geom.buffer(GROW, quad_segs=16), wide, x[k], y[k])
    region[rows, cols] = inside


def _within(geom: BaseGeometry, narrow: BaseGeometry, wide: BaseGeometry, x: np.ndarray, y: np.ndarray):
    """Whether the points (x, y) lie within :data:`GROW` px of ``geom``: strictly inside ``narrow`` is in,
    outside ``wide`` is out, and the few in between are measured exactly."""
    shapely.prepare(narrow)
    shapely.prepare(wide)
    sure = shapely.contains_xy(narrow, x, y)
    maybe = np.flatnonzero(~sure)
    maybe = maybe[shapely.intersects_xy(wide, x[maybe], y[maybe])]
    if maybe.size:
        shapely.prepare(geom)
        sure[maybe] = shapely.dwithin(geom, shapely.points(x[maybe], y[maybe]), GROW)
    return sure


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
    rows, cols = nonzero(band)
    if rows.size:
        n = SUPERSAMPLE
        off = (np.arange(n) + 0.5) / n - 0.5
        ox, oy = np.meshgrid(off, off)
        sx = cols[:, None] + window.x0 + ox.ravel()[None, :]
        sy = rows[:, None] + window.y0 + oy.ravel()[None, :]
        hit = shapely.contains_xy(figure, sx.ravel(), sy.ravel()).reshape(sx.shape)
        cov[rows, cols] = hit.mean(axis=1)
    return cov


__all__ = [
    "GROW",
    "Box",
    "changed_region",
    "coverage",
    "disk_structure",
    "figure_raster",
    "figure_raster_band",
    "fill_polygons",
    "grow",
    "nonzero",
]
