"""Parabolic skeleton pieces (a point site against a segment site): sampling and exact projection.

A parabola is held in its local frame (see :func:`medialedit.core.medial.voronoi.parabola_frame`): origin at the foot
of the focus on the directrix, unit direction ``d`` along the directrix, unit normal ``n`` towards the focus,
focus at local (0, h). Its points are (x, (x^2 + h^2) / (2 h)). For a chord spanning ``dx`` in local x, the
largest gap between chord and arc (measured along n, which bounds the perpendicular gap) is dx^2 / (8 h), so
uniform steps of ``sqrt(8 h tol)`` keep every chord within ``tol`` of the arc.
"""

from __future__ import annotations

import numpy as np

from medialedit.core.medial.voronoi import parabola_frame

#: Largest distance (px) between a parabolic arc of the skeleton and the chords of its samples.
CHORD_TOLERANCE = 0.05


def local_x(p: np.ndarray, origin: np.ndarray, d: np.ndarray) -> np.ndarray:
    """The local x of points in parabola frames, row by row.

    Parameters
    ----------
    p : ndarray (k, 2)
        The points.
    origin : ndarray (k, 2)
        The frames' origins (the feet of the foci on the directrices).
    d : ndarray (k, 2)
        The frames' unit directions along the directrices.

    Returns
    -------
    ndarray (k,)
        ``(p - origin) . d`` per row.
    """
    return (p[:, 0] - origin[:, 0]) * d[:, 0] + (p[:, 1] - origin[:, 1]) * d[:, 1]


def chord_counts(xa: np.ndarray, xb: np.ndarray, h: np.ndarray, tol: float, hull: bool = False) -> np.ndarray:
    """Number of uniform chords (in local x) for arcs from xa to xb, keeping promises within ``tol``.

    1. No chord strays more than ``tol`` from the arc: steps of at most sqrt(8 h tol).
    2. Only with ``hull`` (for rebuilding the figure from circles): the convex hull of the circles at a
       chord's two ends (all circles of the arc pass through the focus) fills the notch that their union
       leaves at the focus by at most ``tol``. That depth is about D^2 / (8 r) for centres D apart on
       circles of radius r, so the arc length between samples stays below sqrt(8 r_min tol), r_min the
       arc's smallest radius; the arc length of a step dx is at most dx * sqrt(1 + u^2), u the largest
       |x| / h on the arc.

    Parameters
    ----------
    xa, xb : ndarray (k,)
        The arcs' ends in local x.
    h : ndarray (k,)
        The foci's distances from their directrices.
    tol : float
        The promise, in pixels.
    hull : bool, default False
        Also keep promise 2.

    Returns
    -------
    ndarray (k,) int64
        The number of chords of each arc, at least 1.
    """
    dx = np.abs(xb - xa)
    m_chord = np.ceil(dx / np.sqrt(8.0 * h * tol))
    if not hull:
        return np.maximum(1, m_chord).astype(np.int64)
    straddles = (xa <= 0) != (xb <= 0)
    xmin = np.where(straddles, 0.0, np.minimum(np.abs(xa), np.abs(xb)))
    r_min = (xmin * xmin + h * h) / (2.0 * h)
    u = np.maximum(np.abs(xa), np.abs(xb)) / h
    m_hull = np.ceil(dx * np.sqrt(1.0 + u * u) / np.sqrt(8.0 * r_min * tol))
    return np.maximum(1, np.maximum(m_chord, m_hull)).astype(np.int64)


def sample_arcs(
    p0: np.ndarray, p1: np.ndarray, focus: np.ndarray, s0: np.ndarray, s1: np.ndarray, tol: float,
    hull: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """Sample parabolic arcs from p0 to p1 (both included, given exactly), vectorized.

    Parameters
    ----------
    p0, p1 : ndarray (k, 2)
        The arc ends.
    focus : ndarray (k, 2)
        The foci (the point sites).
    s0, s1 : ndarray (k, 2)
        The ends of the directrix segments (the segment sites).
    tol : float
        The largest chord deviation, in pixels.
    hull : bool, default False
        Also bound the notch filled by the hulls of consecutive circles (see :func:`chord_counts`).

    Returns
    -------
    counts : ndarray (k,) int64
        The number of samples of each arc (chords + 1).
    xy : ndarray (sum(counts), 2)
        The samples, arc by arc.
    """
    origin, d, n, h = parabola_frame(focus, s0, s1)
    xa = local_x(p0, origin, d)
    xb = local_x(p1, origin, d)
    m = chord_counts(xa, xb, h, tol, hull)
    counts = m + 1
    arc = np.repeat(np.arange(len(m)), counts)
    first = np.cumsum(counts) - counts
    k = np.arange(counts.sum()) - first[arc]
    t = k / m[arc]
    x = xa[arc] + (xb - xa)[arc] * t
    y = (x * x + h[arc] ** 2) / (2.0 * h[arc])
    xy = origin[arc] + x[:, None] * d[arc] + y[:, None] * n[arc]
    # the ends exactly as Boost gave them (the nodes must match bit for bit)
    xy[first] = p0
    xy[first + m] = p1
    return counts, xy


def project_on_arc(
    q: np.ndarray, p0: np.ndarray, p1: np.ndarray, focus: np.ndarray, s0: np.ndarray, s1: np.ndarray
) -> tuple[np.ndarray, float]:
    """The point of one parabolic arc (p0 to p1) nearest to q, and its parameter t in [0, 1] (local x).

    Solves the cubic x^3 + (3 h^2 - 2 h qy) x - 2 h^2 qx = 0 (the derivative of the squared distance) in the
    arc's local frame and compares its real roots inside the arc with the two ends.

    Parameters
    ----------
    q : ndarray (2,)
        The query point.
    p0, p1 : ndarray (2,)
        The arc's ends.
    focus : ndarray (2,)
        Its focus (the point site).
    s0, s1 : ndarray (2,)
        The ends of its directrix segment (the segment site).

    Returns
    -------
    point : ndarray (2,)
        The nearest point of the arc.
    t : float
        Its position, 0 at ``p0`` and 1 at ``p1``, linear in local x.
    """
    origin, d, n, h = (a[0] for a in parabola_frame(focus[None], s0[None], s1[None]))
    rel = q - origin
    qx, qy = rel @ d, rel @ n
    xa, xb = (p0 - origin) @ d, (p1 - origin) @ d
    lo, hi = min(xa, xb), max(xa, xb)
    roots = np.roots([1.0, 0.0, 3 * h * h - 2 * h * qy, -2 * h * h * qx])
    cands = [xa, xb] + [r.real for r in roots if abs(r.imag) < 1e-9 * max(1.0, abs(r.real)) and lo <= r.real <= hi]
    xs = np.array(cands)
    ys = (xs * xs + h * h) / (2 * h)
    dist = (xs - qx) ** 2 + (ys - qy) ** 2
    k = int(np.argmin(dist))
    if k == 0:
        return p0.copy(), 0.0
    if k == 1:
        return p1.copy(), 1.0
    pt = origin + xs[k] * d + ys[k] * n
    t = 0.0 if xb == xa else float((xs[k] - xa) / (xb - xa))
    return pt, t
