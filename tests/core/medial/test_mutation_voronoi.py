"""The Boost wrapper (medialedit.core.medial.voronoi), pinned down for the mutation run of docs/testing.md: the
parabola frame against analytic answers and shapely distances, and every refusal of a corrupted diagram on the
pure path with its own message.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from medialedit import _native
from medialedit.core.errors import SkeletonError
from medialedit.core.medial import voronoi, voronoi_diagram


def test_parabola_frame_of_a_horizontal_directrix():
    focus = np.array([[0.0, 2.0], [0.0, 2.0], [3.0, -4.0]])
    s0 = np.array([[-5.0, 0.0], [5.0, 0.0], [0.0, 0.0]])
    s1 = np.array([[5.0, 0.0], [-5.0, 0.0], [10.0, 0.0]])
    origin, d, n, h = voronoi.parabola_frame(focus, s0, s1)
    np.testing.assert_allclose(origin, [[0, 0], [0, 0], [3, 0]], atol=1e-15)
    np.testing.assert_allclose(d, [[1, 0], [-1, 0], [1, 0]], atol=1e-15)
    np.testing.assert_allclose(n, [[0, 1], [0, 1], [0, -1]], atol=1e-15)  # towards the focus either way
    np.testing.assert_allclose(h, [2, 2, 4], atol=1e-15)


_c = st.floats(-50, 50, allow_nan=False)


@given(_c, _c, _c, _c, _c, _c, st.floats(-30, 30))
def test_parabola_frame_points_are_equidistant_from_focus_and_directrix(fx, fy, ax, ay, bx, by, x):
    a, b, f = np.array([ax, ay]), np.array([bx, by]), np.array([fx, fy])
    length = np.hypot(*(b - a))
    if length < 1.0:
        return
    h_expected = abs((b - a)[0] * (f - a)[1] - (b - a)[1] * (f - a)[0]) / length
    if h_expected < 0.5:
        return
    origin, d, n, h = (v[0] for v in voronoi.parabola_frame(f[None], a[None], b[None]))
    assert h == pytest.approx(h_expected, rel=1e-9)
    assert np.hypot(*d) == pytest.approx(1.0) and abs(d @ n) < 1e-12 and (f - origin) @ n > 0
    assert np.allclose(origin + h * n, f, atol=1e-9)  # the focus is straight above the origin
    p = origin + x * d + (x * x + h * h) / (2 * h) * n
    line = shapely.LineString([a - 1e4 * (b - a), b + 1e4 * (b - a)])
    to_line = shapely.distance(line, shapely.Point(p))
    assert to_line == pytest.approx(np.hypot(*(p - f)), rel=1e-7, abs=1e-7)


def _corrupt(monkeypatch, change):
    monkeypatch.setattr(_native, "core", None)
    real = voronoi.run_boost

    def broken(a, b):
        vxy, edges, flags, cells = real(a, b)
        return change(vxy.copy(), edges.copy(), flags.copy(), cells.copy())

    monkeypatch.setattr(voronoi, "run_boost", broken)


_L = shapely.Polygon([(0, 0), (20, 0), (20, 8), (9, 8), (9, 20), (0, 20)])


def _refused(monkeypatch, change, message: str) -> None:
    _corrupt(monkeypatch, change)
    with pytest.raises(SkeletonError, match=message) as info:
        voronoi_diagram(_L)
    assert "\n" not in str(info.value)


def test_unpaired_twins_are_refused(monkeypatch):
    malformed = "^the Voronoi diagram is malformed \\(twin half-edges are not paired\\)$"

    def twin(v, e, f, c):
        e[2, 3] = 0
        return v, e, f, c

    _refused(monkeypatch, twin, malformed)
    _refused(monkeypatch, lambda v, e, f, c: (v, e[:-1], f[:-1], c), malformed)


def test_a_diagram_with_no_primary_edge_is_refused(monkeypatch):
    def secondary(v, e, f, c):
        f[:, 0] = False
        return v, e, f, c

    _refused(monkeypatch, secondary, "^the Voronoi diagram has no edge inside the figure$")


def test_a_vertex_far_outside_is_refused_by_name(monkeypatch):
    def outside(v, e, f, c):
        # the vertex at the L's convex corner (20, 0) moves 0.5 px outside; its piece's middle stays inside
        k = int(np.argmin(np.hypot(v[:, 0] - 20.0, v[:, 1])))
        assert np.hypot(*(v[k] - (20.0, 0.0))) == 0
        v[k] = (20.5, -0.5)
        return v, e, f, c

    _refused(monkeypatch, outside, "^the Voronoi diagram is broken: a skeleton vertex lies outside the figure$")


def test_a_vertex_not_equidistant_is_refused_with_both_distances(monkeypatch):
    def shifted(v, e, f, c):
        # the vertex nearest (4, 4) (inside, with straight pieces) moves 1e-3 px: still inside
        k = int(np.argmin(np.hypot(v[:, 0] - 4.0, v[:, 1] - 4.0)))
        v[k] += (1e-3, 0.0)
        return v, e, f, c

    _refused(
        monkeypatch, shifted,
        r"^the Voronoi diagram is broken: a vertex is not equidistant from its sites \([0-9.e-]+ vs [0-9.e-]+\)$",
    )


def test_the_kept_diagram_is_the_same_on_both_paths_and_counts_the_raw_output(monkeypatch):
    dg = voronoi_diagram(_L)
    monkeypatch.setattr(_native, "core", None)
    dp = voronoi_diagram(_L)
    a, b = dp.input.segments()
    vxy, edges, flags, cells = voronoi.run_pyvoronoi(a, b)
    assert dp.bare_counts == (len(vxy), len(edges), len(cells)) == dg.bare_counts
    for got, expected in ((dg.vertices, dp.vertices), (dg.pieces, dp.pieces), (dg.piece_sites, dp.piece_sites),
                          (dg.curved, dp.curved)):
        assert got.dtype == expected.dtype and np.array_equal(got, expected)
    # the L: 6 sides and 6 point sites; pieces inside only, each named by its two sites
    assert dp.input.n == 6 and dp.pieces.dtype == np.int64 and dp.piece_sites.dtype == np.int64
    assert shapely.intersects_xy(_L, dp.vertices[:, 0], dp.vertices[:, 1]).all()


def test_an_outside_vertex_is_found_by_its_own_coordinates(monkeypatch):
    def outside(v, e, f, c):
        # the corner (20, 0) moves to (20.5, 0.5): outside, while (0.5, 0.5) (its y twice) is inside
        k = int(np.argmin(np.hypot(v[:, 0] - 20.0, v[:, 1])))
        v[k] = (20.5, 0.5)
        return v, e, f, c

    _refused(monkeypatch, outside, "^the Voronoi diagram is broken: a skeleton vertex lies outside the figure$")


def test_vertices_that_only_start_pieces_are_checked_too(monkeypatch):
    monkeypatch.setattr(_native, "core", None)
    dg = voronoi_diagram(_L)
    starts_only = sorted(set(dg.pieces[:, 0].tolist()) - set(dg.pieces[:, 1].tolist()))
    corners = np.asarray(_L.exterior.coords)[:-1]
    # a corner that only starts pieces, slid 1e-3 px along its side: still on the outline, no longer equidistant
    k0 = next(k for k in starts_only if np.any(np.all(corners == dg.vertices[k], axis=1)))
    i = int(np.flatnonzero(np.all(corners == dg.vertices[k0], axis=1))[0])
    step = corners[(i + 1) % len(corners)] - corners[i]
    target, move = dg.vertices[k0], 1e-3 * step / np.hypot(*step)

    def shifted(v, e, f, c):
        k = int(np.argmin(np.hypot(*(v - target).T)))
        v[k] += move
        return v, e, f, c

    _refused(monkeypatch, shifted, "^the Voronoi diagram is broken: a vertex is not equidistant from its sites")


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_a_kept_vertex_at_infinity_is_refused(monkeypatch):
    # an infinite coordinate keeps a straight piece whose side test still reads positive: refused by name
    monkeypatch.setattr(_native, "core", None)
    a, b = voronoi.prepare_input(_L).segments()
    raw = voronoi.run_boost(a, b)
    messages = set()
    for k in range(len(raw[0])):
        for value in ((np.inf, None), (-np.inf, None), (None, np.inf), (None, -np.inf)):
            v = raw[0].copy()
            for axis, x in enumerate(value):
                if x is not None:
                    v[k, axis] = x
            monkeypatch.setattr(voronoi, "run_boost", lambda a, b, v=v: (v, *raw[1:]))
            try:
                voronoi_diagram(_L)
            except SkeletonError as exc:
                messages.add(str(exc))
    assert "the Voronoi diagram is broken: a kept vertex is not finite" in messages


def test_an_infinite_edge_from_inside_is_refused_by_name(monkeypatch):
    def cut(v, e, f, c):
        inner = (v[:, 0] > 1) & (v[:, 0] < 19) & (v[:, 1] > 1) & (v[:, 1] < 7)
        h = next(h for h in range(0, len(e), 2) if f[h, 0] and e[h, 0] >= 0 and e[h, 1] >= 0 and inner[e[h, 0]])
        e[h, 1] = -1
        e[h + 1, 0] = -1
        return v, e, f, c

    _refused(monkeypatch, cut, "^the Voronoi diagram is broken: an infinite edge reaches into the figure$")


def test_vertices_off_by_far_less_than_the_tolerance_are_accepted(monkeypatch):
    # the tolerance of equidistance is 1e3 * 1e-9 * (largest coordinate): 2e-5 px on the L
    dg = voronoi_diagram(_L)

    def nudged(v, e, f, c):
        inner = (v[:, 0] > 1) & (v[:, 0] < 19) & (v[:, 1] > 1) & (v[:, 1] < 19)
        v[inner] += (1e-6, 0.0)
        return v, e, f, c

    _corrupt(monkeypatch, nudged)
    got = voronoi_diagram(_L)
    assert np.array_equal(got.pieces, dg.pieces) and np.abs(got.vertices - dg.vertices).max() == pytest.approx(1e-6)
