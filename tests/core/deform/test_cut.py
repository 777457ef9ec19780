"""The cut at a joint and the rotation of a fragment (medialedit.core.deform.cut), checked against analytic
rotations.

Oracles: rectangles turned with explicit cos/sin in the screen convention, pixel grids tested by hand-written
inside-rectangle tests, shapely areas of the analytic pieces, and the skeleton's own samples.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, Polygon, box

from medialedit.core.deform import (
    DISK_CHORD_ERROR,
    Cut,
    Joint,
    choose_side,
    cut_fragment,
    resolve_joint,
    rotate_fragment,
    snap_joint,
    split_at,
)
from medialedit.core.errors import DeformationError
from medialedit.core.medial import build_skeleton
from medialedit.core.shape import figure_from_points, wrap_angle
from tests.core.deform._deform import geom_iou, grid, iou, raster, screen_rotate, t_shape

# ------------------------------------------------------------------------------------------- the cut


def test_cut_pieces_tile_the_figure(tee):
    figure, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    cut = cut_fragment(sk, Joint(p, choose_side(sk, p, 175.0, 60.0)))
    assert isinstance(cut, Cut)
    assert cut.moving.intersection(cut.rest).area < 1e-9
    assert cut.moving.union(cut.rest).symmetric_difference(figure).area < 1e-6
    assert cut.moving.symmetric_difference(box(140, 50, 180, 70)).area < 1e-6
    assert cut.radius == pytest.approx(10.0)
    # the disk polygon lies inside the true circle and is within its chord error of it
    far = np.asarray(cut.disk.exterior.coords)
    assert np.all(np.hypot(far[:, 0] - 140, far[:, 1] - 60) <= 10.0 + 1e-9)
    assert Point(140, 60).buffer(10.0 - DISK_CHORD_ERROR, quad_segs=64).within(cut.disk)


def test_split_with_tangent_points_at_polygon_vertices():
    figure = shapely.union(box(0, 0, 100, 40), box(100, 10, 160, 30))
    moving, rest, _ = split_at(figure, (100, 20), 10, np.array([100.0, 10.0]), np.array([100.0, 30.0]),
                               np.array([1.0, 0.0]))
    assert moving.symmetric_difference(box(100, 10, 160, 30)).area < 1e-9
    assert rest.symmetric_difference(box(0, 0, 100, 40)).area < 1e-9
    moving, rest, _ = split_at(figure, (100, 20), 10, np.array([100.0, 10.0]), np.array([100.0, 30.0]),
                               np.array([-1.0, 0.0]))
    assert moving.symmetric_difference(box(0, 0, 100, 40)).area < 1e-9


def test_split_on_a_hole_boundary_keeps_the_peninsula():
    # a square with a C-shaped hole wrapping a peninsula: both tangent points lie on the hole's ring
    outer = [(0, 0), (100, 0), (100, 100), (0, 100)]
    hole = [(20, 20), (80, 20), (80, 80), (20, 80), (20, 60), (60, 60), (60, 40), (20, 40)]
    figure = shapely.orient_polygons(Polygon(outer, [hole]))
    assert figure.is_valid
    # the peninsula is the bar [0, 60] x [40, 60] entering the hole from the left
    moving, rest, _ = split_at(figure, (40, 50), 10, np.array([40.0, 40.0]), np.array([40.0, 60.0]),
                               np.array([1.0, 0.0]))
    assert moving.symmetric_difference(box(40, 40, 60, 60)).area < 1e-9
    assert rest.union(moving).symmetric_difference(figure).area < 1e-9


def test_cut_on_a_loop_is_refused():
    ring = shapely.orient_polygons(Polygon([(0, 0), (100, 0), (100, 100), (0, 100)],
                                           [[(20, 20), (80, 20), (80, 80), (20, 80)]]))
    sk = build_skeleton(ring)
    p = snap_joint(sk, 50.0, 10.0)
    side = choose_side(sk, p, 90.0, 10.0)
    with pytest.raises(DeformationError, match="loop .* hole"):
        cut_fragment(sk, Joint(p, side))
    with pytest.raises(DeformationError, match="loop"):
        rotate_fragment(sk, Joint(p, side), 20.0)


# ------------------------------------------------------------------------------------------ rigidity


def _rigidity_case(arm_half: int, arm_end: int, joint_x: float, angle: float):
    figure = t_shape(arm_half=arm_half, arm_end=arm_end)
    sk = build_skeleton(figure)
    p = snap_joint(sk, joint_x, 60.0)
    side = choose_side(sk, p, arm_end - 1.0, 60.0)
    new = rotate_fragment(sk, Joint(p, side), angle)
    o = np.array([p.x, p.y])
    arm_part = np.array([(p.x, 60 - arm_half), (arm_end, 60 - arm_half), (arm_end, 60 + arm_half),
                         (p.x, 60 + arm_half)], float)
    turned = Polygon(screen_rotate(arm_part, o, angle))
    return figure, new, o, float(p.r), turned


@settings(max_examples=min(15, settings().max_examples))
@given(
    arm_half=st.integers(6, 14),
    arm_len=st.integers(45, 80),
    joint_frac=st.floats(0.35, 0.65),
    angle=st.floats(-120.0, 120.0).filter(lambda a: abs(a) > 1.0),
)
def test_turned_arm_is_the_analytic_rotation(arm_half, arm_len, joint_frac, angle):
    arm_end = 100 + arm_len
    joint_x = 100 + round(joint_frac * arm_len)
    # the vertex where the tip's corner branches meet lies arm_half px from the tip: keep clear of it, so that
    # the joint is inside the axis and the turned part reaches beyond the disk's neighbourhood
    assume(arm_end - joint_x >= 2.5 * arm_half)
    figure, new, o, r, turned = _rigidity_case(arm_half, arm_end, joint_x, angle)
    assert new.is_valid
    assert r == pytest.approx(arm_half, abs=1e-6)
    # the turned part: points of the new figure beyond the turned cut line, away from the joint
    xs, ys = grid()
    t = math.radians(angle)
    u = (xs - o[0]) * math.cos(t) - (ys - o[1]) * math.sin(t)  # coordinate along the turned arm
    v = (xs - o[0]) * math.sin(t) + (ys - o[1]) * math.cos(t)
    analytic = (u >= 0) & (u <= arm_end - o[0]) & (np.abs(v) <= arm_half)
    rest = figure.difference(box(o[0], 0, 400, 400))
    # compare away from the joint and outside the unmoved rest (where the two may overlap)
    away = (np.hypot(xs - o[0], ys - o[1]) > 1.6 * r) & ~raster(rest)
    got = raster(new) & (u >= 0) & away
    assert (analytic & away).sum() > 30
    assert iou(got, analytic & away) >= 0.99
    # the rest, away from the disk and from both places of the arm, is unchanged pixel for pixel
    old_arm = (xs >= o[0]) & (np.abs(ys - 60) <= arm_half + 1)
    near = np.hypot(xs - o[0], ys - o[1]) <= r + 1.0
    keep = ~near & ~old_arm & ~((u >= -1) & (np.abs(v) <= arm_half + 1))
    assert np.array_equal(raster(new) & keep, raster(figure) & keep)
    # area: the rest plus the turned part, minus their overlap, plus the uncovered part of the disk
    exact_disk = Point(o).buffer(r, quad_segs=256)
    expected = shapely.union_all([rest, turned, exact_disk]).area
    overlap = rest.intersection(turned).area
    assert new.area == pytest.approx(expected, abs=0.02 * 2 * math.pi * r)
    assert new.area <= figure.area - overlap + exact_disk.area + 1e-6


def test_arm_turned_into_the_body_overlaps_as_a_union():
    figure, new, o, r, turned = _rigidity_case(10, 180, 120.0, 160.0)
    rest = figure.difference(box(o[0], 0, 400, 400))
    assert rest.intersection(turned).area > 100  # it really overlaps the body
    expected = shapely.union_all([rest, turned, Point(o).buffer(r, quad_segs=256)])
    assert geom_iou(new, expected) >= 0.999
    assert new.area < figure.area


# --------------------------------------------------------------------------------- angles and identities


def test_plus_then_minus_gives_the_figure_back(tee):
    figure, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    once = rotate_fragment(sk, Joint(p, choose_side(sk, p, 175.0, 60.0)), 40.0)
    sk1 = build_skeleton(once)
    tip = screen_rotate(np.array([[175.0, 60.0]]), (140.0, 60.0), 40.0)[0]
    j1 = resolve_joint(sk1, 140.0, 60.0, tip[0], tip[1])
    back = rotate_fragment(sk1, j1, -40.0)
    assert back.is_valid
    assert geom_iou(back, figure) >= 0.995


@pytest.mark.parametrize("angle", [360.0, -360.0, 720.0, 1080.0])
def test_full_turns_give_the_figure_back(tee, angle):
    figure, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    new = rotate_fragment(sk, Joint(p, choose_side(sk, p, 175.0, 60.0)), angle)
    assert geom_iou(new, figure) >= 0.9999


def test_angles_of_any_size_and_sign(tee):
    _, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    cut = cut_fragment(sk, Joint(p, choose_side(sk, p, 175.0, 60.0)))
    for a in (30.0, -45.0, 179.0, 250.0):
        for k in (-2, 1, 3):
            assert geom_iou(cut.figure_at(a + 360.0 * k), cut.figure_at(a)) >= 0.99999
    assert wrap_angle(540.0) == 180.0 and wrap_angle(-180.0) == 180.0 and wrap_angle(360.0) == 0.0


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_non_finite_angles_are_refused(tee, bad):
    _, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    joint = Joint(p, choose_side(sk, p, 175.0, 60.0))
    cut = cut_fragment(sk, joint)
    with pytest.raises(DeformationError, match="angle"):
        cut.figure_at(bad)
    with pytest.raises(DeformationError, match="angle"):
        rotate_fragment(sk, joint, bad)


def test_preview_matches_the_full_rotation(tee):
    figure, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    joint = Joint(p, choose_side(sk, p, 175.0, 60.0))
    cut = cut_fragment(sk, joint)
    assert cut.figure_at(0.0).symmetric_difference(figure).area < 0.5  # only the disk's chord notches
    for a in (25.0, -70.0):
        assert geom_iou(cut.figure_at(a), rotate_fragment(sk, joint, a)) >= 0.9999


def test_joint_with_zero_radius_is_refused(tee):
    _, sk = tee
    radii = np.asarray(sk.node_radius)
    leaf = int(np.flatnonzero(radii == 0)[0])
    x, y = np.asarray(sk.nodes)[leaf]
    p = snap_joint(sk, x, y)
    with pytest.raises(DeformationError, match="radius"):
        cut_fragment(sk, Joint(p, sk.sides(p)[0]))


def test_second_rotation_at_a_laid_back_disk_turns_the_limb(tee):
    # after one rotation the joint disk's polygon leaves a cluster of skeleton vertices around its centre;
    # the joint resolved there must still cut the limb off, not a sliver of the body
    figure, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    once = rotate_fragment(sk, Joint(p, choose_side(sk, p, 175.0, 60.0)), 30.0)
    sk1 = build_skeleton(once)
    tip = screen_rotate(np.array([[170.0, 60.0]]), (140.0, 60.0), 30.0)[0]
    joint = resolve_joint(sk1, 140.0, 60.0, tip[0], tip[1])
    cut = cut_fragment(sk1, joint)
    assert cut.moving.covers(Point(tip)) and not cut.moving.intersects(Point(40, 40))
    assert cut.moving.area == pytest.approx(40 * 20, rel=0.05)


@st.composite
def star_polygons(draw):
    """Random star-shaped polygons with integer vertices (8 to 24 rays of radius 15 to 60 px)."""
    n = draw(st.integers(8, 24))
    radii = draw(st.lists(st.integers(15, 60), min_size=n, max_size=n))
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    pts = np.column_stack([100 + np.round(np.cos(t) * radii), 100 + np.round(np.sin(t) * radii)])
    return figure_from_points(pts)


@settings(max_examples=min(25, settings().max_examples))
@given(figure=star_polygons(), pick=st.integers(0, 10_000), angle=st.floats(-170, 170))
def test_cuts_of_random_polygons_tile_the_figure(figure, pick, angle):
    sk = build_skeleton(figure)
    pts = np.asarray(sk.points)
    inner = np.flatnonzero(pts[:, 2] >= 1.0)
    if inner.size == 0:
        return
    x, y = pts[inner[pick % inner.size], :2]
    p = snap_joint(sk, x, y)
    sides = sk.sides(p)
    side = sides[pick % len(sides)]
    try:
        cut = cut_fragment(sk, Joint(p, side))
    except DeformationError as err:
        assert "radius" in str(err) or "cuts nothing" in str(err)
        return
    # the two pieces tile the figure, and the moving one holds the side's far end beyond the disk
    assert cut.moving.intersection(cut.rest).area < 1e-6 * figure.area
    assert cut.moving.union(cut.rest).symmetric_difference(figure).area < 1e-6 * figure.area
    assert cut.moving.area > 0 and cut.rest.area >= 0
    new = rotate_fragment(sk, Joint(p, side), angle)
    assert new.is_valid
    # the new figure holds the turned moving part and the disk, and nothing beyond them and the rest
    turned = shapely.transform(cut.moving, lambda q: screen_rotate(q, (p.x, p.y), angle))
    assert turned.difference(new).area < 1e-3 * turned.area + 1e-6
    exact_disk = Point(p.x, p.y).buffer(p.r, quad_segs=256)
    assert new.difference(shapely.union_all([cut.rest, turned, exact_disk])).area < 1e-3


# ---------------------------------------------------------------------------- split_at on hand-made cuts

_SQUARE = box(0, 0, 40, 40)


def test_split_at_a_corner_gives_the_quarter_and_the_bisector():
    o, c1, c2 = (20.0, 20.0), np.array([40.0, 20.0]), np.array([20.0, 40.0])
    moving, rest, b = split_at(_SQUARE, o, 20.0, c1, c2, np.array([1.0, 0.2]))
    assert moving.symmetric_difference(box(20, 20, 40, 40)).area < 1e-9
    assert rest.symmetric_difference(_SQUARE.difference(box(20, 20, 40, 40))).area < 1e-9
    assert b == pytest.approx(np.array([1.0, 1.0]) / math.sqrt(2), abs=1e-12)
    # the other way: the three quarters move, the bisector flips
    moving, rest, b = split_at(_SQUARE, o, 20.0, c1, c2, np.array([-1.0, -0.3]))
    assert moving.symmetric_difference(_SQUARE.difference(box(20, 20, 40, 40))).area < 1e-9
    assert b == pytest.approx(-np.array([1.0, 1.0]) / math.sqrt(2), abs=1e-12)
    # integer input works the same
    moving, _, b = split_at(_SQUARE, (20, 20), 20, [40, 20], [20, 40], [1, 0])
    assert moving.symmetric_difference(box(20, 20, 40, 40)).area < 1e-9


def test_split_at_opposite_radii_cuts_straight_across():
    o, c1, c2 = (20.0, 20.0), np.array([20.0, 0.0]), np.array([20.0, 40.0])
    moving, rest, b = split_at(_SQUARE, o, 20.0, c1, c2, np.array([1.0, 0.3]))
    assert moving.symmetric_difference(box(20, 0, 40, 40)).area < 1e-9
    assert b == pytest.approx([1.0, 0.0], abs=1e-12)
    moving, rest, b = split_at(_SQUARE, o, 20.0, c2, c1, np.array([-1.0, -0.3]))
    assert moving.symmetric_difference(box(0, 0, 20, 40)).area < 1e-9
    assert b == pytest.approx([-1.0, 0.0], abs=1e-12)


@pytest.mark.parametrize(
    "c1, c2",
    [((40.0, 20.0), (40.0, 20.0)), ((20.0, 20.0), (20.0, 40.0)), ((40.0, 20.0), (20.0, 20.0)),
     ((40.0, 20.0), (40.0, 20.0 + 1e-10))],
)
def test_split_at_refuses_coinciding_tangent_points(c1, c2):
    with pytest.raises(DeformationError, match="^the joint's tangent points coincide: nothing is cut off there$"):
        split_at(_SQUARE, (20.0, 20.0), 20.0, np.array(c1), np.array(c2), np.array([1.0, 0.0]))


def test_split_at_refuses_radii_ending_on_two_rings():
    ring = Polygon([(0, 0), (100, 0), (100, 100), (0, 100)], [[(20, 20), (80, 20), (80, 80), (20, 80)]])
    with pytest.raises(DeformationError, match=r"^the joint at \(50\.0, 10\.0\) lies on a loop"):
        split_at(ring, (50.0, 10.0), 10.0, np.array([50.0, 0.0]), np.array([50.0, 20.0]), np.array([1.0, 0.0]))


def test_split_at_picks_the_component_holding_the_joint():
    two = shapely.MultiPolygon([box(0, 0, 40, 40), box(100, 0, 140, 40)])
    moving, rest, _ = split_at(two, (120.0, 20.0), 20.0, np.array([120.0, 0.0]), np.array([120.0, 40.0]),
                               np.array([1.0, 0.0]))
    assert moving.symmetric_difference(box(120, 0, 140, 40)).area < 1e-9
    assert rest.symmetric_difference(shapely.union(box(0, 0, 40, 40), box(100, 0, 120, 40))).area < 1e-9


# ------------------------------------------------------------------------------ the cut's own figures


def test_a_cut_without_its_cached_base_gives_the_same_figures(tee):
    import dataclasses

    _, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    cut = cut_fragment(sk, Joint(p, choose_side(sk, p, 175.0, 60.0)))
    bare = dataclasses.replace(cut, _base=None)
    for a in (0.0, 30.0, -75.0):
        assert bare.figure_at(a).symmetric_difference(cut.figure_at(a)).area < 1e-9
    assert cut.figure_at(0.0).geom_type in ("Polygon", "MultiPolygon")
    # without tangent points the result is the normalized preview; with them the corners sit on the circle,
    # filling the chord notches beside C1 and C2 on the uncovered side
    # (unthinned: thinning may then take vertices of the filled corners again, within THIN_TOLERANCE)
    plain = dataclasses.replace(cut, tangents=None).result(30.0, thin=False)
    assert plain.symmetric_difference(cut.figure_at(30.0)).area < 1e-6
    cornered = cut.result(30.0, thin=False)
    assert cornered.area - plain.area > 1e-3
    assert cornered.difference(plain).area == pytest.approx(cornered.area - plain.area, abs=1e-9)


def test_the_cut_reports_its_joint_circle_and_direction(tee):
    _, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    joint = Joint(p, choose_side(sk, p, 175.0, 60.0))
    cut = cut_fragment(sk, joint)
    assert cut.joint is joint and cut.centre == (140.0, 60.0) and cut.radius == pytest.approx(10.0)
    assert cut.direction == pytest.approx((1.0, 0.0), abs=1e-12)
    assert sorted(map(tuple, cut.tangents.tolist())) == [(140.0, 50.0), (140.0, 70.0)]
    assert math.pi * (10 - DISK_CHORD_ERROR) ** 2 < cut.disk.area < math.pi * 100  # inscribed, within the chord error
    assert cut.rest.union(cut.disk).covers(Point(140, 60).buffer(9.9))
    assert cut.result(0.0).symmetric_difference(cut.rest.union(cut.moving)).area < 0.5
    with pytest.raises(DeformationError, match="angle"):
        cut.result(float("nan"))
