"""The pixel lattice, its boundary corridors and the shortest closed path in each (method.md, step 1).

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
"""

from __future__ import annotations

from collections import deque

import numpy as np


def horizontal_portals(padded: np.ndarray) -> np.ndarray:
    """Flat indices of the left ends of all two-coloured horizontal lattice edges, in raster order."""
    wp = padded.shape[1]
    idx = np.flatnonzero(padded[:, 1:] != padded[:, :-1])
    return idx + idx // (wp - 1)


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
    down_right = wp + 1
    down_left = wp - 1
    while True:
        d = w - b
        # The third point t of the triangle on the left of b -> w.
        if d == 1:
            seen.add(b)
            t = w + wp
        elif d == -1:
            seen.add(w)
            t = w - wp
        elif d == wp:
            # Vertical edge going down; the square on its left (x - 1). Its diagonal is "\" (t = b - 1)
            # unless it is a checkerboard square with black on "/", which joins b and w - 1.
            t = b - 1
            if pix[t] == 0 and pix[w - 1]:
                t = w - 1
        elif d == -wp:
            t = b + 1
            if pix[t] == 0 and pix[w + 1]:
                t = w + 1
        elif d == down_right:
            t = b + wp
        elif d == -down_right:
            t = b - wp
        elif d == down_left:
            t = b - 1
        else:  # d == -down_left: up and to the right
            t = b + 1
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
    vertex of the minimal-perimeter polygon. Returns the path's vertices, the start first, not repeated.
    Only the portals ``start:stop`` of the lists are used (portal 0 above meaning portal ``start``).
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


def clean_ring(ring: list[tuple[int, int]]) -> list[tuple[int, int]]:
    """Remove repeated and collinear vertices of a closed ring, and zero-width spikes (a reversal along a line).

    The ring is a list of integer points without the closing repeat; the result may have fewer than three
    points, meaning the ring had no area.
    """
    return _clean(ring, [])


def ring_loops(path: list[tuple[int, int]]) -> tuple[list[list[tuple[int, int]]], list[Box]]:
    """The loops of area of a closed shortest path, and boxes around whatever of zero width was cut off.

    The path is cleaned (:func:`clean_ring`), split where it touches itself (:func:`split_loops`) and each
    loop cleaned again; loops without area are left out. Only inside the boxes (a spike's, a lost loop's, a
    pinch point's) can pixels of the corridor end up outside the figure (black) or inside it (white); no
    boxes means nothing was lost.
    """
    boxes: list[Box] = []
    ring = _clean(path, boxes)
    pieces = split_loops(ring) if len(ring) >= 3 else [ring]
    loops = []
    for piece in pieces:
        loop = _clean(piece, boxes) if len(pieces) > 1 else piece
        if len(loop) >= 3 and signed_area2(loop) != 0:
            loops.append(loop)
        elif piece:
            boxes.append(_box(piece))
    if len(pieces) > 1:
        boxes.extend((x, y, x, y) for x, y in set(pieces[0]) & set(p for q in pieces[1:] for p in q))
    return loops, boxes


def _box(points: list[tuple[int, int]]) -> Box:
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    return min(xs), min(ys), max(xs), max(ys)


def _clean(ring: list[tuple[int, int]], boxes: list[Box]) -> list[tuple[int, int]]:
    """The cleaned ring (see :func:`clean_ring`); adds to ``boxes`` a box around every spike removed."""
    out: deque[tuple[int, int]] = deque()
    for p in ring:
        _push(out, p, boxes)
    if len(out) >= 2:
        _push(out, out[0], boxes)  # around the seam once more ...
        if len(out) >= 2 and out[-1] == out[0]:
            out.pop()  # ... without the closing repeat
    # Close the seam, where the first vertex meets the last, until nothing changes there.
    while len(out) >= 3:
        if out[-1] == out[0]:
            out.pop()
        elif _collinear(out[-2], out[-1], out[0]):
            _note(out[-2], out[-1], out[0], boxes)
            out.pop()
        elif _collinear(out[-1], out[0], out[1]):
            _note(out[-1], out[0], out[1], boxes)
            out.popleft()
        else:
            break
    return list(out)


def _collinear(p: tuple[int, int], q: tuple[int, int], r: tuple[int, int]) -> bool:
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]) == 0


def _note(p: tuple[int, int], q: tuple[int, int], r: tuple[int, int], boxes: list[Box]) -> None:
    """q (between p and r, collinear) is about to go: if the ring turned back there, a spike goes too."""
    if (q[0] - p[0]) * (r[0] - q[0]) + (q[1] - p[1]) * (r[1] - q[1]) <= 0:
        boxes.append(_box([p, q, r]))


def _push(out: deque[tuple[int, int]], p: tuple[int, int], boxes: list[Box]) -> None:
    """Append p, first popping the vertices it makes collinear (noting the spikes among them)."""
    if out and out[-1] == p:
        return
    while len(out) >= 2 and _collinear(out[-2], out[-1], p):
        _note(out[-2], out[-1], p, boxes)
        out.pop()
        if out[-1] == p:
            return
    out.append(p)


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
