"""The stretch of skeleton from a joint to an end point (``medialedit.core.deform.stretch``), against oracles.

On the T of ``_deform.t_shape`` (a square body, an arm to x = 180 along y = 60) the path from a joint on the
arm into the body is the arm's edge back to the junction, then the edge towards the body's top right corner,
half straight and half parabolic: shapely's linear referencing of the skeleton's own sample polylines gives the
expected path and its length. Joints placed on the stretch have the boundary distance as their radius. The
link places and node positions are checked on hand-made stretches.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Point
from shapely.ops import substring

from medialedit.core.deform import Joint, resolve_joint
from medialedit.core.deform.stretch import NODE_CLEARANCE, Stretch, find_stretch, joint_places, snap_end, stretch_joint
from medialedit.core.errors import DeformationError, SkeletonError
from medialedit.core.medial import build_skeleton
from medialedit.core.shape import figure_from_points

ARM_JOINT = (150.0, 60.0)


@pytest.fixture
def arm(tee):  # function scope: each test resolves its own joint (mutmut maps a call to the tests that make it)
    figure, sk = tee
    return figure, sk, resolve_joint(sk, *ARM_JOINT, 40.0, 60.0)


def edge_line(sk, e: int) -> LineString:
    return LineString(np.asarray(sk.edge_points(e), dtype=float)[:, :2])


def expected_path(sk, joint, end) -> LineString:
    """J back along the arm's edge to its junction node, then along the end's edge (or all of it) to E."""
    own = edge_line(sk, int(joint.side.edge))
    junction = sk.nodes[int(joint.side.towards)]
    first = substring(own, own.project(Point(joint.point.xy)), own.project(Point(junction)))
    e = int(end.edge) if end.edge is not None else int(sk.edges_at(int(end.node))[0])
    line = edge_line(sk, e)
    second = substring(line, line.project(Point(junction)), line.project(Point(end.xy)))
    # the path runs from J to E themselves (on the true pieces, a hair off the chords they project to)
    inner = [np.asarray(first.coords)[1:], np.asarray(second.coords)[1:-1]]
    return LineString(np.vstack([[joint.point.xy], *inner, [end.xy]]))


def assert_on(stretch: Stretch, path: LineString) -> None:
    assert math.isclose(stretch.length, path.length, abs_tol=1e-9), (stretch.length, path.length)
    line = LineString(stretch.xy)
    assert line.hausdorff_distance(path) < 1e-9
    assert np.all(np.diff(stretch.lengths) > 0.0)  # never doubling back
    assert len(stretch.edges) == len(stretch.forward) == len(stretch.xy) - 1
    assert stretch.edges.dtype.kind == "i" and stretch.forward.dtype == bool


@pytest.mark.parametrize("click", [(95.0, 30.0), (66.0, 56.0), (64.5, 56.0), (100.0, 20.0), (120.0, 60.0)])
def test_the_stretch_is_the_skeleton_path_to_the_end(arm, click):
    _, sk, joint = arm
    end = snap_end(sk, joint, *click)
    stretch = find_stretch(sk, joint, end)
    assert np.array_equal(stretch.xy[0], joint.point.xy) and np.allclose(stretch.xy[-1], end.xy, atol=1e-12)
    assert stretch.end_node is (end.node is not None)
    if end.edge == joint.side.edge:  # on the arm's own edge, ahead of the joint
        assert np.allclose(stretch.xy, [joint.point.xy, end.xy]) and stretch.nodes_at().size == 0
        assert math.isclose(stretch.length, 30.0) and stretch.forward.tolist() == [bool(joint.side.forward)]
        return
    assert_on(stretch, expected_path(sk, joint, end))
    junction = sk.nodes[int(joint.side.towards)]
    assert np.allclose(stretch.nodes_at(), [math.dist(joint.point.xy, junction)])
    on_arm = stretch.edges == int(joint.side.edge)
    assert on_arm[:2].all() and not on_arm[2:].any()
    e = int(stretch.edges[-1])
    assert stretch.forward[-1] == (int(sk.edge_nodes[e, 0]) == int(joint.side.towards))


@pytest.mark.parametrize(("start", "click"), [((67.45, 52.75), (150.0, 60.0)), ((95.0, 30.0), (130.0, 60.0))])
def test_a_stretch_that_starts_on_the_curved_edge(tee, start, click):
    """The joint on the body's edge (half straight, half parabolic; the first start 0.46 px before a sample),
    its side leading to the junction, the end on the arm."""
    _, sk = tee
    joint = resolve_joint(sk, *start, *click)
    end = snap_end(sk, joint, *click)
    stretch = find_stretch(sk, joint, end)
    assert stretch.edges[0] == joint.point.edge != stretch.edges[-1] == end.edge
    assert np.array_equal(stretch.xy[0], joint.point.xy) and np.allclose(stretch.xy[-1], click)
    assert_on(stretch, expected_path(sk, joint, end))
    placed = stretch_joint(sk, stretch, 0.2)  # on the first chord, before the first sample
    assert placed.point.edge == joint.point.edge and Point(placed.point.xy).distance(Point(joint.point.xy)) < 0.25


def test_a_joint_on_the_first_chord_of_a_stretch_whose_second_chord_is_another_edge(tee):
    _, sk = tee
    joint = resolve_joint(sk, 90.0, 60.0, 40.0, 60.0)
    stretch = find_stretch(sk, joint, snap_end(sk, joint, 95.0, 30.0))
    assert stretch.edges[0] != stretch.edges[1]
    placed = stretch_joint(sk, stretch, 10.0)
    assert placed.point.edge == stretch.edges[0] and np.allclose(placed.point.xy, (80.0, 60.0))
    assert math.isclose(placed.point.r, math.hypot(20.0, 10.0))


def test_an_end_at_the_body_corner_and_at_the_body_centre_are_nodes(arm):
    _, sk, joint = arm
    corner = snap_end(sk, joint, 100.0, 20.0)
    assert corner.node is not None
    stretch = find_stretch(sk, joint, corner)
    assert stretch.end_node and np.allclose(stretch.xy[-1], (100.0, 20.0))
    assert_on(stretch, expected_path(sk, joint, corner))
    centre = snap_end(sk, joint, 60.0, 60.0)
    assert centre.node is not None and np.allclose(centre.xy, (60.0, 60.0))
    to_centre = find_stretch(sk, joint, centre)
    assert to_centre.end_node and math.isclose(to_centre.length, 90.0, abs_tol=1e-9)
    places = joint_places(to_centre, 3)
    assert np.allclose(places, [30.0, 60.0, 90.0 - NODE_CLEARANCE])  # the last kept off the end node


@pytest.mark.parametrize("s", [20.0, 60.0, 89.0, 92.0, 94.0])
def test_joints_on_the_stretch_are_exact_skeleton_points(arm, s):
    figure, sk, joint = arm
    end = snap_end(sk, joint, 66.0, 56.0)
    stretch = find_stretch(sk, joint, end)
    placed = stretch_joint(sk, stretch, s)
    p = placed.point
    assert p.node is None and p.distance == 0.0
    assert math.isclose(p.r, figure.exterior.distance(Point(p.xy)), rel_tol=1e-9)  # on the medial axis
    assert np.allclose(np.hypot(*(np.asarray(p.tangents) - p.xy).T), p.r)
    along = shapely.line_interpolate_point(LineString(stretch.xy), s)
    assert Point(p.xy).distance(along) < 0.5
    assert placed.side in sk.sides(p)
    assert len(p.sites) == 2 and set(p.sites) == set(placed.side.sites)
    walk = sk.walk(p, placed.side)  # the side leads on: the end's edge lies beyond it
    assert int(end.edge) == int(placed.side.edge) or int(end.edge) in walk.edges.tolist()
    if s <= 60.0:
        assert np.allclose(p.xy, (ARM_JOINT[0] - s, 60.0))


def test_end_points_beyond_the_joint_and_refusals(arm):
    _, sk, joint = arm
    just_ahead = snap_end(sk, joint, 149.998, 60.0)  # 0.002 px ahead on the joint's own edge
    assert just_ahead.edge == joint.side.edge
    short = find_stretch(sk, joint, just_ahead)
    assert math.isclose(short.length, 0.002, rel_tol=1e-6)
    message = re.escape(
        "the end point (165.0, 60.0) is not on the part beyond the joint at (150.0, 60.0): pick an end point "
        "further along the same branch"
    )
    with pytest.raises(DeformationError, match=message):
        snap_end(sk, joint, 165.0, 60.0)  # behind, on the joint's own edge
    with pytest.raises(DeformationError, match="not on the part beyond"):
        snap_end(sk, joint, 179.0, 51.0)  # behind, on another edge (a spoke to the arm's corner)
    with pytest.raises(DeformationError, match="not on the part beyond"):
        snap_end(sk, joint, 180.0, 50.0)  # behind, a node
    with pytest.raises(DeformationError, match="not on the part beyond"):
        snap_end(sk, joint, 170.0, 60.0)  # the arm's end node, behind the joint
    for ex, ey in ((math.nan, 60.0), (60.0, math.nan)):
        with pytest.raises(DeformationError, match=re.escape("the end point coordinates must be finite numbers")):
            snap_end(sk, joint, ex, ey)
    with pytest.raises(DeformationError, match=re.escape("the end point coordinates must be finite numbers, got inf")):
        snap_end(sk, joint, 60.0, math.inf)
    nothing = r"^the stretch from \(150\.0, 60\.0\) to \(150\.0, 60\.0\) has no length"
    with pytest.raises(DeformationError, match=nothing):
        find_stretch(sk, joint, joint.point)
    with pytest.raises(DeformationError, match="^the end point cannot be reached along the skeleton from the joint$"):
        find_stretch(sk, joint, sk.nearest_point(175.0, 60.0))


def test_the_snap_radius_of_the_end_point():
    """On a bar 40 px wide, a click 24.5 px from the centre line is beyond radius + 4 (the default) and within
    radius + 5."""
    sk = build_skeleton(figure_from_points([(20, 100), (420, 100), (420, 140), (20, 140)]))
    joint = resolve_joint(sk, 120, 120, 400, 120)
    with pytest.raises(SkeletonError, match=r"^no skeleton near the end point \(200\.0, 144\.5\)"):
        snap_end(sk, joint, 200.0, 144.5)
    assert snap_end(sk, joint, 200.0, 144.5, snap=5.0).edge == joint.side.edge
    node = snap_end(sk, joint, 400.0, 120.0)  # the node where the right corner spokes meet, ahead
    assert node.node is not None and np.allclose(node.xy, (400.0, 120.0))
    with pytest.raises(DeformationError, match="not on the part beyond"):
        snap_end(sk, joint, 40.0, 120.0)  # the left node, behind


def test_an_end_across_a_u_turn_is_beyond_the_joint():
    """A U: a joint on the left arm, its side leading up to the bridge; an end low on the right arm lies below
    the joint (behind it by direction) but on the part beyond."""
    u = figure_from_points([(0, 0), (120, 0), (120, 200), (80, 200), (80, 40), (40, 40), (40, 200), (0, 200)])
    sk = build_skeleton(u)
    joint = resolve_joint(sk, 20.0, 150.0, 100.0, 180.0)
    assert sk.nodes[int(joint.side.towards)][1] < 150.0  # the side leads up
    end = snap_end(sk, joint, 100.0, 180.0)
    stretch = find_stretch(sk, joint, end)
    assert np.allclose(stretch.xy[-1], end.xy) and stretch.length > 2 * 120.0


def test_a_stretch_into_a_loop_is_refused_from_a_spoke():
    """The joint on a corner spoke: the first edge of the route (the centre line) is on no cycle, a later one is
    on the loop around the hole."""
    holed = shapely.Polygon(
        [(20, 80), (420, 80), (420, 160), (20, 160)], [[(200, 110), (240, 110), (240, 130), (200, 130)]]
    )
    sk = build_skeleton(holed)
    p = sk.nearest_point(30.0, 90.0)
    side = next(s for s in sk.sides(p) if sk.nodes[int(s.towards)][0] > 30.0)
    end = sk.nearest_point(350.0, 120.0)
    message = re.escape(
        f"the stretch from the joint at ({p.x:.1f}, {p.y:.1f}) crosses a loop of the skeleton around a hole: "
        "pick an end point before the loop"
    )
    with pytest.raises(DeformationError, match=message):
        find_stretch(sk, Joint(p, side), end)


def stretch_of(xs, edges, end_node=False) -> Stretch:
    xy = np.column_stack([np.asarray(xs, dtype=float), np.zeros(len(xs))])
    return Stretch(xy, np.asarray(edges, dtype=int), np.ones(len(edges), dtype=bool), end_node)


def test_link_places_are_kept_off_the_nodes():
    s = stretch_of([0.0, 10.0, 20.0], [0, 1])
    assert s.length == 20.0 and s.lengths.tolist() == [0.0, 10.0, 20.0]
    assert s.nodes_at().tolist() == [10.0]
    assert np.allclose(joint_places(s, 2), [10.0 - NODE_CLEARANCE, 20.0])
    assert np.allclose(joint_places(s, 4), [5.0, 10.0 - NODE_CLEARANCE, 15.0, 20.0])
    assert np.allclose(joint_places(stretch_of([0.0, 10.0, 20.0], [0, 1], True), 2), [9.99, 19.99])
    near = stretch_of([0.0, 10.005, 20.0], [0, 1])
    assert np.allclose(joint_places(near, 2), [10.005 - NODE_CLEARANCE, 20.0])
    far = stretch_of([0.0, 10.02, 20.0], [0, 1])
    assert np.allclose(joint_places(far, 2), [10.0, 20.0])
    many = stretch_of([0.0, 3.0, 5.0, 9.0, 12.0], [4, 4, 7, 2])
    assert many.nodes_at().tolist() == [5.0, 9.0]
    assert stretch_of([0.0, 1.0, 2.0], [3, 3]).nodes_at().size == 0
