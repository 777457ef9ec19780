"""Exact rasters of figures and of the changed region: what rendering touches, and nothing more.

Figures are rasterized with Pillow's polygon fill inside a :class:`~medialedit.core.output.box.Box`, so the cost
follows the box and the outline, not the image; :func:`figure_raster` makes the fill exact (pixel centres in the
closed figure) by testing only the pixels within 2 px of the outline, and :func:`changed_region` adds to the
fill of what a rotation moved the pixel centres within :data:`GROW` px of its outline, measured segment by
segment (:func:`near_outline`). The boxes, fills and masks themselves live in :mod:`medialedit.core.output.box`.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from medialedit.core.output.box import (
    GROW,
    SUPERSAMPLE,
    Box,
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
    joint disk. A centre lies within :data:`GROW` px of a polygon when it lies in the polygon or within
    :data:`GROW` px of its outline. Pillow's fill of the polygon decides the first away from the outline (its
    mistakes lie within a pixel of it); the second is measured exactly, segment by segment, at the centres
    around each segment only (:func:`near_outline`). The disk is tested analytically (distance from its centre
    at most radius + :data:`GROW`).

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
    flat = region.reshape(-1)
    for geom in geoms:
        if geom.is_empty:
            continue
        _fill_into(region, box, geom)
        # (the fill's mistakes lie within a pixel of the outline, so within GROW: what it holds is in anyway)
        flat[near_outline(geom, box, GROW, skip=flat)] = True
    for _, centre, radius in parts:
        _disk_into(region, box, centre, radius + GROW)
    return region


def _fill_into(region: np.ndarray, box: Box, geom: BaseGeometry) -> None:
    """Set the pixels of ``region`` (of ``box``) that Pillow's fill puts in ``geom``, drawn over its bounds only."""
    minx, miny, maxx, maxy = geom.bounds  # (not Box.around: a box may start below 0)
    sub = Box(math.floor(minx) - 1, math.floor(miny) - 1, math.ceil(maxx) + 2, math.ceil(maxy) + 2).intersection(box)
    if sub.empty:
        return
    win = (slice(sub.y0 - box.y0, sub.y1 - box.y0), slice(sub.x0 - box.x0, sub.x1 - box.x0))
    np.bitwise_or(region[win], fill_polygons(geom, sub), out=region[win])


#: Segments are split into pieces of at most this length (px) to list the pixel centres around them.
PIECE = 8.0


def near_outline(geom: BaseGeometry, box: Box, distance: float, *, skip: np.ndarray | None = None) -> np.ndarray:
    """The pixel centres of ``box`` within ``distance`` px (closed) of the outline of the polygons ``geom``.

    Every ring counts. Each segment is cut into pieces of at most :data:`PIECE` px; the centres in each piece's
    bounds grown by ``distance`` are measured against the whole segment, as GEOS measures a point's distance to a
    segment (so the answers are shapely's), and kept when within ``distance``. The cost follows the outline's
    length.

    Parameters
    ----------
    geom : BaseGeometry
        Polygons, in pixel coordinates.
    box : Box
        The window of pixels.
    distance : float
        The distance, in pixels.
    skip : ndarray (h * w,) bool, optional
        Pixels not to measure (and not to list), flat.

    Returns
    -------
    (N,) int array
        Their flat indices (row-major, in ``box``), possibly repeated.
    """
    rings = [np.asarray(r.coords, dtype=float) for part in shapely.get_parts(geom) if not part.is_empty
             for r in (part.exterior, *part.interiors)]
    if not rings or box.empty:
        return np.empty(0, dtype=np.intp)
    a = np.concatenate([r[:-1] for r in rings])
    b = np.concatenate([r[1:] for r in rings])
    seg, px, py = _candidates(a, b, box, distance)
    flat = (py - box.y0) * box.width + (px - box.x0)
    if skip is not None:
        k = np.flatnonzero(~np.take(skip, flat))
        seg, px, py, flat = seg[k], px[k], py[k], flat[k]
    return flat[_segment_distance(px.astype(float), py.astype(float), a, b, seg) <= distance]


def _candidates(a: np.ndarray, b: np.ndarray, box: Box, distance: float):
    """(segment, x, y) of the pixel centres of ``box`` in the bounds, grown by ``distance``, of the pieces (at most
    :data:`PIECE` px long) of the segments ``a`` -> ``b`` (M, 2)."""
    d = b - a
    k = np.maximum(1, np.ceil(np.hypot(d[:, 0], d[:, 1]) / PIECE)).astype(np.intp)
    seg = np.repeat(np.arange(len(a)), k)
    j = np.arange(len(seg)) - np.repeat(np.cumsum(k) - k, k)
    kk = k[seg].astype(float)
    p0 = a[seg] + d[seg] * (j / kk)[:, None]
    p1 = a[seg] + d[seg] * ((j + 1) / kk)[:, None]
    grown = distance + 1e-6  # (the pieces' ends are rounded)
    lo = np.ceil(np.minimum(p0, p1) - grown).astype(np.intp)
    hi = np.floor(np.maximum(p0, p1) + grown).astype(np.intp)
    np.maximum(lo, (box.x0, box.y0), out=lo)
    np.minimum(hi, (box.x1 - 1, box.y1 - 1), out=hi)
    nx = np.maximum(hi[:, 0] - lo[:, 0] + 1, 0)
    ny = np.maximum(hi[:, 1] - lo[:, 1] + 1, 0)
    n = nx * ny
    owner = np.repeat(np.arange(len(seg)), n)
    i = np.arange(len(owner)) - np.repeat(np.cumsum(n) - n, n)
    w = nx[owner]
    row = i // w
    return seg[owner], lo[owner, 0] + (i - row * w), lo[owner, 1] + row


def _segment_distance(x: np.ndarray, y: np.ndarray, a: np.ndarray, b: np.ndarray, seg: np.ndarray) -> np.ndarray:
    """The distances of the points (x, y) from the segments ``seg`` of a -> b (M, 2), in GEOS's arithmetic
    (``Distance::pointToSegment``): the nearer end beyond the segment's ends, else the distance to its line."""
    ex, ey = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    len2 = ex * ex + ey * ey
    root = np.sqrt(len2)
    ax, ay, bx, by = (np.take(np.ascontiguousarray(v), seg) for v in (a[:, 0], a[:, 1], b[:, 0], b[:, 1]))
    ex, ey, len2, root = np.take(ex, seg), np.take(ey, seg), np.take(len2, seg), np.take(root, seg)
    dx, dy = x - ax, y - ay
    with np.errstate(divide="ignore", invalid="ignore"):
        r = (dx * ex + dy * ey) / len2
        # GEOS's ((ay - y) ex - (ax - x) ey) / len2: the same magnitude, the negations being exact
        line = np.abs((dx * ey - dy * ex) / len2) * root
    to_a = np.sqrt(dx * dx + dy * dy)
    dx, dy = x - bx, y - by
    to_b = np.sqrt(dx * dx + dy * dy)
    return np.where((len2 == 0.0) | (r <= 0.0), to_a, np.where(r >= 1.0, to_b, line))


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
    from scipy import ndimage  # imported when used: it costs a tenth of a second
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
    "PIECE",
    "changed_region",
    "coverage",
    "figure_raster",
    "figure_raster_band",
    "near_outline",
]
