"""Parabolic skeleton pieces (a point site against a segment site): sampling and exact projection.

A parabola is held in its local frame (see :func:`medialedit.core.voronoi.parabola_frame`): origin at the foot
of the focus on the directrix, unit direction ``d`` along the directrix, unit normal ``n`` towards the focus,
focus at local (0, h). Its points are (x, (x^2 + h^2) / (2 h)). For a chord spanning ``dx`` in local x, the
largest gap between chord and arc (measured along n, which bounds the perpendicular gap) is dx^2 / (8 h), so
uniform steps of ``sqrt(8 h tol)`` keep every chord within ``tol`` of the arc.
"""

from __future__ import annotations

import numpy as np

from medialedit.core.voronoi import parabola_frame


def local_x(p: np.ndarray, origin: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Local x of points p (k, 2) in frames (origin, d) (k rows each)."""
    return (p[:, 0] - origin[:, 0]) * d[:, 0] + (p[:, 1] - origin[:, 1]) * d[:, 1]


def chord_counts(xa: np.ndarray, xb: np.ndarray, h: np.ndarray, tol: float) -> np.ndarray:
    """Number of chords for arcs from local xa to xb so that no chord strays more than ``tol`` from the arc."""
    step = np.sqrt(8.0 * h * tol)
    return np.maximum(1, np.ceil(np.abs(xb - xa) / step).astype(np.int64))


def sample_arcs(
    p0: np.ndarray, p1: np.ndarray, focus: np.ndarray, s0: np.ndarray, s1: np.ndarray, tol: float
) -> tuple[np.ndarray, np.ndarray]:
    """Sample parabolic arcs from p0 to p1 (both included, given exactly), vectorized.

    Parameters
    ----------
    p0, p1 : (k, 2) arc ends; focus : (k, 2); s0, s1 : (k, 2) the directrix segment; tol : chord deviation.

    Returns
    -------
    counts : (k,) number of samples of each arc (chords + 1); xy : (sum(counts), 2) the samples, arc by arc.
    """
    origin, d, n, h = parabola_frame(focus, s0, s1)
    xa = local_x(p0, origin, d)
    xb = local_x(p1, origin, d)
    m = chord_counts(xa, xb, h, tol)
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
