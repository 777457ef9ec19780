"""Joints (medialedit.core.deform.joint): snapping a click to the skeleton, choosing the side that holds a target,
resolving degenerate vertices, and the small checks shared by the deformation stage.

Oracles: the analytic axes of bars, tees and trapezoids (the nearest axis point, its half-width radius, the
wedge angle of the rest arc), shapely for the parts that move, and brute-force distances to the fragments.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, box

from medialedit.core.deform import (
    MIN_JOINT_RADIUS,
    MIN_REST_ARC,
    Joint,
    check_angle,
    check_finite,
    choose_side,
    cut_fragment,
    fragment_segments,
    resolve_joint,
    rest_arc_degrees,
    snap_joint,
)
from medialedit.core.deform.fragment import tangent_direction
from medialedit.core.deform.joint import corner_message, loop_message
from medialedit.core.errors import DeformationError, MedialEditError, SkeletonError
from medialedit.core.medial import build_skeleton
from medialedit.core.shape import figure_from_points
from tests.core.deform._deform import polyline, screen_rotate

# ------------------------------------------------------------------------------------ snapping and sides


def test_snap_inside_an_edge_gives_the_nearest_axis_point(tee):
    _, sk = tee
    p = snap_joint(sk, 140.0, 57.0)
    assert p.node is None and p.edge is not None
    # the arm's axis is y = 60: the nearest skeleton point to (140, 57) is (140, 60), radius = half-width
    assert p.x == pytest.approx(140.0, abs=1e-6) and p.y == pytest.approx(60.0, abs=1e-6)
    assert p.r == pytest.approx(10.0, abs=1e-6)


def test_snap_to_a_vertex_within_the_snap_radius(tee):
    _, sk = tee
    nodes = np.asarray(sk.nodes)
    inner = np.flatnonzero(np.asarray(sk.node_radius) > 5)
    k = inner[0]
    p = snap_joint(sk, nodes[k, 0] + 2.0, nodes[k, 1] + 1.0, snap=4.0)
    assert p.node is not None
    d_all = np.hypot(nodes[:, 0] - (nodes[k, 0] + 2.0), nodes[:, 1] - (nodes[k, 1] + 1.0))
    assert p.node == int(np.argmin(d_all))


def test_snap_far_from_the_skeleton_is_refused(tee):
    _, sk = tee
    with pytest.raises(SkeletonError, match="no skeleton near"):
        snap_joint(sk, 240.0, 200.0)
    with pytest.raises(SkeletonError):
        snap_joint(sk, 140.0, 75.0, max_distance=5.0)  # 15 px beside the arm's axis
    with pytest.raises(DeformationError):
        snap_joint(sk, float("nan"), 60.0)


def test_choose_side_follows_the_target(tee):
    _, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    tip = choose_side(sk, p, 175.0, 60.0)
    body = choose_side(sk, p, 40.0, 40.0)
    assert (tip.edge, tip.towards) != (body.edge, body.towards)
    assert cut_fragment(sk, Joint(p, tip)).moving.covers(Point(175, 60))
    assert cut_fragment(sk, Joint(p, body)).moving.covers(Point(40, 40))




def test_snap_limit_is_the_radius_plus_the_snap_distance(tee):
    _, sk = tee
    # the arm's axis is y = 60 with radius 10: a click 13.9 px beside it is on the limb (10 + 4), 14.1 px is not
    assert snap_joint(sk, 140.0, 73.9).y == pytest.approx(60.0)
    with pytest.raises(SkeletonError, match=r"14\.1 px away \(at most 14\.0 px allowed\)"):
        snap_joint(sk, 140.0, 74.1)
    # an explicit bound replaces radius + snap, in both directions
    assert snap_joint(sk, 140.0, 74.1, max_distance=14.2).y == pytest.approx(60.0)
    with pytest.raises(SkeletonError):
        snap_joint(sk, 140.0, 63.0, max_distance=2.9)
    assert snap_joint(sk, 140.0, 63.0, max_distance=3.0).distance == pytest.approx(3.0)


def test_snap_zero_never_picks_a_vertex_beside_the_click(tee):
    _, sk = tee
    k = int(np.argmin(np.hypot(*(sk.nodes - (170.0, 60.0)).T)))  # where the tip's corner branches meet
    assert sk.nodes[k] == pytest.approx([170.0, 60.0])
    assert snap_joint(sk, 169.0, 60.5, snap=1.5).node == k
    p = snap_joint(sk, 169.0, 60.5, snap=1.0)
    assert p.node is None and (p.x, p.y) == pytest.approx((169.0, 60.0)) and p.distance == pytest.approx(0.5)


# ------------------------------------------------------------------------------- sides on straight limbs


def _bar():
    """The bar of issue 9: pixel rows 280-320, columns 20-380."""
    return build_skeleton(box(20, 280, 380, 320))


@pytest.mark.parametrize("tx", [150.5, 151.0, 165.0, 175.0, 185.0, 200.0, 300.0, 359.0, 379.0])
def test_a_target_right_of_the_joint_turns_the_right_part_of_a_bar(tx):
    sk = _bar()
    p = snap_joint(sk, 150.0, 300.0)
    assert (p.x, p.y, p.r) == pytest.approx((150.0, 300.0, 20.0))
    side = choose_side(sk, p, tx, 300.0)
    moving = cut_fragment(sk, Joint(p, side)).moving
    assert moving.symmetric_difference(box(150, 280, 380, 320)).area < 1e-6
    # mirrored: a target on the left turns the left part
    left = cut_fragment(sk, Joint(p, choose_side(sk, p, 300.0 - tx, 300.0))).moving
    assert left.symmetric_difference(box(20, 280, 150, 320)).area < 1e-6


@pytest.mark.parametrize("ty", [290.0, 300.0, 315.0])
def test_presses_from_the_joint_disk_to_the_limb_end_pick_that_limb(ty):
    sk = _bar()
    p = snap_joint(sk, 200.0, 300.0)
    for tx in np.linspace(201.0, 379.0, 12):
        side = choose_side(sk, p, float(tx), ty)
        assert sk.nodes[side.towards][0] > 200.0, (tx, ty)
    for tx in np.linspace(21.0, 199.0, 12):
        assert sk.nodes[choose_side(sk, p, float(tx), ty).towards][0] < 200.0, (tx, ty)


def test_l_shape_sides_follow_the_limb_holding_the_target():
    # an L: a vertical limb x in [0, 40], y in [0, 200], and a horizontal one y in [160, 200], x to 200
    fig = figure_from_points([(0, 0), (40, 0), (40, 160), (200, 160), (200, 200), (0, 200)])
    sk = build_skeleton(fig)
    p = snap_joint(sk, 20.0, 60.0)  # on the vertical limb's axis
    assert p.x == pytest.approx(20.0) and p.r == pytest.approx(20.0)
    for ty in (58.0, 40.0, 10.0, 1.0):
        assert cut_fragment(sk, Joint(p, choose_side(sk, p, 20.0, ty))).moving.covers(Point(20, 1))
    for target in ((20.0, 62.0), (20.0, 150.0), (190.0, 180.0)):
        moving = cut_fragment(sk, Joint(p, choose_side(sk, p, *target))).moving
        assert moving.covers(Point(190, 180)) and not moving.covers(Point(20, 1))


@st.composite
def drawn_polygons(draw):
    """A drawn zig-zag band: a polyline of 3 to 5 vertices (integer, turning by less than 90 degrees)
    thickened by 8 to 14 px, so that its skeleton is straight almost everywhere."""
    n = draw(st.integers(3, 5))
    heading = draw(st.floats(-math.pi, math.pi))
    pts = [np.array([300.0, 300.0])]
    for _ in range(n - 1):
        heading += draw(st.floats(-1.2, 1.2))
        length = draw(st.integers(80, 140))
        pts.append(pts[-1] + length * np.array([math.cos(heading), math.sin(heading)]))
    line = shapely.LineString(np.round(pts))
    half = draw(st.integers(8, 14))
    return line, half, shapely.set_precision(line.buffer(half, cap_style="flat", join_style="mitre"), 1.0)


@settings(max_examples=min(12, settings().max_examples), deadline=None)
@given(drawn_polygons(), st.floats(0.3, 0.7))
def test_drawn_polygons_turn_the_side_holding_a_press_on_the_axis(case, frac):
    line, half, fig = case
    if not fig.is_valid or fig.geom_type != "Polygon":
        return
    sk = build_skeleton(fig)
    centre = line.interpolate(frac, normalized=True)
    p = snap_joint(sk, centre.x, centre.y)
    if p.node is not None or p.r < 0.8 * half:
        return  # the click landed on a vertex of the band's corner: not a straight-limb case
    s_here = line.project(Point(p.x, p.y))
    for along in (0.5 * half, 2.0 * half, 0.5 * (line.length - s_here)):
        if s_here + along >= line.length - half:
            continue
        q = line.interpolate(s_here + along)
        moving = cut_fragment(sk, Joint(p, choose_side(sk, p, q.x, q.y))).moving
        end = line.interpolate(line.length - 0.5 * half)
        start = line.interpolate(0.5 * half)
        assert moving.covers(end) and not moving.covers(start), (along, (q.x, q.y))


def test_choose_side_is_the_nearest_fragment_by_brute_force(tee):
    _, sk = tee
    rng = np.random.default_rng(5)
    for node in np.flatnonzero(sk.node_degree >= 3).tolist():
        p = sk.node_point(node)
        sides = sk.sides(p)
        for tx, ty in rng.uniform((20, 20), (180, 100), size=(25, 2)):
            dists = []
            for side in sides:
                a, b, _ = fragment_segments(sk, p, side)
                line = polyline(a, b)
                dists.append(line.distance(Point(tx, ty)))
            best = min(dists)
            chosen = sides.index(choose_side(sk, p, tx, ty))
            assert dists[chosen] == pytest.approx(best, abs=1e-9)
            if dists.count(best) > 1 or sum(abs(d - best) < 1e-9 for d in dists) > 1:
                assert chosen == min(i for i, d in enumerate(dists) if abs(d - best) < 1e-9)


def test_a_single_side_is_chosen_for_any_target(tee):
    _, sk = tee
    leaf = int(np.flatnonzero(sk.node_degree == 1)[0])
    p = sk.node_point(leaf)
    (only,) = sk.sides(p)
    assert choose_side(sk, p, 1e6, -1e6) == only


def test_choose_side_refuses_non_finite_targets(tee):
    _, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    for bad in (float("nan"), float("inf"), "x", None):
        with pytest.raises(DeformationError, match="side coordinates must be finite"):
            choose_side(sk, p, bad, 60.0)


# ------------------------------------------------------------------------------------------ fragments


def test_fragment_of_the_arm_is_the_axis_to_the_tip(tee):
    _, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    side = choose_side(sk, p, 175.0, 60.0)
    a, b, returned = fragment_segments(sk, p, side)
    assert not returned
    lines = polyline(a, b)
    # the arm's skeleton beyond x = 140: the axis to (170, 60) and the two corner branches to (180, 50), (180, 70)
    assert lines.length == pytest.approx(30.0 + 2 * math.hypot(10, 10), abs=1e-6)
    assert np.all(np.vstack([a, b])[:, 0] >= 140.0 - 1e-9)
    assert a[np.argmin(a[:, 0])] == pytest.approx([140.0, 60.0])
    # the other side: every other edge, and the axis from the body to the point
    a2, b2, _ = fragment_segments(sk, p, sk.sides(p)[1] if sk.sides(p)[0] == side else sk.sides(p)[0])
    other = polyline(a2, b2)
    total = sum(shapely.LineString(sk.edge_points(e)[:, :2]).length for e in range(sk.n_edges))
    assert lines.length + other.length == pytest.approx(total, abs=1e-6)
    assert lines.intersection(other).length == pytest.approx(0.0, abs=1e-9)


def test_fragment_from_a_vertex_starts_at_the_vertex(tee):
    _, sk = tee
    node = int(np.flatnonzero(sk.node_degree >= 3)[0])
    p = sk.node_point(node)
    for side in sk.sides(p):
        a, b, returned = fragment_segments(sk, p, side)
        assert not returned and len(a) >= 1
        walk = sk.walk(p, side)
        expected = shapely.union_all([shapely.LineString(sk.edge_points(e)[:, :2]) for e in walk.edges])
        got = polyline(a, b)
        assert got.symmetric_difference(expected).length == pytest.approx(0.0, abs=1e-6)
        assert np.any(np.all(a == sk.nodes[node], axis=1))


def test_fragment_on_a_loop_returns():
    ring = shapely.Polygon([(0, 0), (100, 0), (100, 100), (0, 100)], [[(20, 20), (80, 20), (80, 80), (20, 80)]])
    sk = build_skeleton(ring)
    p = snap_joint(sk, 50.0, 10.0)
    for side in sk.sides(p):
        assert fragment_segments(sk, p, side)[2] is True


# ----------------------------------------------------------------------------------- rest arcs and tangents


def _trapezoid():
    """A trapezoid widening to the right: sides through (0, 90)-(200, 50) and (0, 110)-(200, 150)."""
    return build_skeleton(shapely.Polygon([(0, 90), (200, 50), (200, 150), (0, 110)]))


def test_rest_arc_is_the_wedge_angle_analytically():
    sk = _trapezoid()
    p = snap_joint(sk, 100.0, 100.0)
    assert p.node is None and p.y == pytest.approx(100.0)
    wedge = math.degrees(2 * math.atan2(40, 200))  # the angle between the two slanted sides
    by_dir = {float(np.sign(sk.nodes[s.towards][0] - p.x)): s for s in sk.sides(p)}
    # turning the wide end keeps the arc facing the apex, 180 - wedge; turning the narrow end keeps 180 + wedge
    assert rest_arc_degrees(sk, p, by_dir[1.0]) == pytest.approx(180.0 - wedge, abs=1e-6)
    assert rest_arc_degrees(sk, p, by_dir[-1.0]) == pytest.approx(180.0 + wedge, abs=1e-6)
    assert tangent_direction(sk, p, by_dir[1.0]) == pytest.approx([1.0, 0.0], abs=1e-9)
    assert tangent_direction(sk, p, by_dir[-1.0]) == pytest.approx([-1.0, 0.0], abs=1e-9)


def test_rest_arc_of_a_bar_is_half_the_circle():
    sk = _bar()
    p = snap_joint(sk, 150.0, 300.0)
    for side in sk.sides(p):
        assert rest_arc_degrees(sk, p, side) == pytest.approx(180.0, abs=1e-9)


def test_rest_arc_of_a_zero_radius_corner_is_zero(tee):
    _, sk = tee
    leaf = int(np.flatnonzero(sk.node_radius == 0)[0])
    p = sk.node_point(leaf)
    assert rest_arc_degrees(sk, p, sk.sides(p)[0]) == 0.0


def test_tangent_direction_of_a_vertex_follows_its_edge(tee):
    _, sk = tee
    for node in range(sk.n_nodes):
        p = sk.node_point(node)
        for side in sk.sides(p):
            pts = sk.edge_points(side.edge)[:, :2]
            pts = pts if side.forward else pts[::-1]
            far = next(q for q in pts if np.hypot(*(q - p.xy)) > 1e-6 * max(1.0, p.r))
            expected = (far - p.xy) / np.hypot(*(far - p.xy))
            assert tangent_direction(sk, p, side) == pytest.approx(expected, abs=1e-12)


# ------------------------------------------------------------------------------------ resolving the joint


def test_resolve_is_snap_and_choose_on_a_limb(tee):
    _, sk = tee
    j = resolve_joint(sk, 140.0, 57.0, 175.0, 60.0)
    p = snap_joint(sk, 140.0, 57.0)
    assert j.point == p and j.side == choose_side(sk, p, 175.0, 60.0)
    assert isinstance(j, Joint)


def test_resolve_gives_way_at_a_zero_radius_corner(tee):
    _, sk = tee
    # (178, 52) lies on the corner branch from (170, 60) to the corner (180, 50), 2.8 px from the corner
    first = snap_joint(sk, 178.0, 52.0)
    assert first.node is not None and first.r == 0.0 and (first.x, first.y) == (180.0, 50.0)
    j = resolve_joint(sk, 178.0, 52.0, 175.0, 60.0)
    assert j.point.node is None and (j.point.x, j.point.y, j.point.r) == pytest.approx((178.0, 52.0, 2.0))
    assert j.point.r >= MIN_JOINT_RADIUS
    assert cut_fragment(sk, j).moving.covers(Point(175, 60))  # a real cut, not a refusal
    # a click exactly on the corner has nothing better nearby: the corner stays, and the cut refuses it
    j0 = resolve_joint(sk, 180.0, 50.0, 175.0, 60.0)
    assert j0.point.r == 0.0
    with pytest.raises(DeformationError, match="radius 0.00 px"):
        cut_fragment(sk, j0)


def test_resolve_at_a_laid_back_disk_keeps_a_real_rest_arc(tee):
    _, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    once = cut_fragment(sk, Joint(p, choose_side(sk, p, 175.0, 60.0))).result(30.0)
    sk1 = build_skeleton(once)
    tip = screen_rotate(np.array([[170.0, 60.0]]), (140.0, 60.0), 30.0)[0]
    j = resolve_joint(sk1, 140.0, 60.0, *tip)
    assert rest_arc_degrees(sk1, j.point, j.side) >= MIN_REST_ARC
    assert j.point.r >= MIN_JOINT_RADIUS


def test_resolve_far_from_the_skeleton_is_refused(tee):
    _, sk = tee
    with pytest.raises(SkeletonError, match="no skeleton near"):
        resolve_joint(sk, 250.0, 200.0, 175.0, 60.0)


# -------------------------------------------------------------------------------------- checks and messages


def test_check_angle_gives_a_float_or_a_one_line_refusal():
    assert check_angle(30) == 30.0 and isinstance(check_angle(30), float)
    assert check_angle("-12.5") == -12.5
    for bad in (float("nan"), float("inf"), "ten", None, [1.0]):
        with pytest.raises(DeformationError) as info:
            check_angle(bad)
        assert str(info.value).startswith("the angle must be finite numbers") and "\n" not in str(info.value)


def test_check_finite_names_what_it_checks():
    check_finite(1, 2.5, -3e9)
    with pytest.raises(DeformationError, match=r"^the joint coordinates must be finite numbers, got nan$"):
        check_finite(1.0, float("nan"), what="joint coordinates")
    with pytest.raises(DeformationError, match=r"^the coordinates must be finite numbers, got -inf$"):
        check_finite(-float("inf"))


def test_refusal_messages_are_one_line_with_the_place():
    loop = loop_message(12.345, 6.0)
    corner = corner_message(1.0, 2.0, 0.125)
    assert loop == (
        "the joint at (12.3, 6.0) lies on a loop of the skeleton around a hole: the part beyond it is not cut off "
        "there; pick a joint on a branch that leads away from the hole"
    )
    assert corner == (
        "the joint at (1.0, 2.0) has an inscribed circle of radius 0.12 px (a corner of the outline): pick a joint "
        "further inside the figure"
    )
    assert issubclass(DeformationError, MedialEditError)
