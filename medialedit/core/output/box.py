"""Boxes of pixels, and what rendering does inside them: masks grown and scanned, polygons filled.

A :class:`Box` is a window of whole pixels (x = column, y = row, pixel centres at integers; ends exclusive).
Polygons are filled with Pillow's polygon fill inside a box (:func:`fill_polygons`), so the cost follows the box
and the outline, not the image; :mod:`medialedit.core.output.region` makes such fills exact.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from medialedit.core.shape import polygonal_part

#: Sub-samples per pixel side for antialiased edges.
SUPERSAMPLE = 4
#: The changed region is grown by this many pixels (the soft edge of what moved).
GROW = 2


@dataclass(frozen=True)
class Box:
    """A window of pixels: columns x0 <= x < x1, rows y0 <= y < y1.

    Parameters
    ----------
    x0 : int
        The first column.
    y0 : int
        The first row.
    x1 : int
        One past the last column.
    y1 : int
        One past the last row.
    """

    x0: int
    y0: int
    x1: int
    y1: int

    @property
    def width(self) -> int:
        """The number of columns (0 when ``x1 <= x0``)."""
        return max(0, self.x1 - self.x0)

    @property
    def height(self) -> int:
        """The number of rows (0 when ``y1 <= y0``)."""
        return max(0, self.y1 - self.y0)

    @property
    def empty(self) -> bool:
        """Whether the box holds no pixel."""
        return self.width == 0 or self.height == 0

    @property
    def slices(self) -> tuple[slice, slice]:
        """(rows, columns) to index an (H, W, ...) array with."""
        return slice(self.y0, self.y1), slice(self.x0, self.x1)

    def grow(self, n: int, size: tuple[int, int]) -> Box:
        """The box grown by ``n`` px on every side, clipped to an image of ``size`` (width, height).

        Parameters
        ----------
        n : int
            The margin added on every side, in pixels.
        size : (int, int)
            The image's (width, height), which the result stays inside.

        Returns
        -------
        Box
            The grown, clipped box.
        """
        w, h = size
        return Box(max(0, self.x0 - n), max(0, self.y0 - n), min(w, self.x1 + n), min(h, self.y1 + n))

    def union(self, other: Box | None) -> Box:
        """The smallest box holding this box and ``other`` (an empty box or None adds nothing).

        Parameters
        ----------
        other : Box or None
            The box to add.

        Returns
        -------
        Box
            The bounding box of both.
        """
        if other is None or other.empty:
            return self
        if self.empty:
            return other
        return Box(min(self.x0, other.x0), min(self.y0, other.y0), max(self.x1, other.x1), max(self.y1, other.y1))

    def intersection(self, other: Box) -> Box:
        """The pixels of both boxes (an empty box, at the clipped corner, when they do not meet).

        Parameters
        ----------
        other : Box
            The box to intersect with.

        Returns
        -------
        Box
            The common window.
        """
        x0, y0 = max(self.x0, other.x0), max(self.y0, other.y0)
        return Box(x0, y0, max(x0, min(self.x1, other.x1)), max(y0, min(self.y1, other.y1)))

    def as_tuple(self) -> tuple[int, int, int, int]:
        """The box as (x0, y0, x1, y1).

        Returns
        -------
        (int, int, int, int)
            The four ends, in field order.
        """
        return (self.x0, self.y0, self.x1, self.y1)

    @classmethod
    def around(cls, bounds: tuple[float, float, float, float], margin: int, size: tuple[int, int]) -> Box:
        """The pixels within ``margin`` px of the (minx, miny, maxx, maxy) ``bounds``, inside ``size``.

        Parameters
        ----------
        bounds : (float, float, float, float)
            The (minx, miny, maxx, maxy) bounds, in pixels; any non-finite value gives the empty box.
        margin : int
            The pixels added around the bounds.
        size : (int, int)
            The image's (width, height), which the result stays inside.

        Returns
        -------
        Box
            The window around ``bounds``.
        """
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
    """The pixels within ``radius`` px (Euclidean) of the centre, as a structuring element.

    Parameters
    ----------
    radius : int, default GROW
        The disk's radius, in pixels.

    Returns
    -------
    (2r+1, 2r+1) bool array
        True where ``dx**2 + dy**2 <= r**2``.
    """
    r = int(radius)
    yy, xx = np.mgrid[-r : r + 1, -r : r + 1]
    return xx * xx + yy * yy <= r * r


def grow(mask: np.ndarray, radius: int = GROW) -> np.ndarray:
    """``mask`` dilated by a disk of ``radius`` px, by shifted copies (a few passes over the array).

    The result equals ``binary_dilation`` with :func:`disk_structure`.

    Parameters
    ----------
    mask : (h, w) bool array
        The pixels to grow.
    radius : int, default GROW
        The disk's radius, in pixels; 0 or less gives a copy of ``mask``.

    Returns
    -------
    (h, w) bool array
        The grown mask (a new array).
    """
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
    """(rows, columns) of the True pixels of ``mask``, as ``np.nonzero`` gives them, by one flat scan.

    Several times faster than ``np.nonzero`` on a large, sparse mask.

    Parameters
    ----------
    mask : (h, w) bool array
        The pixels to list.

    Returns
    -------
    rows, columns : (N,) int arrays
        The True pixels, in row-major order.
    """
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

    Parameters
    ----------
    geom : BaseGeometry or None
        The polygons to fill (their polygonal part); None or empty fills nothing.
    box : Box
        The window of pixels drawn.
    outline : int, default 0
        The width of the line drawn along every ring, in pixels; 0 draws none.

    Returns
    -------
    (h, w) bool array, or ((h, w) bool array, (h, w) bool array)
        The filled pixels of ``box``; with ``outline``, ``(inside, band)``.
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


__all__ = [
    "GROW",
    "SUPERSAMPLE",
    "Box",
    "disk_structure",
    "fill_polygons",
    "grow",
    "nonzero",
]
