"""Exact checks of integer segments against Boost's input rules (medialedit.core.medial.segments prepares them).

Zero-length and repeated segments, crossings, and a segment end strictly inside another segment (a T junction or
a collinear overlap) are problems; segments sharing endpoints are fine, and so are parallel ones. Candidate pairs
are those of touching bounding boxes, from a sweep on the native core or a shapely ``STRtree``; the orientation
tests run in int64, exact since every coordinate stays below 2**30 in magnitude.
"""

from __future__ import annotations

import numpy as np
import shapely

from medialedit import _native

MAX_SCALED = 2**30 - 1  # |scaled coordinate| limit: inside int32, and int64 cross products stay exact


def _orient(ax, ay, bx, by, cx, cy) -> np.ndarray:
    """Sign of the orientation of (a, b, c), exact for int64 inputs below 2**30 in magnitude."""
    return np.sign((bx - ax) * (cy - ay) - (by - ay) * (cx - ax))


def _strictly_inside(ax, ay, bx, by, px, py, o) -> np.ndarray:
    """Point p (collinear with a-b when o == 0) lies strictly between a and b."""
    d1 = (px - ax) * (bx - ax) + (py - ay) * (by - ay)
    d2 = (px - bx) * (ax - bx) + (py - by) * (ay - by)
    return (o == 0) & (d1 > 0) & (d2 > 0)


def _pair_orientations(a: np.ndarray, b: np.ndarray):
    """Candidate pairs (i < j, sorted) of segments with overlapping or touching bounding boxes and their four
    orientations. The pairs come from the native core's sweep when it is in use, else from a shapely STRtree."""
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    if _native.core is not None:
        i, j = _native.core.box_pairs(lo, hi)
    else:
        boxes = shapely.box(lo[:, 0], lo[:, 1], hi[:, 0], hi[:, 1])
        i, j = shapely.STRtree(boxes).query(boxes)
        keep = i < j
        i, j = i[keep], j[keep]
        order = np.lexsort((j, i))
        i, j = i[order], j[order]
    ax, ay, bx, by = a[i, 0], a[i, 1], b[i, 0], b[i, 1]
    cx, cy, dx, dy = a[j, 0], a[j, 1], b[j, 0], b[j, 1]
    o1 = _orient(ax, ay, bx, by, cx, cy)
    o2 = _orient(ax, ay, bx, by, dx, dy)
    o3 = _orient(cx, cy, dx, dy, ax, ay)
    o4 = _orient(cx, cy, dx, dy, bx, by)
    return i, j, o1, o2, o3, o4


def _any_duplicate(lo: np.ndarray, hi: np.ndarray) -> bool:
    """Whether two rows of (lo, hi) are equal; each point packed into one int64 (|coordinate| <= MAX_SCALED, so
    ``(x + 2**30) * 2**31 + (y + 2**30)`` is exact and distinct for distinct points)."""
    k1 = (lo[:, 0] + 2**30) * 2**31 + (lo[:, 1] + 2**30)
    k2 = (hi[:, 0] + 2**30) * 2**31 + (hi[:, 1] + 2**30)
    order = np.lexsort((k2, k1))
    k1, k2 = k1[order], k2[order]
    return bool(np.any((k1[1:] == k1[:-1]) & (k2[1:] == k2[:-1])))


def segment_problems(
    a: np.ndarray, b: np.ndarray, *, limit: int = 5, pairs: tuple | None = None, ends_inside: bool | None = None
) -> list[str]:
    """Exact checks of integer segments against Boost's input rules; an empty list means all is well.

    Parameters
    ----------
    a, b : (n, 2) integer ndarrays
        The start and end points (|coordinate| < 2**30).
    limit : int, default 5
        At most this many problems are described.
    pairs : tuple or None, default None
        The candidate pairs and orientations of these segments (``_pair_orientations(a, b)``), when known.
    ends_inside : bool or None, default None
        False when it is already known that no segment end lies strictly inside another segment (that test is
        then skipped); None to test it.

    Returns
    -------
    list of str
        Descriptions of problems: zero-length or duplicate segments, crossings, an endpoint inside another
        segment (a T junction or a collinear overlap). Segments sharing endpoints are fine, and so are parallel
        ones.
    """
    a = np.asarray(a, dtype=np.int64)
    b = np.asarray(b, dtype=np.int64)
    problems: list[str] = []
    if len(a) == 0:
        return ["no segments"]
    if np.abs(np.concatenate([a, b])).max() > MAX_SCALED:
        return ["coordinates beyond 2**30"]
    zero = np.flatnonzero(np.all(a == b, axis=1))
    for i in zero[:limit]:
        problems.append(f"zero-length segment at ({a[i, 0]}, {a[i, 1]})")
    lo = np.where((a[:, 0:1] < b[:, 0:1]) | ((a[:, 0:1] == b[:, 0:1]) & (a[:, 1:2] <= b[:, 1:2])), a, b)
    hi = np.where(lo == a, b, a)
    if _any_duplicate(lo, hi):  # described in the order of np.unique, only when there is one
        _, first, counts = np.unique(np.hstack([lo, hi]), axis=0, return_index=True, return_counts=True)
        for i in first[counts > 1][:limit]:
            problems.append(f"duplicate segment ({a[i, 0]}, {a[i, 1]})-({b[i, 0]}, {b[i, 1]})")
    if problems:
        return problems[:limit]
    i, j, o1, o2, o3, o4 = _pair_orientations(a, b) if pairs is None else pairs
    ax, ay, bx, by = a[i, 0], a[i, 1], b[i, 0], b[i, 1]
    cx, cy, dx, dy = a[j, 0], a[j, 1], b[j, 0], b[j, 1]
    crossing = (o1 * o2 < 0) & (o3 * o4 < 0)
    for k in np.flatnonzero(crossing)[:limit]:
        problems.append(f"segments cross near ({a[i[k], 0]}, {a[i[k], 1]})")
    if ends_inside is False:
        return problems
    inside = (
        _strictly_inside(ax, ay, bx, by, cx, cy, o1)
        | _strictly_inside(ax, ay, bx, by, dx, dy, o2)
        | _strictly_inside(cx, cy, dx, dy, ax, ay, o3)
        | _strictly_inside(cx, cy, dx, dy, bx, by, o4)
    )
    for k in np.flatnonzero(inside & ~crossing)[: max(0, limit - len(problems))]:
        problems.append(f"a segment end lies inside another segment near ({a[i[k], 0]}, {a[i[k], 1]})")
    return problems
