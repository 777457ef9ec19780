"""The Boost wrapper (medialedit.core.medial.voronoi): the kept diagram's own guarantees, and refusals of corrupted
diagrams."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from medialedit import _native
from medialedit.core.errors import SkeletonError
from medialedit.core.medial import voronoi, voronoi_diagram


def _site_distance(p: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Distances from points to sites (x0, y0, x1, y1) by shapely: a segment, or a point when both ends agree."""
    point = (s[:, 0] == s[:, 2]) & (s[:, 1] == s[:, 3])
    geoms = np.where(point, shapely.points(s[:, :2]), shapely.linestrings(s.reshape(-1, 2, 2)))
    return shapely.distance(shapely.points(p), geoms)


def test_diagram_vertices_are_equidistant_and_inside():
    fig = shapely.Polygon([(0, 0), (20, 0), (20, 8), (9, 8), (9, 20), (0, 20)]).difference(shapely.box(3, 3, 6, 6))
    dg = voronoi_diagram(fig)
    sites = dg.input.sites()
    v = dg.vertices
    for k in (0, 1):
        ends = dg.pieces[:, k]
        d0 = _site_distance(v[ends], sites[dg.piece_sites[:, 0]])
        d1 = _site_distance(v[ends], sites[dg.piece_sites[:, 1]])
        np.testing.assert_allclose(d0, d1, rtol=1e-12, atol=1e-12)
    assert shapely.intersects_xy(fig, v[:, 0], v[:, 1]).all()
    # both kinds of pieces are there: straight ones and parabolas (around the reflex corner and the hole)
    assert dg.curved.any() and (~dg.curved).any()
    # no secondary edge is kept: no piece between a side and its own endpoint
    n = dg.input.n
    seg, pt = dg.piece_sites.min(axis=1), dg.piece_sites.max(axis=1)
    mixed = (seg < n) & (pt >= n)
    own = (pt[mixed] - n == seg[mixed]) | (pt[mixed] - n == dg.input.next[seg[mixed]])
    assert not own.any()


def _corrupt(monkeypatch, change):
    monkeypatch.setattr(_native, "core", None)  # natively the checks run in C++: tests/core/native/test_native_kept.py
    real = voronoi.run_boost

    def broken(a, b):
        vxy, edges, flags, cells = real(a, b)
        return change(vxy.copy(), edges.copy(), flags, cells)

    monkeypatch.setattr(voronoi, "run_boost", broken)


_L = shapely.Polygon([(0, 0), (20, 0), (20, 8), (9, 8), (9, 20), (0, 20)])


def test_a_diagram_with_moved_vertices_is_refused(monkeypatch):
    rng = np.random.default_rng(0)
    _corrupt(monkeypatch, lambda v, e, f, c: (v + rng.normal(0, 1e-3, v.shape), e, f, c))
    with pytest.raises(SkeletonError, match="equidistant|outside"):
        voronoi_diagram(_L)


def test_a_diagram_with_a_vertex_outside_is_refused(monkeypatch):
    def outside(v, e, f, c):
        inner = int(np.argmax(v[:, 0] + v[:, 1] * 0.01 - 100 * (v[:, 0] > 19)))  # some vertex inside
        v[inner] = (100.0, 100.0)
        return v, e, f, c

    _corrupt(monkeypatch, outside)
    with pytest.raises(SkeletonError):
        voronoi_diagram(_L)


def test_an_infinite_edge_inside_the_figure_is_refused(monkeypatch):
    def cut(v, e, f, c):
        # make one primary edge between two inner vertices infinite at one end
        inner = (v[:, 0] > 1) & (v[:, 0] < 19) & (v[:, 1] > 1) & (v[:, 1] < 7)
        for h in range(0, len(e), 2):
            if f[h, 0] and e[h, 0] >= 0 and e[h, 1] >= 0 and inner[e[h, 0]] and inner[e[h, 1]]:
                e[h, 1] = -1
                e[h + 1, 0] = -1
                break
        return v, e, f, c

    _corrupt(monkeypatch, cut)
    with pytest.raises(SkeletonError, match="infinite"):
        voronoi_diagram(_L)
