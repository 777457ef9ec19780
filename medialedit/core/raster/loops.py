"""The loops of the corridors' shortest closed paths: each path cleaned (repeated, collinear and spike vertices,
through :func:`~medialedit.core.shape.rings_kept`), split where it touches itself, and the loops of area kept,
with boxes around whatever of zero width was cut off (docs/method.md, step 1).

Private to :mod:`medialedit.core.raster.boundary`; the paths come from :mod:`medialedit.core.raster.lattice`.
Points are integer lattice points (x, y).
"""

from __future__ import annotations

import numpy as np

from medialedit.core.raster.lattice import FlatPaths
from medialedit.core.shape import rings_kept

Box = tuple[int, int, int, int]  # (x0, y0, x1, y1), closed


def ring_loops(
    paths: list[list[tuple[int, int]]] | FlatPaths,
) -> list[tuple[list[list[tuple[int, int]]], list[Box]]]:
    """For each closed shortest path: its loops of area, and boxes around whatever of zero width was cut off.

    ``paths`` is a list of paths, or all of them as :data:`FlatPaths` (as the native core gives them).

    The paths are cleaned all at once (:func:`medialedit.core.shape.rings.rings_kept`), each split where it
    touches itself (:func:`split_loops`) and each loop cleaned again; loops without area are left out. Only
    inside the boxes (a spike's, a lost loop's, a pinch point's) can pixels of the corridor end up outside the
    figure (black) or inside it (white); no boxes means nothing was lost.

    Parameters
    ----------
    paths : list of list of (int, int), or FlatPaths
        The closed shortest paths, as lists of (x, y) points or all at once as :data:`FlatPaths`.

    Returns
    -------
    list of (list of list of (int, int), list of Box)
        For each path, its loops of area and the boxes around what was cut off.
    """
    rings, boxes = _clean_flat(*paths) if isinstance(paths, tuple) else _clean(paths)
    return [(_ring_pieces(ring, lost), lost) for ring, lost in zip(rings, boxes, strict=True)]


def _ring_pieces(ring: list[tuple[int, int]], lost: list[Box]) -> list[list[tuple[int, int]]]:
    """The loops of area of one cleaned ring (split where it touches itself, cleaned again); adds to ``lost``
    the boxes of whatever of zero width goes."""
    pieces = split_loops(ring) if len(ring) >= 3 else [ring]
    if len(pieces) > 1:
        cleaned, more = _clean(pieces)
        lost.extend(box for found in more for box in found)
    else:
        cleaned = pieces
    loops = []
    for piece, loop in zip(pieces, cleaned, strict=True):
        if len(loop) >= 3 and signed_area2(loop) != 0:
            loops.append(loop)
        elif piece:
            lost.append(_box(piece))
    if len(pieces) > 1:
        lost.extend((x, y, x, y) for x, y in set(pieces[0]) & set(p for q in pieces[1:] for p in q))
    return loops


#: A corridor's loops of area as (m, 2) int64 arrays, the sign of each one's area, and the boxes of what it lost.
CorridorLoops = tuple[list[np.ndarray], list[int], list[Box]]


def corridor_loops(paths: list[list[tuple[int, int]]] | FlatPaths) -> list[CorridorLoops]:
    """:func:`ring_loops` with each loop as an (m, 2) int64 array and the sign of its area (+1 outer, -1 hole).

    The same loops and boxes, found for all rings at once: only a ring that touches itself (a repeated vertex
    after cleaning) goes through :func:`ring_loops`' own splitting, ring by ring.

    Parameters
    ----------
    paths : list of list of (int, int), or FlatPaths
        The closed shortest paths, as lists of (x, y) points or all at once as :data:`FlatPaths`.

    Returns
    -------
    list of CorridorLoops
        For each path: its loops, the sign of each one's area, and the boxes around what was cut off.
    """
    if isinstance(paths, tuple):
        pts, offsets = paths
    else:
        offsets = np.concatenate(([0], np.cumsum([len(r) for r in paths]))).astype(np.int64)
        pts = np.array([p for r in paths for p in r], dtype=np.int64).reshape(-1, 2)
    n_rings = len(offsets) - 1
    kept = np.flatnonzero(rings_kept(pts, offsets))
    ring_of = np.repeat(np.arange(n_rings), np.diff(offsets))[kept]
    counts = np.bincount(ring_of, minlength=n_rings)
    boxes: list[list[Box]] = [[] for _ in range(n_rings)]
    if len(kept) < len(pts):
        for ring, box in _spike_boxes(pts, offsets, kept, ring_of, counts):
            boxes[ring].append(box)
    clean = pts[kept]
    bounds = np.concatenate(([0], np.cumsum(counts)))
    sign = _area_signs(clean, bounds, ring_of)
    touches = _touching_rings(clean, ring_of, n_rings)
    nonempty = counts > 0
    lo = np.zeros((n_rings, 2), dtype=np.int64)
    hi = np.zeros((n_rings, 2), dtype=np.int64)
    if len(clean):
        lo[nonempty] = np.minimum.reduceat(clean, bounds[:-1][nonempty])
        hi[nonempty] = np.maximum.reduceat(clean, bounds[:-1][nonempty])
    simple = (counts >= 3) & (sign != 0) & ~touches
    out: list[CorridorLoops] = []
    for k, (s, e, ok, slow, empty) in enumerate(
        zip(bounds[:-1].tolist(), bounds[1:].tolist(), simple.tolist(), (touches & (counts >= 3)).tolist(),
            (~nonempty).tolist(), strict=True)
    ):
        if ok:
            out.append(([clean[s:e]], [int(sign[k])], boxes[k]))
        elif slow:
            loops = _ring_pieces(list(map(tuple, clean[s:e].tolist())), boxes[k])
            out.append(([np.array(q, dtype=np.int64) for q in loops], [1 if signed_area2(q) > 0 else -1 for q in loops],
                        boxes[k]))
        else:
            if not empty:
                boxes[k].append((*lo[k].tolist(), *hi[k].tolist()))
            out.append(([], [], boxes[k]))
    return out


def _area_signs(pts: np.ndarray, bounds: np.ndarray, ring_of: np.ndarray) -> np.ndarray:
    """The sign of the area of each ring ``pts[bounds[k]:bounds[k + 1]]`` (lattice points), exactly: int64
    shoelace sums relative to each ring's first vertex, exact while the rings lie within 2**29 of it."""
    n = len(pts)
    if not n:
        return np.zeros(len(bounds) - 1, dtype=np.int64)
    counts = np.diff(bounds)
    rel = pts - pts[bounds[:-1][ring_of]]
    nxt = np.arange(1, n + 1)
    nxt[bounds[1:][counts > 0] - 1] = bounds[:-1][counts > 0]
    term = rel[:, 0] * rel[nxt, 1] - rel[nxt, 0] * rel[:, 1]
    total = np.concatenate(([0], np.cumsum(term)))
    return np.sign(total[bounds[1:]] - total[bounds[:-1]])


def _touching_rings(pts: np.ndarray, ring_of: np.ndarray, n_rings: int) -> np.ndarray:
    """(n_rings,) bool: the rings in which some vertex appears twice."""
    touches = np.zeros(n_rings, dtype=bool)
    if len(pts) > 1:
        order = np.lexsort((pts[:, 1], pts[:, 0], ring_of))
        r, p = ring_of[order], pts[order]
        same = (r[1:] == r[:-1]) & np.all(p[1:] == p[:-1], axis=1)
        touches[r[1:][same]] = True
    return touches


def _box(points: list[tuple[int, int]]) -> Box:
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    return min(xs), min(ys), max(xs), max(ys)


def _clean(rings: list[list[tuple[int, int]]]) -> tuple[list[list[tuple[int, int]]], list[list[Box]]]:
    """The rings without repeated, collinear or back-tracking vertices, and for each the boxes around its spikes.

    Between two consecutive kept vertices k0 and k1 of a ring the removed vertices all lie on the line k0-k1.
    When they run from k0 to k1 strictly forwards nothing of the figure was lost there; otherwise the ring went
    out and back (a spike), and the box around k0, the removed vertices and k1 holds everything it lost. (A ring
    left without area gets no box here: the caller boxes it whole or drops it.)
    """
    lengths = np.array([len(r) for r in rings], dtype=np.int64)
    offsets = np.concatenate(([0], np.cumsum(lengths)))
    pts = np.array([p for r in rings for p in r], dtype=np.int64).reshape(-1, 2)
    return _clean_flat(pts, offsets)


def _clean_flat(pts: np.ndarray, offsets: np.ndarray) -> tuple[list[list[tuple[int, int]]], list[list[Box]]]:
    """:func:`_clean` of rings given as :data:`FlatPaths`."""
    n_rings = len(offsets) - 1
    kept = np.flatnonzero(rings_kept(pts, offsets))
    ring_of = np.repeat(np.arange(n_rings), np.diff(offsets))
    counts = np.bincount(ring_of[kept], minlength=n_rings)
    bounds = np.concatenate(([0], np.cumsum(counts))).tolist()
    flat = list(map(tuple, pts[kept].tolist()))
    cleaned = [flat[s:e] for s, e in zip(bounds[:-1], bounds[1:], strict=True)]
    boxes: list[list[Box]] = [[] for _ in range(n_rings)]
    if len(kept) < len(pts):
        for ring, box in _spike_boxes(pts, offsets, kept, ring_of[kept], counts):
            boxes[ring].append(box)
    return cleaned, boxes


def _spike_boxes(
    pts: np.ndarray, offsets: np.ndarray, kept: np.ndarray, kept_ring: np.ndarray, counts: np.ndarray
) -> list[tuple[int, Box]]:
    """(ring, box) for every stretch between consecutive kept vertices that does not run straight forwards."""
    good = counts[kept_ring] >= 3
    kept, kept_ring = kept[good], kept_ring[good]
    if not len(kept):
        return []
    n_ring = np.diff(offsets)[kept_ring]
    nxt = _next_in_ring(kept_ring)
    gap = (kept[nxt] - kept - 1) % n_ring
    g = np.flatnonzero(gap)
    if not len(g):
        return []
    size = gap[g] + 2  # the removed vertices and the kept ones at both ends
    group = np.repeat(np.arange(len(g)), size)
    step = np.arange(len(group)) - np.repeat(np.cumsum(size) - size, size)
    start = kept[g][group]
    base = offsets[kept_ring[g]][group]
    members = (start - base + step) % n_ring[g][group] + base
    run = pts[members]
    d = (pts[kept[nxt[g]]] - pts[kept[g]])[group]
    rel = run - pts[start]
    off_line = d[:, 0] * rel[:, 1] - d[:, 1] * rel[:, 0] != 0
    proj = (rel * d).sum(axis=1)
    backwards = np.concatenate(([False], (group[1:] == group[:-1]) & (np.diff(proj) <= 0)))
    bad = np.bincount(group[off_line | backwards], minlength=len(g)) > 0
    firsts = np.cumsum(size) - size
    lo = np.minimum.reduceat(run, firsts)
    hi = np.maximum.reduceat(run, firsts)
    rings = kept_ring[g].tolist()
    return [(rings[k], (*lo[k].tolist(), *hi[k].tolist())) for k in np.flatnonzero(bad).tolist()]


def _next_in_ring(ring: np.ndarray) -> np.ndarray:
    """Positions of the next entry of the same ring (cyclically) in a list sorted by ring."""
    change = ring[1:] != ring[:-1]
    first = np.concatenate(([True], change))
    last = np.concatenate((change, [True]))
    start = np.flatnonzero(first)
    return np.where(last, start[np.cumsum(first) - 1], np.arange(len(ring)) + 1)


def split_loops(ring: list[tuple[int, int]]) -> list[list[tuple[int, int]]]:
    """Split a closed ring that touches itself at vertices into loops that do not.

    A pinch point of the figure becomes the meeting point of two rings.

    Parameters
    ----------
    ring : list of (int, int)
        The ring's vertices, (x, y), without the closing repeat.

    Returns
    -------
    list of list of (int, int)
        The loops, each touching itself nowhere.
    """
    stack: list[tuple[int, int]] = []
    where: dict[tuple[int, int], int] = {}
    loops = []
    for p in ring:
        j = where.get(p)
        if j is not None:
            loop = stack[j:]
            for q in loop[1:]:
                del where[q]
            del stack[j + 1 :]
            loops.append(loop)
        else:
            where[p] = len(stack)
            stack.append(p)
    loops.append(stack)
    return loops


def signed_area2(ring: list[tuple[int, int]]) -> int:
    """Twice the signed area of a closed ring in (x, y) numbers (positive: counter-clockwise), exactly.

    Parameters
    ----------
    ring : list of (int, int)
        The ring's vertices, (x, y) (a closing repeat adds nothing).

    Returns
    -------
    int
        Twice the signed area.
    """
    s = 0
    px, py = ring[-1]
    for x, y in ring:
        s += px * y - x * py
        px, py = x, y
    return s
