"""The law of the joint disk: the fraction of a rotation that each point of the disk turns by.

The fraction goes from 0 on the arc bordering the rest to 1 on the arc bordering the turned part, linearly in the
angle across the gaps between the arcs (:func:`disk_fraction`), so the texture bends through the joint instead of
tearing. Angles are radians of atan2 in (x, y) numbers.
"""

from __future__ import annotations

import math

import numpy as np

TWO_PI = 2.0 * math.pi


def disk_fraction(theta: np.ndarray, rest_arc: tuple[float, float], moving_arc: tuple[float, float]) -> np.ndarray:
    """The fraction of the rotation (0..1) for disk points at angles ``theta`` (radians, atan2 in (x, y)).

    1 on the moving arc (it wins where the arcs overlap: the turned part lies on top), 0 on the rest arc,
    and in each gap between the arcs linear in the angle from the value of the arc before it to the value of
    the arc after it.

    Parameters
    ----------
    theta : ndarray
        The angles, in radians.
    rest_arc, moving_arc : (float, float)
        The arcs (start, width) in radians bordering the rest and the turned part.

    Returns
    -------
    ndarray
        The fractions, shaped like ``theta``.
    """
    theta = np.asarray(theta, dtype=float)
    shape = theta.shape
    theta = _angles(theta.ravel())
    r0, rw = rest_arc
    m0, mw = moving_arc
    r0, m0, r1, m1 = r0 % TWO_PI, m0 % TWO_PI, (r0 + rw) % TWO_PI, (m0 + mw) % TWO_PI
    in_m = _turned(theta - m0) <= mw
    out = in_m.astype(float)  # 1 on the moving arc, 0 on the rest arc (set below in the gaps only)
    k = np.flatnonzero(~in_m)
    k = k[~(_turned(theta[k] - r0) <= rw)]
    if k.size:
        th = theta[k]
        # gap: back to the end of the previous arc, forward to the start of the next
        back_r, back_m = _turned(th - r1), _turned(th - m1)
        fwd_r, fwd_m = _turned(r0 - th), _turned(m0 - th)
        v0 = np.where(back_m < back_r, 1.0, 0.0)
        db = np.minimum(back_r, back_m)
        v1 = np.where(fwd_m < fwd_r, 1.0, 0.0)
        df = np.minimum(fwd_r, fwd_m)
        total = db + df
        out[k] = v0 + (v1 - v0) * np.divide(db, total, out=np.zeros_like(db), where=total > 0)
    return out.reshape(shape)


def _angles(theta: np.ndarray) -> np.ndarray:
    """``theta % (2 pi)``, the same numbers, without the slow remainder when every angle lies within 2 pi of 0
    (atan2's do); -0 may stay -0, which no difference or comparison here tells from 0."""
    if theta.size and float(np.abs(theta).max()) < TWO_PI:
        return _turned(theta.copy())
    return theta % TWO_PI


def _turned(a: np.ndarray) -> np.ndarray:
    """Angles ``a`` in (-2 pi, 2 pi) brought into [0, 2 pi) in place (``a`` is a temporary of the caller's), as
    ``a % (2 pi)`` but without the slow remainder."""
    np.add(a, TWO_PI, out=a, where=a < 0.0)
    return a


def cos_sin(t: np.ndarray, phi: float) -> tuple[np.ndarray, np.ndarray]:
    """``np.cos(t), np.sin(t)`` of turns that are mostly 0 or ``phi``, evaluated only at the others.

    The rest's and the moving part's arcs of the disk turn by 0 and ``phi``: cos(+-0) = 1 and sin(+-0) = +-0
    exactly, and ``phi``'s are computed once.

    Parameters
    ----------
    t : ndarray
        The turns, in radians.
    phi : float
        The whole turn, in radians.

    Returns
    -------
    cos, sin : ndarray
        Shaped like ``t``; the same numbers as ``np.cos(t)`` and ``np.sin(t)``.
    """
    full = t == phi
    c = np.where(full, math.cos(phi), 1.0)
    s = np.where(full, math.sin(phi), t)
    k = np.flatnonzero(~full & (t != 0.0))
    c[k] = np.cos(t[k])
    s[k] = np.sin(t[k])
    return c, s


__all__ = ["TWO_PI", "cos_sin", "disk_fraction"]
