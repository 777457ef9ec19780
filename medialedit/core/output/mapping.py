"""Where each pixel of the edited picture comes from: the rotations mapped back, last first.

A pixel in a rotation's turned part (or within :data:`~medialedit.core.output.box.GROW` px outside it, its
soft edge) turns back by the whole angle; in the joint disk by a fraction of it (:func:`disk_fraction`), so the
texture bends through the joint instead of tearing; elsewhere it stays. :func:`map_region` maps the changed
region of a box: for one rotation on whole rasters of the box (the pieces tell the turned pixels apart, and only
those get a source point), for several through :func:`map_back_grid` point by point.

Coordinates: x = column, y = row, pixel centres at integers; angles in degrees, counter-clockwise on screen.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import shapely

from medialedit.core.output.box import GROW, Box, fill_polygons, grow
from medialedit.core.output.disk import cos_sin, disk_fraction
from medialedit.core.output.motion import Motion

#: The law of the disk: the fraction of the turn (0..1) at angles, given the rest's and the moving part's arcs.
Fraction = Callable[[np.ndarray, tuple[float, float], tuple[float, float]], np.ndarray]


@dataclass(frozen=True)
class Grids:
    """One motion's pieces rasterized in a box (its after-coordinates): the turned part, its edge, the rest.

    Parameters
    ----------
    moved : (h, w) bool ndarray
        The turned part's pixels.
    edge : (h, w) bool ndarray
        Its soft edge: within :data:`GROW` px of it, outside it and outside the rest.
    rest : (h, w) bool ndarray
        The rest's pixels.
    box : Box
        The window the rasters cover.
    """

    moved: np.ndarray
    edge: np.ndarray
    rest: np.ndarray
    box: Box

    @classmethod
    def of(cls, m: Motion, box: Box) -> Grids:
        """The pieces of ``m`` rasterized in ``box``.

        Parameters
        ----------
        m : Motion
            The motion.
        box : Box
            The window.

        Returns
        -------
        Grids
            The motion's rasters.
        """
        moved = np.asarray(fill_polygons(m.moved, box))
        rest = np.asarray(fill_polygons(m.rest, box))
        return cls(moved, grow(moved, GROW) & ~moved & ~rest, rest, box)

    def at(self, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(moved, edge, rest) of points (M, 2), looked up at their nearest pixels (False outside the box).

        Parameters
        ----------
        pts : (M, 2) ndarray
            The points (x, y), in image pixels.

        Returns
        -------
        moved, edge, rest : (M,) bool ndarrays
            Whether each point lies in the turned part, its soft edge, the rest.
        """
        box = self.box
        ix = np.rint(pts[:, 0]).astype(np.intp) - box.x0
        iy = np.rint(pts[:, 1]).astype(np.intp) - box.y0
        valid = (ix >= 0) & (ix < box.width) & (iy >= 0) & (iy < box.height)
        ix, iy = np.clip(ix, 0, box.width - 1), np.clip(iy, 0, box.height - 1)
        return valid & self.moved[iy, ix], valid & self.edge[iy, ix], valid & self.rest[iy, ix]


@dataclass(frozen=True)
class ExactPieces:
    """One motion's pieces tested exactly at points (for a few points in a large box: no rasters).

    Parameters
    ----------
    motion : Motion
        The motion whose pieces are tested.
    """

    motion: Motion

    def at(self, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(moved, edge, rest) of points (M, 2), tested exactly.

        Parameters
        ----------
        pts : (M, 2) ndarray
            The points (x, y), in image pixels.

        Returns
        -------
        moved, edge, rest : (M,) bool ndarrays
            In the closed turned part; within :data:`GROW` px outside it and not in the rest; in the closed rest.
        """
        m = self.motion
        x, y = pts[:, 0], pts[:, 1]
        moved = shapely.intersects_xy(m.moved, x, y)
        rest = shapely.intersects_xy(m.rest, x, y)
        edge = np.zeros(len(pts), dtype=bool)
        k = np.flatnonzero(~moved & ~rest)
        if k.size:
            edge[k] = shapely.dwithin(m.moved, shapely.points(x[k], y[k]), GROW)
        return moved, edge, rest


def map_back_grid(
    pts: np.ndarray, motions: list[Motion], grids: list, *, source_points: bool = True, fraction: Fraction | None = None
):
    """Map points of the picture back to the source through ``motions``, their pieces looked up in ``grids``.

    Parameters
    ----------
    pts : (M, 2) ndarray
        Points (x, y) of the edited picture.
    motions : list of Motion
        The rotations, in the order they were applied.
    grids : list of Grids or ExactPieces
        One a motion: where its pieces are looked up.
    source_points : bool, default True
        Compute the source points; without, only ``touched`` is exact (the first motion's turn is not done).
    fraction : callable, optional
        The disk's law (default :func:`disk_fraction`).

    Returns
    -------
    source : (M, 2) ndarray
        Where each point came from in the source.
    touched : (M,) bool ndarray
        True where some rotation moved the point.
    """
    fraction = disk_fraction if fraction is None else fraction
    pts = np.array(pts, dtype=float, copy=True)
    touched = np.zeros(len(pts), dtype=bool)
    gates: dict[int, np.ndarray] = {}  # per chain (a bend, a reach), what its joint further out moved
    for k, m, g in zip(range(len(motions) - 1, -1, -1), reversed(motions), reversed(grids), strict=True):
        ox, oy = m.centre
        rx, ry = pts[:, 0] - ox, pts[:, 1] - oy
        d2 = rx * rx + ry * ry
        in_disk = d2 <= m.radius * m.radius
        g_moved, g_edge, g_rest = g.at(pts)
        moved = g_moved & ~in_disk
        edge = g_edge & ~in_disk & ~moved
        band = (d2 <= (m.radius + GROW) ** 2) & ~in_disk & ~moved & ~edge & ~g_rest
        frac = in_disk | band
        moving = moved | edge | frac
        if m.chain is not None:  # a chain's inner joint moves only points its joint further out moved
            gate = gates.get(m.chain)
            if gate is not None:
                moved, edge, frac = moved & gate, edge & gate, frac & gate
                moving = moved | edge | frac
            gates[m.chain] = moving
        touched |= moving
        if not moving.any() or (k == 0 and not source_points):
            continue
        phi = math.radians(m.angle)  # the inverse of a screen-CCW turn by phi is a turn by +phi in atan2 terms
        t = np.where(moved | edge, phi, 0.0)
        d = np.flatnonzero(frac)
        if d.size:
            t[d] = phi * fraction(np.arctan2(ry[d], rx[d]), m.rest_arc, m.moving_arc)
        c, s = np.cos(t[moving]), np.sin(t[moving])
        x, y = rx[moving], ry[moving]
        pts[moving, 0] = ox + c * x - s * y
        pts[moving, 1] = oy + s * x + c * y
    return pts, touched


def map_back(points: np.ndarray, motions: list[Motion]) -> tuple[np.ndarray, np.ndarray]:
    """Map points of the edited picture back to the source through the rotations, last first.

    Parameters
    ----------
    points : ndarray (M, 2)
        Points (x, y) of the edited picture.
    motions : list of Motion
        The rotations, in the order they were applied.

    Returns
    -------
    source : ndarray (M, 2)
        Where each point came from in the source.
    untouched : ndarray (M,) bool
        True where every rotation left the point where it was.
    """
    pts = np.asarray(points, dtype=float)
    eff = [m for m in motions if m.angle != 0.0]
    if not len(pts) or not eff:
        return pts.copy(), np.ones(len(pts), dtype=bool)
    lo, hi = np.floor(pts.min(axis=0)) - GROW - 2, np.ceil(pts.max(axis=0)) + GROW + 2
    box = Box(int(lo[0]), int(lo[1]), int(hi[0]) + 1, int(hi[1]) + 1)
    src, touched = map_back_grid(pts, eff, [Grids.of(m, box) for m in eff])
    return src, ~touched


@dataclass(frozen=True)
class MovedPixels:
    """The pixels of a window that some rotation moved, and where they come from.

    Parameters
    ----------
    index : ndarray (N,) of int
        The moved pixels, as flat (row-major) indices into the window.
    rows, cols : ndarray (N,) of int
        The same pixels' rows and columns in the window.
    x, y : ndarray (N,) float64
        Their source points, in image coordinates.
    rest : ndarray (h, w) bool
        The last rotation's rest, rasterized in the window.
    """

    index: np.ndarray
    rows: np.ndarray
    cols: np.ndarray
    x: np.ndarray
    y: np.ndarray
    rest: np.ndarray


def map_moved(motions: list[Motion], box: Box, region: np.ndarray, fraction: Fraction | None = None) -> MovedPixels:
    """:func:`map_region` with the rows, columns and source coordinates as separate arrays.

    Parameters
    ----------
    motions : list of Motion
        The rotations that do not cancel out, in the order they were applied.
    box : Box
        The window.
    region : ndarray (h, w) bool
        The changed region in the window.
    fraction : callable, optional
        The disk's law (default :func:`disk_fraction`).

    Returns
    -------
    MovedPixels
        The moved pixels and their source points.
    """
    grids = [Grids.of(m, box) for m in motions]
    if len(motions) == 1:
        return _map_one(motions[0], grids[0], box, region, fraction or disk_fraction)
    flat = np.flatnonzero(region)
    rows, cols = np.divmod(flat, box.width)
    pts = np.column_stack([cols + box.x0, rows + box.y0]).astype(float)
    source, touched = map_back_grid(pts, motions, grids, fraction=fraction)
    return MovedPixels(flat[touched], rows[touched], cols[touched], source[touched, 0], source[touched, 1],
                       grids[-1].rest)


def map_region(
    motions: list[Motion], box: Box, region: np.ndarray, fraction: Fraction | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The pixels of ``region`` (of ``box``) that some rotation moved, and where they come from.

    Parameters
    ----------
    motions : list of Motion
        The rotations that do not cancel out, in the order they were applied.
    box : Box
        The window.
    region : ndarray (h, w) bool
        The changed region in the window.
    fraction : callable, optional
        The disk's law (default :func:`disk_fraction`).

    Returns
    -------
    index : ndarray (N,) of int
        The moved pixels, as flat (row-major) indices into the window.
    source : ndarray (N, 2)
        Their source points (x, y, image coordinates).
    rest : ndarray (h, w) bool
        The last rotation's rest, rasterized in the window.
    """
    moved = map_moved(motions, box, region, fraction)
    return moved.index, np.column_stack([moved.x, moved.y]), moved.rest


def _map_one(m: Motion, g: Grids, box: Box, region: np.ndarray, fraction: Fraction) -> MovedPixels:
    """:func:`map_moved` of one rotation on whole rasters: the turned part and its soft edge outside the disk
    turn back rigidly, the disk (and the ring of :data:`GROW` px around it beyond the pieces) by a fraction;
    the same pieces and arithmetic as :func:`map_back_grid`, without looking every region pixel up."""
    rigid = g.moved | g.edge
    rigid &= region
    ox, oy = m.centre
    r = m.radius
    sub = Box(math.floor(ox - r - GROW), math.floor(oy - r - GROW), math.ceil(ox + r + GROW) + 1,
              math.ceil(oy + r + GROW) + 1).intersection(box)
    fr = fc = np.empty(0, dtype=np.intp)
    if not sub.empty:
        win = (slice(sub.y0 - box.y0, sub.y1 - box.y0), slice(sub.x0 - box.x0, sub.x1 - box.x0))
        yy, xx = np.ogrid[sub.y0 : sub.y1, sub.x0 : sub.x1]
        rx, ry = xx - ox, yy - oy
        d2 = rx * rx + ry * ry
        in_disk = d2 <= r * r
        moved = g.moved[win] & ~in_disk
        edge = g.edge[win] & ~in_disk & ~moved
        band = (d2 <= (r + GROW) ** 2) & ~in_disk & ~moved & ~edge & ~g.rest[win]
        rigid[win] &= ~in_disk
        sw = sub.x1 - sub.x0
        k = np.flatnonzero((in_disk | band) & region[win])
        fr = k // sw
        fc = k - fr * sw
        fr += sub.y0 - box.y0
        fc += sub.x0 - box.x0
    w = box.width
    rigid_index = np.flatnonzero(rigid)
    rr = rigid_index // w
    n = len(rigid_index)
    index = np.concatenate([rigid_index, fr * w + fc])
    rows = np.concatenate([rr, fr])
    cols = np.concatenate([rigid_index - rr * w, fc])
    x, y = (cols + box.x0) - ox, (rows + box.y0) - oy
    phi = math.radians(m.angle)  # the inverse of a screen-CCW turn by phi is a turn by +phi in atan2 terms
    sx, sy = np.empty(len(index)), np.empty(len(index))
    c, s = math.cos(phi), math.sin(phi)
    _turn(sx[:n], sy[:n], (ox, oy), c, s, x[:n], y[:n])
    if len(fr):
        t = phi * fraction(np.arctan2(y[n:], x[n:]), m.rest_arc, m.moving_arc)
        _turn(sx[n:], sy[n:], (ox, oy), *cos_sin(t, phi), x[n:], y[n:])
    return MovedPixels(index, rows, cols, sx, sy, g.rest)


def _turn(sx: np.ndarray, sy: np.ndarray, centre, c, s, x: np.ndarray, y: np.ndarray) -> None:
    """Write ``centre + R (x, y)`` (R the turn of cosine ``c``, sine ``s``: scalars or arrays) into ``sx, sy``."""
    ox, oy = centre
    np.multiply(x, c, out=sx)
    sx += ox
    sx -= np.multiply(y, s)
    np.multiply(x, s, out=sy)
    sy += oy
    sy += np.multiply(y, c)


__all__ = [
    "ExactPieces", "Fraction", "Grids", "MovedPixels", "disk_fraction", "map_back", "map_back_grid", "map_moved",
    "map_region",
]
