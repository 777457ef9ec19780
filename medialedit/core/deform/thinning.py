"""Thinning the figure after a rotation: vertices finer than the joint disk's chord error go.

Each rotation lays a joint disk back (chord error :data:`~medialedit.core.deform.cut.DISK_CHORD_ERROR`) and
crosses the turned part with the rest; over a long session the crossings, the short pieces of earlier disks
that later disks cut, and the vertices of arcs laid over arcs pile up (about 3x the vertices after 1000 random
bends of the hand), and every vertex costs time in the next skeleton. A vertex that lies within
:data:`THIN_TOLERANCE` of the segment between its neighbours carries no shape at that scale: it is removed.

The bound is kept for the whole ring, not per vertex: every removal keeps, for each side of the thinned ring,
an upper bound of how far the vertices it replaced lie from it (the side's *error*). Removing vertex v between
p and q gives the new side p-q the error ``dist(v, pq) + max(error(p-v), error(v-q))`` (a point of p-v lies
within dist(v, pq) of the segment pq, by convexity), and v goes only while that stays below the tolerance. So
every vertex of the ring before thinning lies within :data:`THIN_TOLERANCE` of the thinned ring, and every
point of the thinned ring within it of the ring before (the ring before runs from p to q, so its projection
covers p-q): the Hausdorff distance between the two is below the tolerance, well below the chord error that the
figure already carries. Vertices are only removed, never moved. Lattice points (integer vertices: the traced
boundary, a drawn polygon's integer corners) are never removed, so what no rotation has touched stays exactly as
it was. Thinning the result again may take a few more vertices (the bounds start again from zero), again within
the tolerance of what it is given; with ``fixed``, only what the overlay made (and its neighbours) may go.

Coordinates are pixels, x = column, y = row.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon

from medialedit.core.shape import Figure, normalize_figure

#: How far thinning may move the boundary, px (Hausdorff distance; below the disk's chord error of 0.05 px).
THIN_TOLERANCE = 0.04


def thinned(figure: Figure) -> Figure:
    """``figure`` thinned at :data:`THIN_TOLERANCE`, normalized again when a vertex went: what an edit keeps.

    Parameters
    ----------
    figure : Polygon or MultiPolygon
        A normalized figure (the result of a cut, :meth:`~medialedit.core.deform.cut.Cut.result`).

    Returns
    -------
    Polygon or MultiPolygon
        The thinned figure, or ``figure`` itself when nothing went.
    """
    out = thin_figure(figure)
    return figure if out is figure else normalize_figure(out)


def thin_figure(figure: Figure, tolerance: float = THIN_TOLERANCE, *, fixed: Sequence[Figure] = ()) -> Figure:
    """The figure with the vertices that carry no shape at ``tolerance`` removed from every ring.

    Parameters
    ----------
    figure : Polygon or MultiPolygon
        A valid figure.
    tolerance : float, default THIN_TOLERANCE
        The largest Hausdorff distance (px) between a ring and its thinned version.
    fixed : sequence of geometries, default ()
        When given, only vertices that are none of theirs (made by the overlay) and their two neighbours may
        go: what the overlay left as it was stays exactly so.

    Returns
    -------
    Polygon or MultiPolygon
        The thinned figure (valid), or ``figure`` itself when nothing was removed or when thinning would make
        it invalid (two rings brought within the tolerance of each other crossing).
    """
    known = None
    if fixed:
        xy = np.concatenate([shapely.get_coordinates(g) for g in fixed])
        known = xy[:, 0] + 1j * xy[:, 1]
    polygons, changed = [], False
    for part in shapely.get_parts(figure):
        rings = []
        for ring in (part.exterior, *part.interiors):
            coords = np.asarray(ring.coords)[:-1, :2]
            movable = None
            if known is not None:
                new = ~np.isin(coords[:, 0] + 1j * coords[:, 1], known)
                movable = new | np.roll(new, 1) | np.roll(new, -1)
            kept = thin_ring(coords, tolerance, movable)
            changed |= len(kept) < len(coords)
            rings.append(kept)
        polygons.append(Polygon(rings[0], rings[1:]))
    if not changed:
        return figure
    out = polygons[0] if len(polygons) == 1 else MultiPolygon(polygons)
    return out if out.is_valid else figure


def thin_ring(ring: np.ndarray, tolerance: float = THIN_TOLERANCE, movable: np.ndarray | None = None) -> np.ndarray:
    """The ring without the non-lattice vertices that lie within ``tolerance`` of their neighbours' segment.

    Each pass removes, among the removable vertices, those whose new side's error bound (see the module
    docstring) is below the tolerance and smaller than their neighbours' (never two neighbours at once), until
    no vertex qualifies or three are left.

    Parameters
    ----------
    ring : ndarray (n, 2)
        A closed ring without its closing repeat.
    tolerance : float, default THIN_TOLERANCE
        The bound on the distance between the ring and the thinned ring, px.
    movable : ndarray (n,) bool or None, default None
        The vertices that may go at all (None: every one); lattice points never go.

    Returns
    -------
    ndarray (m, 2)
        The kept vertices in order, m <= n (``ring`` itself when nothing goes).
    """
    pts = np.asarray(ring, dtype=float)
    lattice = np.all(pts == np.rint(pts), axis=1)
    movable = ~lattice if movable is None else np.asarray(movable, dtype=bool) & ~lattice
    if len(pts) <= 3 or not movable.any():
        return ring
    idx = np.arange(len(pts))
    error = np.zeros(len(pts))  # error[k]: the bound for the side from idx[k] to the next kept vertex
    while len(idx) > 3:
        k = np.arange(len(idx))
        prv, nxt = np.roll(k, 1), np.roll(k, -1)
        cur = pts[idx]
        bound = _segment_distance(cur, cur[prv], cur[nxt]) + np.maximum(error[prv], error)
        bound = np.where(movable & (bound < tolerance), bound, np.inf)
        go = np.isfinite(bound) & (bound < bound[prv]) & (bound <= bound[nxt])
        count = int(np.count_nonzero(go))
        if count == 0 or len(idx) - count < 3:
            break
        error[prv[go]] = bound[go]
        keep = ~go
        idx, error, movable = idx[keep], error[keep], movable[keep]
    return ring if len(idx) == len(pts) else pts[idx]


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise distance from the points p to the segments a-b (n, 2 each)."""
    d = b - a
    length2 = np.einsum("ij,ij->i", d, d)
    safe = np.where(length2 > 0.0, length2, 1.0)
    t = np.clip(np.einsum("ij,ij->i", p - a, d) / safe, 0.0, 1.0)
    t = np.where(length2 > 0.0, t, 0.0)
    q = a + t[:, None] * d
    return np.hypot(p[:, 0] - q[:, 0], p[:, 1] - q[:, 1])


__all__ = ["THIN_TOLERANCE", "thin_figure", "thin_ring", "thinned"]
