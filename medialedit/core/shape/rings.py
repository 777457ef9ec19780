"""Cleaning closed rings: the one place where repeated, collinear and back-tracking vertices are removed.

A *ring* is an (n, 2) array of vertices (x, y) of a closed polyline, without the closing repeat. A vertex is
*straight* when the ring goes straight on there or doubles back (a zero-width spike): the cross product of the
sides before and after it is zero. Removing a straight vertex keeps every other straight vertex straight, so
with exact tests (integer coordinates, ``tolerance=0``) the order of removals does not matter and the result is
unique: the ring with no repeated and no straight vertex left. All stages use this: the lattice walk of the
minimal-perimeter boundary (many rings in one call), figure normalization (with a relative tolerance for float
coordinates) and the integer segment input of the Voronoi stage.
"""

from __future__ import annotations

import numpy as np


def rings_kept(points: np.ndarray, offsets: np.ndarray, *, tolerance: float = 0.0) -> np.ndarray:
    """Which vertices of several rings survive cleaning, all rings at once.

    Parameters
    ----------
    points : (n, 2) array
        The rings' vertices, one ring after another, each without its closing repeat. Integer coordinates are
        tested exactly (their cross products must fit in int64: ``|coordinate| < 2**30``).
    offsets : (R + 1,) int array
        Ring ``i`` is ``points[offsets[i]:offsets[i + 1]]``.
    tolerance : float, optional
        A vertex is straight when ``|cross| <= tolerance * |a| |b|`` for the sides ``a`` before and ``b`` after
        it. With 0 (exact), all straight vertices go at once in each pass; with a tolerance, at most the first
        of each run of straight vertices goes per pass, so that a slowly turning run does not vanish whole.

    Returns
    -------
    (n,) bool array
        True for the vertices of the cleaned rings. Of repeated consecutive vertices the last copy stays. A
        ring left with fewer than three vertices has no area; such a ring is not cleaned any further.
    """
    pts = np.asarray(points)
    offsets = np.asarray(offsets, dtype=np.int64)
    ring_of = np.repeat(np.arange(len(offsets) - 1), np.diff(offsets))
    idx = np.arange(len(pts))
    while len(idx):
        nxt, prv, eligible = _neighbours(ring_of[idx])
        cur = pts[idx]
        b = cur[nxt] - cur  # the side after each vertex
        repeated = eligible & (b[:, 0] == 0) & (b[:, 1] == 0)
        if repeated.any():
            idx = idx[~repeated]
            continue
        a = b[prv]  # the side before it
        cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
        if tolerance > 0:
            lb = np.hypot(b[:, 0], b[:, 1])
            straight = eligible & (np.abs(cross) <= tolerance * lb[prv] * lb)
        else:
            straight = eligible & (cross == 0)
        if not straight.any():
            break
        if tolerance > 0:
            straight &= ~(straight[prv] & (prv == np.arange(len(idx)) - 1))
        idx = idx[~straight]
    kept = np.zeros(len(pts), dtype=bool)
    kept[idx] = True
    return kept


def _neighbours(ring: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For vertices listed ring after ring (``ring`` their non-decreasing ring numbers): the positions of the
    next and the previous vertex of the same ring, and whether the vertex's ring still has three or more."""
    m = len(ring)
    pos = np.arange(m)
    change = ring[1:] != ring[:-1]
    first = np.concatenate(([True], change))
    last = np.concatenate((change, [True]))
    start = np.flatnonzero(first)
    end = np.flatnonzero(last)
    rank = np.cumsum(first) - 1
    nxt = np.where(last, start[rank], pos + 1)
    prv = np.where(first, end[rank], pos - 1)
    eligible = (end - start + 1)[rank] >= 3
    return nxt, prv, eligible


def ring_kept(ring: np.ndarray, *, tolerance: float = 0.0) -> np.ndarray:
    """Which vertices of one ring survive cleaning (see :func:`rings_kept`).

    Parameters
    ----------
    ring : (n, 2) array
        The ring's vertices, without the closing repeat.
    tolerance : float, optional
        Relative tolerance of the straightness test; 0 tests exactly.

    Returns
    -------
    (k,) int64 array
        Increasing indices into ``ring`` of the cleaned ring's vertices; ``k < 3`` means it has no area.
    """
    pts = np.asarray(ring)
    return np.flatnonzero(rings_kept(pts, np.array([0, len(pts)]), tolerance=tolerance))


def clean_ring(ring: np.ndarray, *, tolerance: float = 0.0) -> np.ndarray:
    """A ring without repeated vertices and without vertices where it goes straight on or doubles back.

    Parameters
    ----------
    ring : (n, 2) array
        The ring's vertices, without the closing repeat.
    tolerance : float, optional
        Relative tolerance of the straightness test (see :func:`rings_kept`); 0 tests exactly.

    Returns
    -------
    (k, 2) array
        The surviving vertices in ring order, of the input's dtype; ``k < 3`` means the ring has no area.
    """
    pts = np.asarray(ring)
    return pts[ring_kept(pts, tolerance=tolerance)]
