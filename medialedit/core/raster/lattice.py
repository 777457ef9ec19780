"""The pixel lattice, its boundary corridors and the shortest closed path in each (docs/method.md, step 1).

Private to :mod:`medialedit.core.raster.boundary`. Everything here works on the *padded* mask (one background
pixel all round, so that every lattice point the walk touches exists) and on *flat* point indices
``k = row * wp + col`` of that padded array.

The triangulation: every unit square of four neighbouring lattice points is split by its "\\" diagonal
(top-left to bottom-right), except a square whose two black points are the "/" pair and whose two white
points are the "\\" pair: that one is split by "/", so that the diagonal always joins the black points of a
checkerboard square (figure 8-connected, background 4-connected).

A *portal* is a lattice edge with one black and one white end, written (b, w). Every two-coloured triangle
has exactly two portals and every portal lies in exactly two two-coloured triangles, so the two-coloured
triangles form disjoint closed chains: the corridors, one per ring. The walk goes from a portal (b, w) into
the triangle on the left of b -> w (positive cross product in (x, y) numbers); that triangle's third point t
replaces b when it is black and w when it is white. Going this way the black side is always on the left, so
outer rings come out counter-clockwise in (x, y) numbers and holes clockwise.

Two paths give identical results: on the native core (:mod:`medialedit._native`) :func:`walk_corridors` and
:func:`closed_paths` run in C++ over arrays, otherwise they run :func:`walk_corridor` and
:func:`shortest_closed_path` here, in Python (the cross-check tests compare both on random masks and real
images).
"""

from __future__ import annotations

import numpy as np

from medialedit import _native
from medialedit.core.shape import rings_kept

Corridor = tuple[int, int, bool, int]  # (first portal, end, outer, a black point of it)
#: Closed paths as one (P, 2) int64 array of points and (K + 1,) offsets: path k is points[offsets[k]:offsets[k+1]].
FlatPaths = tuple[np.ndarray, np.ndarray]


def horizontal_portals(padded: np.ndarray) -> np.ndarray:
    """Flat indices of the left ends of all two-coloured horizontal lattice edges, in raster order."""
    wp = padded.shape[1]
    idx = np.flatnonzero(padded[:, 1:] != padded[:, :-1])
    return idx + idx // (wp - 1)


def walk_corridors(padded: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[Corridor]]:
    """The portals of all corridors of the padded mask, one corridor after another.

    The first unseen two-coloured horizontal edge in raster order of each corridor ends, on its right, at the
    corridor's extreme point: black for an outer ring, white for a hole. Its left end (a hole's) or right end
    (an outer ring's) is a black point of the component the ring belongs to.

    Parameters
    ----------
    padded : numpy.ndarray
        (H + 2, W + 2) uint8 mask, 1 = black, with one background pixel all round.

    Returns
    -------
    tuple
        ``(bs, ws, corridors)``: the (n,) int64 flat indices of the black and of the white end of every portal,
        and per corridor its :data:`Corridor` (first portal, end, outer, a black point of it).
    """
    if _native.core is not None:
        bs, ws, table = _native.core.corridors(np.ascontiguousarray(padded, dtype=np.uint8))
        return bs, ws, [(f, e, bool(o), b) for f, e, o, b in table.tolist()]
    wp = padded.shape[1]
    pix = padded.reshape(-1).data  # a memoryview: indexing gives ints, as bytes would, without a copy
    seen: set[int] = set()
    bl: list[int] = []
    wl: list[int] = []
    corridors: list[Corridor] = []
    for s in horizontal_portals(padded).tolist():
        if s in seen:
            continue
        outer = pix[s + 1] == 1
        b, wt = (s + 1, s) if outer else (s, s + 1)
        first = len(bl)
        walk_corridor(pix, wp, b, wt, seen, bl, wl)
        corridors.append((first, len(bl), outer, b))
    return np.asarray(bl, dtype=np.int64), np.asarray(wl, dtype=np.int64), corridors


def closed_paths(
    bflat: np.ndarray, wflat: np.ndarray, wp: int, corridors: list[Corridor]
) -> list[list[tuple[int, int]]] | FlatPaths:
    """The shortest closed path of every corridor (:func:`shortest_closed_path`), in image coordinates.

    Parameters
    ----------
    bflat, wflat : numpy.ndarray
        (n,) int64 flat indices of the black and white ends of the portals (as :func:`walk_corridors` gives).
    wp : int
        Row length of the padded mask.
    corridors : list of Corridor
        Each corridor's portal range, kind and black point.

    Returns
    -------
    list or FlatPaths
        A list of paths (lists of (x, y)) on the pure path, the same paths as :data:`FlatPaths` on the native
        core; :func:`ring_loops` takes either.
    """
    if _native.core is not None:
        table = np.array(corridors, dtype=np.int64).reshape(-1, 4)
        return _native.core.closed_paths(bflat, wflat, wp, table)
    # Padded flat index -> image (x, y), for all portals at once (the padding shifts by one).
    by, bx = np.divmod(bflat, wp)
    wy, wx = np.divmod(wflat, wp)
    bxl, byl, wxl, wyl = (bx - 1).tolist(), (by - 1).tolist(), (wx - 1).tolist(), (wy - 1).tolist()
    return [shortest_closed_path(bxl, byl, wxl, wyl, outer, first, end) for first, end, outer, _ in corridors]


def walk_corridor(
    pix: memoryview | bytes, wp: int, b: int, w: int, seen: set[int], bs: list[int], ws: list[int]
) -> None:
    """Append to ``bs`` and ``ws`` the black and white ends of the portals of the corridor through portal
    (b, w), in walking order, starting with (b, w).

    ``pix`` is the padded mask as bytes or a uint8 memoryview (1 = black), ``wp`` its row length. The left
    ends of the horizontal portals met are added to ``seen``.
    """
    bs.append(b)
    ws.append(w)
    b0, w0 = b, w
    # The third point t of the triangle on the left of b -> w, as an offset from b for each direction d = w - b.
    # A horizontal edge (d = +-1) is a portal seen; on a vertical edge (d = +-wp) the square on the left is
    # split by "\" (t as in the table) unless it is a checkerboard square with black on "/": then t + d.
    third = {1: wp + 1, -1: -wp - 1, wp: -1, -wp: 1, wp + 1: wp, -wp - 1: -wp, wp - 1: -1, 1 - wp: 1}
    while True:
        d = w - b
        t = b + third[d]
        if d == 1:
            seen.add(b)
        elif d == -1:
            seen.add(w)
        elif (d == wp or d == -wp) and pix[t] == 0 and pix[t + d]:
            t += d
        if pix[t]:
            b = t
        else:
            w = t
        if b == b0 and w == w0:
            return
        bs.append(b)
        ws.append(w)


def shortest_closed_path(
    bx: list[int], by: list[int], wx: list[int], wy: list[int], start_black: bool, start: int = 0,
    stop: int | None = None,
) -> list[tuple[int, int]]:
    """The shortest closed path through a closed chain of portals (the funnel / string-pulling algorithm).

    Portal i joins the black point (bx[i], by[i]) on the left of the walking direction to the white point
    (wx[i], wy[i]) on the right. The path starts and ends at the extreme point of the corridor, the black end
    of portal 0 when ``start_black`` (an outer ring) or its white end otherwise (a hole); that point is a
    vertex of the minimal-perimeter polygon. Only the portals ``start:stop`` of the lists are used (portal 0
    above meaning portal ``start``).

    Parameters
    ----------
    bx, by : list of int
        The black ends of the portals, in walking order.
    wx, wy : list of int
        Their white ends.
    start_black : bool
        Start at the black end of the first portal (an outer ring) rather than its white end (a hole).
    start : int, default 0
        The first portal used.
    stop : int or None, default None
        One past the last portal used; None: the end of the lists.

    Returns
    -------
    list of (int, int)
        The path's vertices, the start first, not repeated.

    References
    ----------
    .. [1] D. T. Lee and F. P. Preparata, "Euclidean shortest paths in the presence of rectilinear barriers",
       Networks 14(3), 1984.
    .. [2] J. Hershberger and J. Snoeyink, "Computing minimum length paths of a given homotopy class",
       Computational Geometry 4(2), 1994.
    """
    n = len(bx) if stop is None else stop
    ex, ey = (bx[start], by[start]) if start_black else (wx[start], wy[start])
    side_x, side_y = (bx, by) if start_black else (wx, wy)
    # Leave out the fan of portals around the start point at both ends of the chain.
    lo = start
    while lo < n and side_x[lo] == ex and side_y[lo] == ey:
        lo += 1
    hi = n
    while hi > lo and side_x[hi - 1] == ex and side_y[hi - 1] == ey:
        hi -= 1
    # Portals lo..hi-1, then the start point itself as the last (degenerate) portal.
    lx = bx[lo:hi] + [ex]
    ly = by[lo:hi] + [ey]
    rx = wx[lo:hi] + [ex]
    ry = wy[lo:hi] + [ey]
    m = len(lx)
    path = [(ex, ey)]
    ax, ay = ex, ey  # apex
    plx, ply, prx, pry = ex, ey, ex, ey  # funnel's left (black) and right (white) points
    li = ri = -1
    i = 0
    while i < m:
        x, y = rx[i], ry[i]
        if x != prx or y != pry:
            # Right side: the new white point tightens the funnel when it is not right of the right ray.
            ux, uy = prx - ax, pry - ay
            vx, vy = x - ax, y - ay
            if ux * vy - uy * vx >= 0:
                if (plx == ax and ply == ay) or (plx - ax) * vy - (ply - ay) * vx < 0:
                    prx, pry, ri = x, y, i
                else:
                    # It crosses the left ray: the left point is a vertex of the path.
                    ax, ay = plx, ply
                    path.append((ax, ay))
                    i = li + 1
                    prx, pry, ri = ax, ay, li
                    continue
        x, y = lx[i], ly[i]
        if x != plx or y != ply:
            ux, uy = plx - ax, ply - ay
            vx, vy = x - ax, y - ay
            if ux * vy - uy * vx <= 0:
                if (prx == ax and pry == ay) or (prx - ax) * vy - (pry - ay) * vx > 0:
                    plx, ply, li = x, y, i
                else:
                    ax, ay = prx, pry
                    path.append((ax, ay))
                    i = ri + 1
                    plx, ply, li = ax, ay, ri
                    continue
        i += 1
    if path[-1] == (ex, ey) and len(path) > 1:
        path.pop()
    return path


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
    """Split a closed ring that touches itself at vertices into loops that do not (a pinch point of the
    figure becomes the meeting point of two rings)."""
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
    """Twice the signed area of a closed ring in (x, y) numbers (positive: counter-clockwise), exactly."""
    s = 0
    px, py = ring[-1]
    for x, y in ring:
        s += px * y - x * py
        px, py = x, y
    return s
