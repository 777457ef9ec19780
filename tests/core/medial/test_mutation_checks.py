"""The skeleton's invariants (medialedit.core.medial.checks), pinned down for the mutation run of docs/testing.md:
the tolerances at their edges, the boundary-wide radius check, holes that make no loop, and parts that touch.

Oracles: correct skeletons of figures built by shapely must pass; tampered copies must fail with the named
check; hole counts are counted by hand.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import shapely
import shapely.affinity

from medialedit.core.errors import SkeletonError
from medialedit.core.medial import build_skeleton, check_skeleton
from medialedit.core.medial.checks import RADIUS_RTOL, _loops


def _h_shape() -> shapely.Polygon:
    return shapely.box(0, 0, 10, 60).union(shapely.box(40, 0, 50, 60)).union(shapely.box(10, 25, 40, 35))


@pytest.fixture(scope="module")
def h():
    return build_skeleton(_h_shape())


def _refused(sk, words: str) -> None:
    with pytest.raises(SkeletonError, match=words) as info:
        check_skeleton(sk)
    assert str(info.value).startswith("skeleton check failed: ") and "\n" not in str(info.value)


def _corner_node(sk) -> tuple[int, int]:
    """A node of radius 0 (a convex corner) and the sample of its only edge end there."""
    node = int(np.flatnonzero((sk.node_radius == 0) & (sk.node_degree == 1))[0])
    e = int(np.flatnonzero((sk.edge_nodes == node).any(axis=1))[0])
    sample = int(sk.edge_offsets[e]) if sk.edge_nodes[e, 0] == node else int(sk.edge_offsets[e + 1] - 1)
    return node, sample


def _with_radius(sk, node: int, sample: int, r: float):
    pts = sk.points.copy()
    pts[sample, 2] = r
    nr = sk.node_radius.copy()
    nr[node] = r
    return dataclasses.replace(sk, points=pts, node_radius=nr)


def test_small_radii_have_an_absolute_tolerance_of_1e_6_px(h):
    node, sample = _corner_node(h)
    check_skeleton(_with_radius(h, node, sample, 0.9e-6))
    _refused(_with_radius(h, node, sample, 1.1e-6), "radius 1.1e-06 at .* but distance to a site 0")


def test_the_relative_tolerance_applies_above_one_pixel(h):
    inner = [i for i in np.argsort(-h.points[:, 2]).tolist()
             if i not in set(h.edge_offsets[:-1].tolist()) | set((h.edge_offsets[1:] - 1).tolist())]
    i = inner[0]
    r = float(h.points[i, 2])
    assert r >= 4.0
    pts = h.points.copy()
    pts[i, 2] = r - 0.9 * RADIUS_RTOL * r
    check_skeleton(dataclasses.replace(h, points=pts))
    pts[i, 2] = r - 1.1 * RADIUS_RTOL * r
    _refused(dataclasses.replace(h, points=pts), "radius")


def test_a_nearer_boundary_site_than_the_generating_ones_is_caught(h):
    # a new segment site passing 1 px from the widest sample: its own sites still agree with its radius
    i = int(np.argmax(h.points[:, 2]))
    x, y, r = h.points[i]
    n = len(h.sites) // 2
    seg = np.array([[x - 2.0, y + 1.0, x + 2.0, y + 1.0]])
    sites = np.vstack([h.sites[:n], seg, h.sites[n:], seg[:, [0, 1, 0, 1]]])
    is_point = np.concatenate([h.site_is_point[:n], [False], h.site_is_point[n:], [True]])
    ps = h.piece_sites + (h.piece_sites >= n)  # the site numbers behind the new segment move up by one
    tampered = dataclasses.replace(h, sites=sites, site_is_point=is_point, piece_sites=ps)
    _refused(tampered, r"radius [0-9.]+ at \([0-9.]+, [0-9.]+\) but the boundary is [0-9.]+ away")
    # the same new site far away from every sample changes nothing
    far = np.array([[500.0, 500.0, 501.0, 500.0]])
    sites = np.vstack([h.sites[:n], far, h.sites[n:], far[:, [0, 1, 0, 1]]])
    check_skeleton(dataclasses.replace(h, sites=sites, site_is_point=is_point, piece_sites=ps))


def test_samples_may_lie_within_1e_6_px_outside_the_figure(h):
    check_skeleton(dataclasses.replace(h, figure=shapely.affinity.translate(h.figure, 5e-7, 0.0)))
    _refused(dataclasses.replace(h, figure=shapely.affinity.translate(h.figure, 2e-6, 0.0)), "outside the figure")


def test_both_ends_of_every_edge_are_checked(h):
    e = int(np.flatnonzero(h.edge_nodes[:, 0] != h.edge_nodes[:, 1])[0])
    last = int(h.edge_offsets[e + 1] - 1)
    first = int(h.edge_offsets[e])
    for sample, column, delta in ((last, 2, 1e-9), (last, 0, 1e-9), (first, 1, 1e-9), (last, 1, -1e-9)):
        pts = h.points.copy()
        pts[sample, column] += delta
        _refused(dataclasses.replace(h, points=pts), "does not run from its node u to its node v")
    deg = h.node_degree.copy()
    deg[-1] -= 1
    _refused(dataclasses.replace(h, node_degree=deg), "node degrees do not match the edges")


@pytest.mark.parametrize(
    ("fig", "holes"),
    [
        (shapely.box(0, 0, 30, 30).difference(shapely.box(10, 10, 20, 20)), 1),
        # a hole touching the exterior at one point: no loop around it
        (shapely.Polygon([(0, 0), (30, 0), (30, 30), (0, 30)], [[(0, 15), (15, 8), (15, 22)]]), 0),
        # two holes touching each other at a point: one loop around both
        (shapely.Polygon([(0, 0), (40, 0), (40, 30), (0, 30)],
                         [[(5, 5), (20, 5), (20, 25), (5, 25)], [(20, 15), (35, 5), (35, 25)]]), 1),
        # two holes apart, a third touching the exterior
        (shapely.Polygon([(0, 0), (60, 0), (60, 30), (0, 30)],
                         [[(5, 5), (15, 5), (15, 25), (5, 25)], [(25, 5), (35, 5), (35, 25), (25, 25)],
                          [(60, 15), (45, 8), (45, 22)]]), 2),
    ],
)
def test_loops_count_the_holes_that_make_one(fig, holes):
    assert fig.is_valid
    assert _loops(fig) == holes
    sk = build_skeleton(fig)
    check_skeleton(sk)
    assert sk.cycle_count() == holes


def test_parts_touching_at_a_corner_are_told_apart():
    holed = shapely.box(0, 0, 30, 30).difference(shapely.box(10, 10, 20, 20))
    fig = shapely.MultiPolygon([holed, shapely.box(30, 30, 40, 40)])  # touching at (30, 30)
    sk = build_skeleton(fig)
    check_skeleton(sk)
    swapped = shapely.MultiPolygon([shapely.box(30, 30, 40, 40), holed])
    check_skeleton(dataclasses.replace(sk, figure=swapped))
    # the hole moved to the other part: the parts' loops no longer match their components
    moved = shapely.MultiPolygon([shapely.box(0, 0, 30, 30), shapely.box(30, 30, 40, 40).difference(
        shapely.box(31, 35, 32, 36))])
    _refused(dataclasses.replace(sk, figure=moved), "independent cycles but its part has")


def test_swapped_sites_of_straight_pieces_are_caught():
    # a rectangle's pieces all run between two sides (no point site): the test must use the sides' feet
    sk = build_skeleton(shapely.box(0, 0, 40, 10))
    assert not sk.site_is_point[sk.piece_sites].any()
    _refused(dataclasses.replace(sk, piece_sites=sk.piece_sites[:, ::-1].copy()),
             r"^skeleton check failed: a piece's sites are not \(left, right\) of its direction$")


def test_the_first_sample_nearer_to_the_boundary_is_named(h):
    # one new segment site 1 px above the widest sample; the message names the first sample it is nearer to
    i = int(np.argmax(h.points[:, 2]))
    x, y, _ = h.points[i]
    n = len(h.sites) // 2
    seg = np.array([[x - 2.0, y + 1.0, x + 2.0, y + 1.0]])
    sites = np.vstack([h.sites[:n], seg, h.sites[n:], seg[:, [0, 1, 0, 1]]])
    is_point = np.concatenate([h.site_is_point[:n], [False], h.site_is_point[n:], [True]])
    ps = h.piece_sites + (h.piece_sites >= n)
    lines = shapely.linestrings(sites[~is_point].reshape(-1, 2, 2))
    pts = shapely.points(h.points[:, :2])
    nearest = shapely.distance(pts[:, None], lines[None, :]).min(axis=1)
    bad = np.flatnonzero(np.abs(nearest - h.points[:, 2]) > RADIUS_RTOL * np.maximum(h.points[:, 2], 1.0))
    k = int(bad[0])
    bx, by, br = h.points[k]
    _refused(dataclasses.replace(h, sites=sites, site_is_point=is_point, piece_sites=ps),
             rf"^skeleton check failed: radius {br:.9g} at \({bx:.3f}, {by:.3f}\) but the boundary is "
             rf"{nearest[k]:.9g} away$")


def test_a_branch_node_must_be_equidistant_within_1e_6_px_below_one_pixel():
    # a T of 2 px bars: its branch node has a radius of about 1 px. Two of its sides move 0.9e-6 px, one out
    # and one in: every radius stays within its tolerance, but the node's sites are 1.8e-6 px apart
    t = shapely.box(0, 0, 20, 2).union(shapely.box(9, 2, 11, 12))
    sk = build_skeleton(t)
    check_skeleton(sk)
    node = int(np.flatnonzero(sk.node_degree >= 3)[0])
    assert sk.node_radius[node] <= 1.0 + 1e-9
    segs = [s for s in sk.node_sites(node) if not sk.site_is_point[s]]
    assert len(segs) >= 2
    sites = sk.sites.copy()
    for s, shift in ((segs[0], 0.9e-6), (segs[1], -0.9e-6)):
        a, b = sites[s, 0:2], sites[s, 2:4]
        normal = np.array([a[1] - b[1], b[0] - a[0]]) / np.hypot(*(b - a))
        if np.dot(sk.nodes[node] - a, normal) > 0:
            normal = -normal  # away from the node
        sites[s, 0:2] += shift * normal
        sites[s, 2:4] += shift * normal
    _refused(dataclasses.replace(sk, sites=sites), rf"^skeleton check failed: node {node} is not equidistant "
                                                  r"from its sites$")


def test_a_sample_in_a_new_hole_is_outside_wherever_its_coordinates_point(h):
    # a sample of the left bar's junction, whose swapped coordinates (y, x) would lie inside the cross bar
    xy = h.points[:, :2]
    k = int(np.flatnonzero((np.abs(xy[:, 0] - 5.0) < 1.0) & (xy[:, 1] > 26.0) & (xy[:, 1] < 34.0))[0])
    x, y = xy[k]
    assert shapely.contains_xy(h.figure, y, y)
    holed = h.figure.difference(shapely.box(x - 0.1, y - 0.1, x + 0.1, y + 0.1))
    _refused(dataclasses.replace(h, figure=holed), "^skeleton check failed: a skeleton point lies outside the figure$")


def test_too_few_components_are_named(h):
    two = shapely.MultiPolygon([h.figure, shapely.box(100, 0, 110, 10)])
    _refused(dataclasses.replace(h, figure=two),
             "^skeleton check failed: 1 skeleton components for 2 parts of the figure$")


def test_the_equidistance_tolerance_grows_with_the_radius():
    # a T of 10 px bars: its branch node has a radius of 5 px, so sites 1.8e-6 px apart (within 1e-6 * 5) pass
    t = shapely.box(0, 0, 60, 10).union(shapely.box(25, 10, 35, 40))
    sk = build_skeleton(t)
    node = int(np.flatnonzero(sk.node_degree >= 3)[0])
    assert sk.node_radius[node] >= 4.9
    segs = [s for s in sk.node_sites(node) if not sk.site_is_point[s]]
    sites = sk.sites.copy()
    for s, shift in ((segs[0], 0.9e-6), (segs[1], -0.9e-6)):
        a, b = sites[s, 0:2], sites[s, 2:4]
        normal = np.array([a[1] - b[1], b[0] - a[0]]) / np.hypot(*(b - a))
        if np.dot(sk.nodes[node] - a, normal) > 0:
            normal = -normal
        sites[s, 0:2] += shift * normal
        sites[s, 2:4] += shift * normal
    check_skeleton(dataclasses.replace(sk, sites=sites))
