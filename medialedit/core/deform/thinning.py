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

from medialedit.core.shape import Figure, normalize_figure, ring_vertices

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
    return figure if out is figure else normalize_figure(out, valid=True)  # thin_figure has tested it


def thin_figure(figure: Figure, tolerance: float = THIN_TOLERANCE, *, fixed: Sequence[Figure] = ()) -> Figure:
    """The figure with the vertices that carry no shape at ``tolerance`` removed from every ring.

    Every ring is thinned as :func:`thin_ring` thins it, all rings at once (:func:`_thin_rings`).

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
    parts = shapely.get_parts(figure)
    flat = ring_vertices(parts)
    part_of, xy, ring_of = flat.part_of, flat.xy, flat.ring_of
    movable = None
    if fixed:
        known = np.concatenate([shapely.get_coordinates(g) for g in fixed])
        new = ~np.isin(xy[:, 0] + 1j * xy[:, 1], known[:, 0] + 1j * known[:, 1])
        prv, nxt = _ring_neighbours(ring_of)
        movable = new | new[prv] | new[nxt]
    kept = _thin_rings(xy, ring_of, tolerance, movable)
    if kept.all():
        return figure
    rings = np.split(xy[kept], np.cumsum(np.bincount(ring_of[kept]))[:-1]) if len(flat.rings) > 1 else [xy[kept]]
    bounds = np.concatenate([[0], np.cumsum(np.bincount(part_of))]).tolist()  # each part's rings: shell, holes
    polygons = [Polygon(rings[i], rings[i + 1 : j]) for i, j in zip(bounds[:-1], bounds[1:], strict=True)]
    out = polygons[0] if len(polygons) == 1 else MultiPolygon(polygons)
    return out if out.is_valid else figure


def _ring_neighbours(ring_of: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The positions of the previous and the next vertex in the same ring, for vertices listed ring after ring
    (``ring_of`` their non-decreasing ring numbers); each ring is closed (its first vertex follows its last)."""
    pos = np.arange(len(ring_of))
    first = np.ones(len(ring_of), dtype=bool)
    first[1:] = ring_of[1:] != ring_of[:-1]
    last = np.ones(len(ring_of), dtype=bool)
    last[:-1] = first[1:]
    start, end = np.flatnonzero(first), np.flatnonzero(last)
    rank = np.cumsum(first) - 1
    return np.where(first, end[rank], pos - 1), np.where(last, start[rank], pos + 1)


def _thin_rings(pts: np.ndarray, ring_of: np.ndarray, tolerance: float, movable: np.ndarray | None) -> np.ndarray:
    """:func:`thin_ring` of every ring at once: which of the vertices (listed ring after ring, ``ring_of`` their
    ring numbers) are kept.

    Each pass is :func:`thin_ring`'s pass on every ring, with the kept vertices linked to their neighbours (a
    removed vertex's neighbours are joined; two neighbours never go in one pass) and the bounds made again only
    where a removal changed what they are made of (the two neighbours). A ring whose pass would remove nothing, or
    leave fewer than three vertices, keeps what it has (:func:`thin_ring` stops there: that ring's next pass would
    be the same), and the passes go on while some ring changes.
    """
    pts = np.asarray(pts, dtype=float)
    lattice = np.all(pts == np.rint(pts), axis=1)
    movable = ~lattice if movable is None else np.asarray(movable, dtype=bool) & ~lattice
    n_rings = int(ring_of[-1]) + 1 if len(ring_of) else 0
    length = np.bincount(ring_of, minlength=n_rings)
    prv, nxt = _ring_neighbours(ring_of)
    error = np.zeros(len(pts))  # error[k]: the bound for the side from vertex k to the next kept vertex
    kept = np.ones(len(pts), dtype=bool)

    def bounds(k: np.ndarray) -> np.ndarray:
        at = _segment_distance(pts[k], pts[prv[k]], pts[nxt[k]]) + np.maximum(error[prv[k]], error[k])
        return np.where(movable[k] & (at < tolerance), at, np.inf)

    bound = bounds(np.arange(len(pts))) if movable.any() else np.full(len(pts), np.inf)
    while True:
        go = np.flatnonzero(np.isfinite(bound) & (bound < bound[prv]) & (bound <= bound[nxt]))
        count = np.bincount(ring_of[go], minlength=n_rings)
        # thin_ring stops at a pass that removes nothing or would leave fewer than three vertices (so it needs four)
        take = (count > 0) & (length - count >= 3)
        go = go[take[ring_of[go]]]
        if len(go) == 0:
            return kept
        before, after = prv[go], nxt[go]
        error[before] = bound[go]
        nxt[before], prv[after] = after, before
        movable[go] = kept[go] = False
        bound[go] = np.inf
        length -= np.bincount(ring_of[go], minlength=n_rings)
        touched = np.concatenate([before, after])
        bound[touched] = bounds(touched)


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
