"""The exact skeleton: radii against shapely distances, textbook shapes, graph queries, walks."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from medialedit.core.errors import SkeletonError
from medialedit.core.medial import CHORD_TOLERANCE, build_skeleton


def _radius_ok(sk, figure) -> None:
    xy = sk.points[:, :2]
    assert shapely.intersects_xy(figure, xy[:, 0], xy[:, 1]).all() or np.all(
        shapely.distance(figure, shapely.points(xy)) < 1e-9
    )
    d = shapely.distance(figure.boundary, shapely.points(xy))
    np.testing.assert_allclose(sk.points[:, 2], d, rtol=1e-6, atol=1e-9)


def test_rectangle_textbook_skeleton():
    fig = shapely.box(0, 0, 10, 4)
    sk = build_skeleton(fig)
    sk.check()
    # one middle segment from (2, 2) to (8, 2) and four corner branches
    deg = sk.node_degree
    assert sorted(deg.tolist()) == [1, 1, 1, 1, 3, 3]
    inner = sk.nodes[deg == 3]
    np.testing.assert_allclose(sorted(inner[:, 0]), [2, 8])
    np.testing.assert_allclose(inner[:, 1], [2, 2])
    np.testing.assert_allclose(sk.node_radius[deg == 3], [2, 2])
    ends = sk.nodes[deg == 1]
    assert {tuple(p) for p in ends.tolist()} == {(0, 0), (10, 0), (10, 4), (0, 4)}
    np.testing.assert_array_equal(sk.node_radius[deg == 1], 0)
    assert sk.n_edges == 5 and sk.cycle_count() == 0
    _radius_ok(sk, fig)


def test_l_shape_has_parabola_and_correct_radii():
    fig = shapely.Polygon([(0, 0), (10, 0), (10, 3), (3, 3), (3, 10), (0, 10)])
    sk = build_skeleton(fig)
    sk.check()
    assert sk.piece_curved.any()
    _radius_ok(sk, fig)
    # parabola samples: chords stay within the tolerance of the true arc (midpoints have the right radius)
    for q in np.flatnonzero(sk.piece_curved):
        pts = sk.piece_points(q)
        mid = 0.5 * (pts[1:, :2] + pts[:-1, :2])
        d = shapely.distance(fig.boundary, shapely.points(mid))
        focus = sk.sites[[s for s in sk.piece_sites[q] if sk.site_is_point[s]][0], :2]
        df = np.hypot(*(mid - focus).T)
        # on the arc, distance to boundary == distance to focus; a chord point strays by at most the tolerance
        assert np.all(np.abs(df - d) <= 2 * CHORD_TOLERANCE)


def test_ring_cycles_equal_holes():
    outer = shapely.Point(0, 0).buffer(20, quad_segs=8)
    holes = shapely.Point(-8, 0).buffer(4, quad_segs=4).union(shapely.box(5, -3, 12, 3))
    fig = shapely.set_precision(outer.difference(holes), 1.0)
    sk = build_skeleton(fig)
    sk.check()
    assert sk.cycle_count() == 2
    _radius_ok(sk, fig)


def test_two_components():
    fig = shapely.MultiPolygon([shapely.box(0, 0, 10, 4), shapely.box(20, 0, 26, 30)])
    sk = build_skeleton(fig)
    sk.check()
    assert len(np.unique(sk.components())) == 2


def test_non_integer_figure_is_scaled():
    fig = shapely.Polygon([(0.3, 0.1), (10.7, 0.2), (10.1, 5.55), (0.2, 4.9)])
    sk = build_skeleton(fig)
    assert sk.scale == 1024
    sk.check()
    assert shapely.hausdorff_distance(sk.figure, fig) < 1e-3
    _radius_ok(sk, sk.figure)


def _cross() -> shapely.Polygon:
    return shapely.box(-30, -5, 30, 5).union(shapely.box(-5, -30, 5, 30))


def test_nearest_point_inside_edge_and_snap():
    sk = build_skeleton(_cross())
    p = sk.nearest_point(15.0, 1.0)
    assert p.node is None and p.edge is not None
    assert p.x == pytest.approx(15.0) and p.y == pytest.approx(0.0) and p.r == pytest.approx(5.0)
    assert p.distance == pytest.approx(1.0)
    assert sorted(p.tangents[:, 1].tolist()) == pytest.approx([-5.0, 5.0])
    # the centre of the cross is not a Voronoi vertex of degree 4 with a radius of 5... find nodes near it
    centre = sk.nearest_point(0.0, 0.0, snap=20.0)
    assert centre.node is not None
    assert np.hypot(centre.x, centre.y) <= np.hypot(*(sk.nodes - 0).T).min() + 1e-12


def test_sides_and_walk_on_cross():
    sk = build_skeleton(_cross())
    p = sk.nearest_point(15.0, 0.5)
    sides = sk.sides(p)
    assert len(sides) == 2
    towards_tip = max(sides, key=lambda s: sk.nodes[s.towards][0])
    w = sk.walk(p, towards_tip)
    assert not w.returned and w.partial_edge == p.edge
    # the fragment is the arm's end: all its nodes lie beyond x = 15
    assert np.all(sk.nodes[w.nodes][:, 0] > 15.0)
    other = next(s for s in sides if s is not towards_tip)
    w2 = sk.walk(p, other)
    assert not w2.returned
    assert set(w.edges.tolist()).isdisjoint(w2.edges.tolist())
    assert len(w.edges) + len(w2.edges) + 1 == sk.n_edges
    # tangents on a side: left then right of the travel direction
    for s in sides:
        direction = sk.nodes[s.towards] - p.xy
        rel = s.tangents - p.xy
        cross = direction[0] * rel[:, 1] - direction[1] * rel[:, 0]
        assert cross[0] > 0 > cross[1]


def test_walk_on_loop_returns():
    fig = shapely.box(0, 0, 40, 40).difference(shapely.box(10, 10, 30, 30))
    sk = build_skeleton(fig)
    p = sk.nearest_point(20.0, 5.0)
    for s in sk.sides(p):
        assert sk.walk(p, s).returned
    # a corner branch does not return
    tip = sk.nearest_point(1.0, 1.0, snap=2.0)
    assert tip.node is not None and sk.node_radius[tip.node] == 0
    (side,) = sk.sides(tip)
    assert not sk.walk(tip, side).returned


def test_sites_of_edges():
    fig = shapely.box(0, 0, 10, 4)
    sk = build_skeleton(fig)
    everything = sk.sites_of(np.arange(sk.n_edges))
    # all four sides are used; point sites of convex corners are not
    assert set(np.flatnonzero(~sk.site_is_point).tolist()) <= set(everything.tolist())


def test_refuses_garbage(monkeypatch):
    from medialedit.core.errors import FigureError
    from medialedit.core.medial import voronoi

    with pytest.raises(FigureError):
        build_skeleton(shapely.Polygon())
    with pytest.raises(FigureError):
        build_skeleton(shapely.box(0, 0, 3e9, 1))
    # a diagram that fails its checks is refused with a SkeletonError, never turned into a wrong skeleton
    from medialedit import _native

    monkeypatch.setattr(_native, "core", None)  # natively the checks run in C++: tests/core/native/test_native_kept.py
    real = voronoi.run_boost
    monkeypatch.setattr(voronoi, "run_boost", lambda a, b: (lambda v, e, f, c: (v + 0.25, e, f, c))(*real(a, b)))
    with pytest.raises(SkeletonError, match="^the Voronoi diagram is broken: ") as info:
        build_skeleton(shapely.box(0, 0, 10, 4))
    assert "\n" not in str(info.value)


def _h_shape() -> shapely.Polygon:
    return shapely.box(0, 0, 10, 60).union(shapely.box(40, 0, 50, 60)).union(shapely.box(10, 25, 40, 35))


def test_walk_from_a_branch_node_of_an_h():
    sk = build_skeleton(_h_shape())
    sk.check()
    # the bar meets the left post at a node near (5, 30): the walk into the bar takes the right post along
    node = sk.nearest_point(5.0, 30.0, snap=3.0)
    assert node.node is not None and sk.node_degree[node.node] >= 3
    sides = sk.sides(node)
    assert len(sides) == sk.node_degree[node.node]
    into_bar = max(sides, key=lambda s: sk.edge_points(s.edge)[:, 0].max())
    w = sk.walk(node, into_bar)
    assert not w.returned and w.partial_edge is None
    reached = np.vstack([sk.edge_points(e)[:, :2] for e in w.edges])
    assert reached[:, 0].min() >= 5.0 - 1e-9 and reached[:, 0].max() > 40  # the bar and the right post
    # and the other sides lead into the left post only
    for s in sides:
        if s is not into_bar:
            pts = np.vstack([sk.edge_points(e)[:, :2] for e in sk.walk(node, s).edges])
            assert pts[:, 0].max() <= 10.0
    # the fragments of all sides partition the edges
    parts = [set(sk.walk(node, s).edges.tolist()) for s in sides]
    assert sum(len(p) for p in parts) == sk.n_edges and set().union(*parts) == set(range(sk.n_edges))


def test_snap_chooses_a_node_only_within_the_radius():
    sk = build_skeleton(_h_shape())
    node = sk.nearest_point(5.0, 30.0, snap=3.0)
    on_edge = sk.nearest_point(*(node.xy + np.array([0.0, 2.0])))  # a skeleton point just beside the node
    assert on_edge.node is None
    gap = float(np.hypot(*(on_edge.xy - node.xy)))
    assert 0.5 < gap < 3.0
    q = on_edge.xy
    assert sk.nearest_point(*q, snap=gap + 0.1).node == node.node
    p = sk.nearest_point(*q, snap=gap - 0.1)
    assert p.node is None and p.distance < 1e-9 and p.edge == on_edge.edge
    # a point inside an edge has two tangents, at distance r, on the two sites of its piece
    assert p.tangents.shape == (2, 2) and len(p.sites) == 2
    np.testing.assert_allclose(np.hypot(*(p.tangents - p.xy).T), p.r)


def _dense_skeleton(sk, step: float = 0.01) -> np.ndarray:
    """Points every ``step`` px along the true pieces (parabolas from focus and directrix)."""
    from medialedit.core.medial.parabola import sample_arcs

    out = [sk.nodes]
    for q in range(len(sk.piece_edge)):
        pts = sk.piece_points(q)
        a, b = pts[0, :2], pts[-1, :2]
        if sk.piece_curved[q]:
            s0, s1 = sk.piece_sites[q]
            f, seg = (s0, s1) if sk.site_is_point[s0] else (s1, s0)
            _, xy = sample_arcs(a[None], b[None], sk.sites[f, :2][None], sk.sites[seg, :2][None],
                                sk.sites[seg, 2:][None], 1e-6)
        else:
            n = max(2, int(np.hypot(*(b - a)) / step) + 1)
            xy = a + np.linspace(0, 1, n)[:, None] * (b - a)
        out.append(xy)
    return np.vstack(out)


def test_nearest_point_is_the_true_nearest():
    fig = shapely.Polygon([(0, 0), (40, 0), (40, 12), (14, 12), (14, 40), (0, 40)]).difference(shapely.box(4, 4, 9, 9))
    sk = build_skeleton(fig)
    dense = _dense_skeleton(sk)
    rng = np.random.default_rng(3)
    for x, y in rng.uniform(-5, 45, size=(60, 2)):
        p = sk.nearest_point(x, y)
        best = np.hypot(*(dense - (x, y)).T).min()
        assert p.distance <= best + 1e-6  # never worse than the dense brute force
        assert p.distance >= best - 0.01  # and a real point of the skeleton (within the sampling step)
        assert p.distance == pytest.approx(np.hypot(p.x - x, p.y - y))
        assert p.r == pytest.approx(shapely.distance(fig.boundary, shapely.Point(p.x, p.y)), rel=1e-6, abs=1e-9)


@pytest.mark.parametrize(
    "fig, components, cycles",
    [
        # two squares touching at a corner: two parts, the skeleton does not run through the corner
        (shapely.MultiPolygon([shapely.box(0, 0, 10, 10), shapely.box(10, 10, 20, 20)]), 2, 0),
        # a hole touching the exterior at one point: the interior has no loop around it
        (shapely.Polygon([(0, 0), (20, 0), (20, 20), (0, 20)], [[(0, 10), (10, 5), (10, 15)]]), 1, 0),
        # two holes touching each other: one loop around both
        (shapely.Polygon([(0, 0), (30, 0), (30, 20), (0, 20)],
                         [[(5, 5), (15, 10), (5, 15)], [(15, 10), (25, 5), (25, 15)]]), 1, 1),
        # the same, off the integer grid (scaled path)
        (shapely.Polygon([(0.5, 0), (20, 0), (20, 20), (0.5, 20)], [[(0.5, 10), (10, 5), (10, 15)]]), 1, 0),
    ],
)
def test_touching_rings(fig, components, cycles):
    from medialedit.core.medial import reconstruct

    assert fig.is_valid
    sk = build_skeleton(fig)
    sk.check()
    assert len(np.unique(sk.components())) == components
    assert sk.cycle_count() == cycles
    assert np.all(sk.node_degree[sk.node_radius == 0] == 1)
    _radius_ok(sk, sk.figure)
    rec = reconstruct(sk)
    assert rec.intersection(fig).area / rec.union(fig).area > 0.999
