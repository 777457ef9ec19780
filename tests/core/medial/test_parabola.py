"""Parabolic pieces (medialedit.core.medial.parabola): sampling and projection, in arbitrary frames.

Oracles: the parabola's definition (equal distance to the focus and to the directrix line), the local form
y = (x^2 + h^2) / (2 h), dense brute-force sampling for the chord error and for the nearest point.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from medialedit.core.medial.parabola import chord_counts, local_x, project_on_arc, sample_arcs


def _frame(angle: float, h: float, ox: float = 3.0, oy: float = -2.0):
    """A directrix through (ox, oy) at ``angle``, and the focus at height h above it (to its left)."""
    d = np.array([math.cos(angle), math.sin(angle)])
    n = np.array([-d[1], d[0]])
    s0 = np.array([ox, oy]) - 7.0 * d
    s1 = np.array([ox, oy]) + 11.0 * d
    focus = np.array([ox, oy]) + h * n
    return s0, s1, focus, np.array([ox, oy]), d, n


def _on(x: np.ndarray, h: float, origin, d, n) -> np.ndarray:
    """Points of the parabola at local x."""
    x = np.asarray(x, dtype=float)
    y = (x * x + h * h) / (2 * h)
    return origin + x[:, None] * d + y[:, None] * n


def _line_distance(p: np.ndarray, s0: np.ndarray, s1: np.ndarray) -> np.ndarray:
    d = (s1 - s0) / np.hypot(*(s1 - s0))
    rel = p - s0
    return np.abs(rel[:, 0] * d[1] - rel[:, 1] * d[0])


arcs = st.tuples(
    st.floats(-math.pi, math.pi), st.floats(0.2, 30.0), st.floats(-40.0, 40.0), st.floats(-40.0, 40.0),
    st.floats(0.005, 0.5), st.booleans(),
)


@given(arcs)
def test_samples_lie_on_the_parabola_and_keep_the_chord_error(case):
    angle, h, xa, xb, tol, flip = case
    s0, s1, focus, origin, d, n = _frame(angle, h)
    if flip:
        s0, s1 = s1, s0  # the directrix given the other way round: the frame must still face the focus
    p0, p1 = _on([xa, xb], h, origin, d, n)
    counts, xy = sample_arcs(p0[None], p1[None], focus[None], s0[None], s1[None], tol)
    assert counts.shape == (1,) and len(xy) == counts[0] >= 2
    assert np.array_equal(xy[0], p0) and np.array_equal(xy[-1], p1)  # the ends exactly as given
    # the definition: as far from the focus as from the directrix line
    scale = max(1.0, h, abs(xa), abs(xb))
    np.testing.assert_allclose(np.hypot(*(xy - focus).T), _line_distance(xy, s0, s1), atol=1e-9 * scale**2)
    # the local form, and uniform steps in local x
    x = local_x(xy, np.repeat(origin[None], len(xy), 0), np.repeat(d[None], len(xy), 0))
    np.testing.assert_allclose(x, np.linspace(xa, xb, len(xy)), atol=1e-9 * scale)
    # no chord strays more than tol from the arc (dense brute force between each pair of samples)
    for k in range(len(xy) - 1):
        dense = _on(np.linspace(x[k], x[k + 1], 41), h, origin, d, n)
        a, b = xy[k], xy[k + 1]
        ab = b - a
        t = np.clip(((dense - a) @ ab) / max(ab @ ab, 1e-300), 0, 1)
        gap = np.hypot(*(dense - a - t[:, None] * ab).T).max()
        assert gap <= tol * (1 + 1e-9) + 1e-12
    # and no more chords than the bound needs
    assert counts[0] - 1 == max(1, math.ceil(abs(xb - xa) / math.sqrt(8 * h * tol) - 1e-12)) or counts[0] == 2


def test_chord_counts_follow_the_step_bound():
    h = np.array([2.0, 2.0, 0.5, 8.0])
    xa = np.array([0.0, -1.0, 3.0, 0.0])
    xb = np.array([4.0, -1.0, -3.0, 0.1])
    # steps of sqrt(8 h tol): 0.8 for h = 2, tol = 0.04 -> 4 / 0.8 = 5 chords; zero span -> 1
    got = chord_counts(xa, xb, h, 0.04)
    assert got.tolist() == [5, 1, math.ceil(6 / math.sqrt(8 * 0.5 * 0.04)), 1]
    assert got.dtype == np.int64


def test_hull_counts_also_bound_the_notch_at_the_focus():
    h = np.array([1.0, 1.0, 5.0])
    xa = np.array([-10.0, 2.0, -1.0])
    xb = np.array([10.0, 12.0, 0.5])
    tol = 0.02
    plain = chord_counts(xa, xb, h, tol)
    hull = chord_counts(xa, xb, h, tol, hull=True)
    assert np.all(hull >= plain)
    # the arc from -10 to 10 straddles the vertex: r_min = h / 2, u = 10 / h
    straddle = math.ceil(20 * math.sqrt(1 + 100) / math.sqrt(8 * 0.5 * tol))
    assert hull[0] == max(plain[0], straddle)
    # from 2 to 12: r_min at x = 2, u = 12
    r_min = (4 + 1) / 2
    assert hull[1] == max(plain[1], math.ceil(10 * math.sqrt(1 + 144) / math.sqrt(8 * r_min * tol)))


def test_several_arcs_at_once_come_out_arc_by_arc():
    frames = [_frame(0.3, 2.0), _frame(-2.0, 5.0, 10.0, 10.0), _frame(1.0, 0.5)]
    spans = [(-3.0, 4.0), (6.0, -2.0), (0.0, 0.0)]
    heights = (2.0, 5.0, 0.5)
    p0 = np.array([_on([a], h, f[3], f[4], f[5])[0] for f, (a, _), h in zip(frames, spans, heights, strict=True)])
    p1 = np.array([_on([b], h, f[3], f[4], f[5])[0] for f, (_, b), h in zip(frames, spans, heights, strict=True)])
    focus = np.array([f[2] for f in frames])
    s0 = np.array([f[0] for f in frames])
    s1 = np.array([f[1] for f in frames])
    counts, xy = sample_arcs(p0, p1, focus, s0, s1, 0.05)
    assert len(xy) == counts.sum() and counts[2] == 2
    first = np.cumsum(counts) - counts
    np.testing.assert_array_equal(xy[first], p0)
    np.testing.assert_array_equal(xy[first + counts - 1], p1)
    for k, f in enumerate(frames):
        part = xy[first[k] : first[k] + counts[k]]
        np.testing.assert_allclose(np.hypot(*(part - f[2]).T), _line_distance(part, f[0], f[1]), atol=1e-9)


@given(arcs, st.floats(-60, 60), st.floats(-60, 60))
def test_projection_is_the_nearest_point_of_the_arc(case, qx, qy):
    angle, h, xa, xb, _, flip = case
    s0, s1, focus, origin, d, n = _frame(angle, h)
    if flip:
        s0, s1 = s1, s0
    p0, p1 = _on([xa, xb], h, origin, d, n)
    q = origin + qx * d + qy * n
    pt, t = project_on_arc(q, p0, p1, focus, s0, s1)
    assert 0.0 <= t <= 1.0
    # the point is on the arc at parameter t
    expect = _on([xa + t * (xb - xa)], h, origin, d, n)[0]
    scale = max(1.0, h, abs(xa), abs(xb))
    assert np.hypot(*(pt - expect)) <= 1e-7 * scale**2
    # and no point of a dense sampling is nearer
    dense = _on(np.linspace(xa, xb, 4001), h, origin, d, n)
    best = np.hypot(*(dense - q).T).min()
    got = math.hypot(*(pt - q))
    assert got <= best + 1e-7 * scale
    step = math.hypot(*(dense[1] - dense[0])) if len(dense) > 1 else 0.0
    assert got >= best - step - 1e-9


def test_projection_at_the_ends_returns_copies_of_them():
    s0, s1, focus, origin, d, n = _frame(0.0, 2.0)
    p0, p1 = _on([-4.0, 4.0], 2.0, origin, d, n)
    pt, t = project_on_arc(origin - 30.0 * d, p0, p1, focus, s0, s1)
    assert t == 0.0 and np.array_equal(pt, p0) and pt is not p0
    pt, t = project_on_arc(origin + 30.0 * d, p0, p1, focus, s0, s1)
    assert t == 1.0 and np.array_equal(pt, p1) and pt is not p1
    # the vertex of the parabola is the nearest point to the focus
    pt, t = project_on_arc(focus, p0, p1, focus, s0, s1)
    assert pt == pytest.approx(origin + 1.0 * n) and t == pytest.approx(0.5)


def test_projection_on_a_one_point_arc():
    s0, s1, focus, origin, d, n = _frame(0.7, 3.0)
    (p,) = _on([1.5], 3.0, origin, d, n)
    pt, t = project_on_arc(focus, p, p.copy(), focus, s0, s1)
    assert np.array_equal(pt, p) and t in (0.0, 1.0)


def test_local_x_is_the_coordinate_along_the_directrix():
    p = np.array([[3.0, 4.0], [0.0, 0.0], [-1.0, 2.0]])
    origin = np.array([[1.0, 1.0], [0.0, 0.0], [-1.0, 0.0]])
    d = np.array([[1.0, 0.0], [0.6, 0.8], [0.0, -1.0]])
    np.testing.assert_allclose(local_x(p, origin, d), [2.0, 0.0, -2.0])
