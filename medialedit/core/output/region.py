"""Exact rasters of figures and of the changed region: what rendering touches, and nothing more.

Figures are rasterized with Pillow's polygon fill inside a :class:`~medialedit.core.output.box.Box`, so the cost
follows the box and the outline, not the image; :func:`figure_raster` makes the fill exact (pixel centres in the
closed figure) by testing only the pixels within 2 px of the outline, and :func:`changed_region` does the same
for the pixels within :data:`GROW` px of what a rotation moved. The boxes, fills and masks themselves live in
:mod:`medialedit.core.output.box` (re-exported here).
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from scipy import ndimage
from shapely.geometry.base import BaseGeometry

from medialedit.core.output.box import (
    GROW,
    SUPERSAMPLE,
    Box,
    _Canvas,
    _draw,
    fill_polygons,
    nonzero,
)
from medialedit.core.shape import polygonal_part


def figure_raster(figure: BaseGeometry, shape: tuple[int, int], box: Box | None = None) -> np.ndarray:
    """Pixel centres in the closed ``figure``: (H, W) bool of the image, or (h, w) of ``box`` when given.

    Pillow's scanline fill classifies the pixels; those within 2 px of the outline, where a fill rule may
    differ from the exact predicate, are tested exactly with shapely.

    Parameters
    ----------
    figure : BaseGeometry
        The figure, in pixel coordinates.
    shape : (int, int)
        The image's (H, W).
    box : Box, optional
        The window to rasterize; the whole image when None.

    Returns
    -------
    (H, W) or (h, w) bool array
        True where the pixel centre lies in the closed figure.
    """
    return figure_raster_band(figure, shape, box)[0]


def figure_raster_band(
    figure: BaseGeometry, shape: tuple[int, int], box: Box | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`figure_raster` and the flat indices (row-major, in the window) of the pixels tested exactly.

    Those are the pixels near the outline: every pixel whose centre lies on the outline is among them.

    Parameters
    ----------
    figure : BaseGeometry
        The figure, in pixel coordinates.
    shape : (int, int)
        The image's (H, W).
    box : Box, optional
        The window to rasterize; the whole image when None.

    Returns
    -------
    inside : (H, W) or (h, w) bool array
        As :func:`figure_raster`.
    flat : (N,) int array
        The flat indices of the pixels tested exactly with shapely.
    """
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

    Parameters
    ----------
    parts : list of (list of BaseGeometry, (float, float), float)
        Each part's polygons (None or empty ones are skipped), joint disk centre and disk radius.
    box : Box
        The window of pixels computed.

    Returns
    -------
    (h, w) bool array
        True where the pixel centre lies within :data:`GROW` px of some part.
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
    for (_, _, sub, sub_fill, _), in_band in zip(pieces, held, strict=True):
        r, c = rows + (box.y0 - sub.y0), cols + (box.x0 - sub.x0)
        k = np.flatnonzero(~in_band & ~inside & (r >= 0) & (r < sub.height) & (c >= 0) & (c < sub.width))
        inside[k] = sub_fill[r[k], c[k]]  # away from its own outline, a polygon's fill is exact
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
    """The share of each pixel's square covered by the figure (4 x 4 sub-samples), computed only near the outline.

    Parameters
    ----------
    figure : BaseGeometry
        The figure, in pixel coordinates.
    shape : (int, int)
        The image's (H, W).
    inside : bool array, optional
        :func:`figure_raster` of the same window, if known (computed otherwise).
    box : Box, optional
        The window to compute; the whole image when None.

    Returns
    -------
    (H, W) or (h, w) float array
        The covered share of each pixel, in [0, 1].
    """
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
    "changed_region",
    "coverage",
    "figure_raster",
    "figure_raster_band",
]
