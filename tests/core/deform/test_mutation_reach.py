"""Reaching with two joints (``medialedit.core.deform.reach``): the two-link solution at the edges of its range,
its invariance under a shift of the whole limb, its refusals, and the reach cut on a bar (rows 100-140,
columns 20-420) whose joints and end are known by hand."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import shapely

from medialedit.core.deform import cut_reach, two_link
from medialedit.core.deform.reach import turned_end
from medialedit.core.errors import DeformationError, SkeletonError
from medialedit.core.medial import build_skeleton
from medialedit.core.shape import figure_from_points
from tests.core.deform._deform import screen_rotate

BAR = [(20, 100), (420, 100), (420, 140), (20, 140)]


def landed(p1, p2, pe, angles) -> np.ndarray:
    """The end after the elbow's turn and then the shoulder's (independent screen rotations)."""
    e = screen_rotate(np.array([pe], dtype=float), np.asarray(p2, dtype=float), angles[1])
    return screen_rotate(e, np.asarray(p1, dtype=float), angles[0])[0]


def test_the_ends_of_the_range_are_reachable_and_just_beyond_them_is_not():
    p1, p2, pe = (0.0, 0.0), (100.0, 0.0), (100.0, 50.0)  # links of 100 and 50: reach 50 to 150
    for target, ok in (((50.0, 0.0), True), ((0.0, 150.0), True), ((0.0, -49.5), False), ((150.5, 0.0), False)):
        sol = two_link(p1, p2, pe, target)
        assert sol.reachable is ok, target
        d = math.hypot(*target)
        expected = min(max(d, 50.0), 150.0) * np.asarray(target) / d
        assert np.allclose(sol.end, expected, atol=1e-6)
        assert np.allclose(landed(p1, p2, pe, sol.angles), expected, atol=1e-6)


def test_fully_stretched_and_fully_folded_limbs_never_fail():
    """At d = l1 + l2 or |l1 - l2| the law of cosines gives +-1 up to rounding, often just beyond it."""
    rng = np.random.default_rng(9)
    for _ in range(300):
        p1 = rng.uniform(-100, 100, 2)
        p2 = p1 + rng.uniform(-150, 150, 2)
        pe = p2 + rng.uniform(-150, 150, 2)
        l1, l2 = np.hypot(*(p2 - p1)), np.hypot(*(pe - p2))
        if min(l1, l2) < 1.0 or abs(l1 - l2) < 1.0:
            continue
        u = rng.normal(size=2)
        u /= np.hypot(*u)
        for d in (l1 + l2, l1 + l2 + 5.0, abs(l1 - l2), abs(l1 - l2) * 0.5):
            sol = two_link(p1, p2, pe, p1 + d * u)
            dc = min(max(d, abs(l1 - l2)), l1 + l2)
            assert np.allclose(sol.end, p1 + dc * u, atol=1e-6)
            assert np.allclose(landed(p1, p2, pe, sol.angles), p1 + dc * u, atol=1e-5)


def test_the_solution_moves_with_the_limb():
    """Shifting shoulder, elbow, end and target together changes no angle: the bend keeps its side."""
    rng = np.random.default_rng(4)
    for _ in range(100):
        p2, pe, t = rng.uniform(-150, 150, (3, 2))
        if min(np.hypot(*p2), np.hypot(*(pe - p2)), np.hypot(*t)) < 1.0:
            continue
        base = two_link((0.0, 0.0), p2, pe, t)
        off = rng.uniform(-500, 500, 2)
        moved = two_link(off, p2 + off, pe + off, t + off)
        assert np.allclose(moved.angles, base.angles, atol=1e-6)
        assert np.allclose(np.subtract(moved.end, off), base.end, atol=1e-6)
        assert moved.reachable == base.reachable


def test_refusals_of_the_two_link_solution():
    ok = [(0.0, 0.0), (100.0, 0.0), (150.0, 30.0), (50.0, 50.0)]
    for i in range(4):
        for j in range(2):
            bad = [list(p) for p in ok]
            bad[i][j] = math.nan
            with pytest.raises(DeformationError, match=re.escape("the reach coordinates must be finite numbers")):
                two_link(*bad)
    no_link = "^" + re.escape("a link of the reach has no length: pick two joints apart, before the limb's end") + "$"
    with pytest.raises(DeformationError, match=no_link):
        two_link((0, 0), (0, 0), (50, 0), (10, 10))
    with pytest.raises(DeformationError, match=no_link):
        two_link((0, 0), (50, 0), (50, 0), (10, 10))
    on_joint = "^" + re.escape("the reach target lies on the first joint: pick a target away from it") + "$"
    with pytest.raises(DeformationError, match=on_joint):
        two_link((5, 5), (50, 0), (80, 0), (5, 5))
    tiny = two_link((0.0, 0.0), (0.5, 0.0), (0.5, 0.5), (0.0, 0.6))  # links of half a pixel still work
    assert tiny.reachable and np.allclose(tiny.end, (0.0, 0.6), atol=1e-9)


@pytest.fixture(scope="module")
def bar_sk():
    return build_skeleton(figure_from_points(BAR))


def test_the_elbow_is_where_it_was_clicked_and_kept_off_a_node(bar_sk):
    inside = cut_reach(bar_sk, 120, 120, 270, 120)
    assert np.allclose(inside.chain.centres, [(120.0, 120.0), (270.0, 120.0)], atol=1e-12)
    assert inside.end in ((420.0, 100.0), (420.0, 140.0))  # the farthest point of the limb beyond the elbow
    at_node = cut_reach(bar_sk, 120, 120, 400, 120)  # the node where the right corner spokes meet
    assert np.allclose(at_node.chain.centres[1], (400.0 - 0.01, 120.0), atol=1e-9)
    with pytest.raises(
        DeformationError, match="^the two joints of a reach coincide: pick the second further along the branch$"
    ):
        cut_reach(bar_sk, 120, 120, 120.005, 120)


def test_the_snap_radius_is_used_for_both_clicks(bar_sk):
    """24.5 px from the centre line (radius 20): beyond the default 4 px, within an explicit 5."""
    with pytest.raises(SkeletonError):
        cut_reach(bar_sk, 120, 144.5, 270, 120)
    with pytest.raises(SkeletonError):
        cut_reach(bar_sk, 120, 120, 270, 144.5)
    wide = cut_reach(bar_sk, 120, 144.5, 270, 144.5, snap=5.0)
    assert np.allclose(wide.chain.centres, [(120.0, 120.0), (270.0, 120.0)], atol=1e-9)


@pytest.mark.parametrize("target", [(300.0, 20.0), (380.0, 60.0)])
def test_the_preview_the_result_and_the_pose_reach_the_target(bar_sk, target):
    cut = cut_reach(bar_sk, 120, 120, 270, 120)
    sol = cut.solve(*target)
    assert sol.reachable and np.allclose(turned_end(cut, sol.angles), target, atol=1e-6)
    pose = cut.pose(*target)
    assert pose.angles == sol.angles and pose.chain is cut.chain
    for geom in (cut.figure_at(*target), cut.result(*target)):
        assert shapely.distance(shapely.Point(target), geom.boundary) < 1e-6
        elbow = shapely.Point(sol.elbow)
        assert geom.covers(elbow) and shapely.distance(elbow, geom.boundary) > 19.0
        assert math.isclose(geom.area, figure_from_points(BAR).area, rel_tol=0.02)


def cross(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def test_a_straight_limb_takes_the_smaller_shoulder_turn_and_a_barely_bent_one_keeps_its_side():
    p1, p2 = np.zeros(2), np.array([100.0, 0.0])
    for target in ((50.0, 100.0), (120.0, -40.0)):
        sol = two_link(p1, p2, (150.0, 0.0), target)
        assert np.allclose(landed(p1, p2, (150.0, 0.0), sol.angles), target, atol=1e-6)
        other = two_link(p1, p2, (150.0, 1e-3), target)  # bent one way: one of the two solutions
        mirror = two_link(p1, p2, (150.0, -1e-3), target)
        assert abs(sol.angles[0]) <= min(abs(other.angles[0]), abs(mirror.angles[0])) + 1e-6
    for tiny in (1e-7, -1e-7):
        pe = np.array([150.0, tiny])
        for target in ((100.0, 50.0), (100.0, -50.0), (60.0, 90.0)):
            sol = two_link(p1, p2, pe, target)
            elbow, end = np.asarray(sol.elbow), np.asarray(sol.end)
            assert np.allclose(end, target, atol=1e-6)
            assert cross(elbow - p1, end - elbow) * cross(p2 - p1, pe - p2) > 0.0, (tiny, target)


def test_the_limbs_end_is_the_farthest_point_beyond_the_elbow():
    """A bar with a slanted end (its far corner (440, 140)); an L whose upright limb has a slanted top (its far
    corner (280, 20), neither the rightmost nor the lowest point beyond the elbow)."""
    slanted = build_skeleton(figure_from_points([(20, 100), (420, 100), (440, 140), (20, 140)]))
    assert cut_reach(slanted, 120, 120, 270, 120).end == (440.0, 140.0)
    ell = figure_from_points([(20, 300), (280, 300), (280, 20), (320, 30), (320, 340), (20, 340)])
    cut = cut_reach(build_skeleton(ell), 100, 320, 300, 200)
    assert np.allclose(cut.chain.centres[1], (300.0, 200.0), atol=1e-6)
    assert cut.end == (280.0, 20.0)
