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

Corridor = tuple[int, int, bool, int]  # (first portal, end, outer, a black point of it)
#: Closed paths as one (P, 2) int64 array of points and (K + 1,) offsets: path k is points[offsets[k]:offsets[k+1]].
FlatPaths = tuple[np.ndarray, np.ndarray]


def horizontal_portals(padded: np.ndarray) -> np.ndarray:
    """Flat indices of the left ends of all two-coloured horizontal lattice edges, in raster order.

    Parameters
    ----------
    padded : numpy.ndarray
        (H + 2, W + 2) uint8 mask, 1 = black, with one background pixel all round.

    Returns
    -------
    numpy.ndarray
        (N,) flat indices ``row * wp + col`` into ``padded``, increasing.
    """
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


def corridor_table(padded: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`walk_corridors` with the corridors as one (K, 4) int64 array (first portal, end, outer, black point).

    Parameters
    ----------
    padded : numpy.ndarray
        (H + 2, W + 2) uint8 mask, 1 = black, with one background pixel all round.

    Returns
    -------
    tuple
        ``(bs, ws, table)``: the portals' black and white ends and the corridors' table.
    """
    if _native.core is not None:
        return _native.core.corridors(np.ascontiguousarray(padded, dtype=np.uint8))
    bs, ws, corridors = walk_corridors(padded)
    return bs, ws, np.array(corridors, dtype=np.int64).reshape(-1, 4)


def mask_corridor_table(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`corridor_table` of the mask padded with one background pixel all round, in the padded frame.

    Parameters
    ----------
    mask : numpy.ndarray
        (H, W) uint8 mask, 1 = black, C-contiguous.

    Returns
    -------
    tuple
        ``(bs, ws, table)`` as :func:`corridor_table` gives them for the padded mask; the native core reads the
        mask itself (no padded copy of the image), the pure path pads it.
    """
    if _native.core is not None:
        return _native.core.mask_corridors(np.ascontiguousarray(mask, dtype=np.uint8))
    return corridor_table(pad(mask))


def pad(mask: np.ndarray) -> np.ndarray:
    """The (H + 2, W + 2) uint8 copy of a 0/1 mask with one background pixel all round.

    Parameters
    ----------
    mask : numpy.ndarray
        (H, W) bool or 0/1 mask.

    Returns
    -------
    numpy.ndarray
        The padded mask (a new array).
    """
    h, w = mask.shape
    padded = np.empty((h + 2, w + 2), dtype=np.uint8)  # the border zeroed alone: no page is written twice
    padded[0] = padded[-1] = 0
    padded[:, 0] = padded[:, -1] = 0
    padded[1:-1, 1:-1] = mask
    return padded


def closed_paths(
    bflat: np.ndarray, wflat: np.ndarray, wp: int, corridors: list[Corridor] | np.ndarray
) -> list[list[tuple[int, int]]] | FlatPaths:
    """The shortest closed path of every corridor (:func:`shortest_closed_path`), in image coordinates.

    Parameters
    ----------
    bflat, wflat : numpy.ndarray
        (n,) int64 flat indices of the black and white ends of the portals (as :func:`walk_corridors` gives).
    wp : int
        Row length of the padded mask.
    corridors : list of Corridor, or (K, 4) int array
        Each corridor's portal range, kind and black point (as :func:`corridor_table` gives them).

    Returns
    -------
    list or FlatPaths
        A list of paths (lists of (x, y)) on the pure path, the same paths as :data:`FlatPaths` on the native
        core; :func:`~medialedit.core.raster.loops.ring_loops` takes either.
    """
    if _native.core is not None:
        table = np.asarray(corridors, dtype=np.int64).reshape(-1, 4)
        return _native.core.closed_paths(bflat, wflat, wp, table)
    if isinstance(corridors, np.ndarray):
        corridors = [(f, e, bool(o), b) for f, e, o, b in corridors.tolist()]
    # Padded flat index -> image (x, y), for all portals at once (the padding shifts by one).
    by, bx = np.divmod(bflat, wp)
    wy, wx = np.divmod(wflat, wp)
    bxl, byl, wxl, wyl = (bx - 1).tolist(), (by - 1).tolist(), (wx - 1).tolist(), (wy - 1).tolist()
    return [shortest_closed_path(bxl, byl, wxl, wyl, outer, first, end) for first, end, outer, _ in corridors]


def walk_corridor(
    pix: memoryview | bytes, wp: int, b: int, w: int, seen: set[int], bs: list[int], ws: list[int]
) -> None:
    """Append to ``bs`` and ``ws`` the black and white ends of the portals of the corridor through (b, w).

    The portals come in walking order, starting with (b, w).

    Parameters
    ----------
    pix : memoryview or bytes
        The padded mask as bytes or a uint8 memoryview (1 = black).
    wp : int
        The padded mask's row length.
    b : int
        The black end of the first portal, a flat index.
    w : int
        Its white end, a flat index.
    seen : set of int
        The left ends of the horizontal portals met are added to it.
    bs : list of int
        The black ends are appended to it.
    ws : list of int
        The white ends are appended to it.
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
