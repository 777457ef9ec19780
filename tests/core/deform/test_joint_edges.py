"""Joints at the edges of their rules (medialedit.core.deform.joint): the direction of a side whose samples all
sit on the joint, and the threshold that decides it.

Written for the mutation run of docs/testing.md. The skeletons here are hand-made stand-ins with the few
attributes the functions read, so that the samples can be placed a hair from the joint (a real skeleton never
places them so); the answers are analytic unit vectors.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
import shapely

from medialedit.core.deform import resolve_joint, snap_joint
from medialedit.core.deform.fragment import rest_arc_degrees, tangent_direction
from medialedit.core.errors import DeformationError
from medialedit.core.medial import Side, SkeletonPoint, build_skeleton
from medialedit.core.shape import normalize_figure


def _one_edge(samples, far_node, r, forward=True, tangents=((0.0, 0.0), (0.0, 0.0))):
    """A one-edge skeleton from the joint (a node at the first sample along the side) to ``far_node``."""
    pts = np.asarray(samples, dtype=float)
    xy = pts[0, :2] if forward else pts[-1, :2]
    nodes = np.array([xy, far_node], dtype=float) if forward else np.array([far_node, xy], dtype=float)
    sk = SimpleNamespace(edge_points=lambda e: pts, edge_nodes=np.array([[0, 1]]), nodes=nodes)
    here = 0 if forward else 1
    point = SkeletonPoint(float(xy[0]), float(xy[1]), float(r), here, None, None, 0.0, np.zeros((2, 2)), (0, 1))
    side = Side(0, 1 - here, (0, 1), np.asarray(tangents, dtype=float), forward)
    return sk, point, side


@pytest.mark.parametrize("forward", [True, False])
@pytest.mark.parametrize(
    ("r", "offset"),
    [
        (0.3, 0.9e-6),  # a radius under 1: the threshold is 1e-6 px
        (1.5, 1.4e-6),  # the threshold is 1e-6 * r
        (3.0, 2.9e-6),
    ],
)
def test_samples_within_the_threshold_give_the_direction_to_the_far_node(r, offset, forward):
    samples = [(5.0, 5.0, r), (5.0 + offset, 5.0, r)]
    if not forward:
        samples = samples[::-1]
    sk, point, side = _one_edge(samples, (5.0, 9.0), r, forward)
    # every sample is within the threshold of the joint: the chord to the side's far node (straight down) decides
    assert tangent_direction(sk, point, side) == pytest.approx([0.0, 1.0], abs=1e-12)


@pytest.mark.parametrize(("r", "offset"), [(0.3, 1.1e-6), (1.5, 1.6e-6), (3.0, 3.1e-6), (0.3, 1e-3)])
def test_a_sample_beyond_the_threshold_gives_its_own_direction(r, offset):
    sk, point, side = _one_edge([(5.0, 5.0, r), (5.0 + offset, 5.0, r), (9.0, 1.0, r)], (5.0, 9.0), r)
    assert tangent_direction(sk, point, side) == pytest.approx([1.0, 0.0], abs=1e-9)


def test_the_first_sample_clearly_away_wins_over_later_ones():
    sk, point, side = _one_edge([(5.0, 5.0, 1.0), (5.0, 5.0, 1.0), (8.0, 9.0, 1.0), (5.0, 20.0, 1.0)],
                                (5.0, 20.0), 1.0)
    assert tangent_direction(sk, point, side) == pytest.approx([0.6, 0.8], abs=1e-12)


def test_a_side_of_zero_length_is_refused_in_one_line():
    sk, point, side = _one_edge([(5.0, 5.0, 1.0), (5.0, 5.0, 1.0)], (5.0, 5.0), 1.0)
    with pytest.raises(DeformationError, match="zero length") as err:
        tangent_direction(sk, point, side)
    assert "\n" not in str(err.value)


# ------------------------------------------------------------------------------ the rest arc, analytically


def _arc_case(tangents, towards, r=1.0):
    """The rest arc at a joint at the origin whose side runs towards ``towards``, with the given tangent points."""
    sk, point, side = _one_edge([(0.0, 0.0, r), (*towards, r)], towards, r, tangents=tangents)
    return rest_arc_degrees(sk, point, side)


@pytest.mark.parametrize("d", [0.8, 0.3, 5.0])
def test_the_rest_arc_of_a_right_angle_corner(d):
    # radii to the left and up; a side running away from that corner turns 270 degrees of the circle
    tangents = ((-d, 0.0), (0.0, -d))
    assert _arc_case(tangents, (3.0, 3.0), r=d) == pytest.approx(90.0, abs=1e-9)
    # and the side running into the corner turns the 90 degrees between the radii
    assert _arc_case(tangents, (-3.0, -3.0), r=d) == pytest.approx(270.0, abs=1e-9)


def test_the_rest_arc_is_the_angle_between_the_radii_whatever_their_lengths():
    t = math.radians(120.0)
    tangents = ((0.5, 0.0), (3.0 * math.cos(t), 3.0 * math.sin(t)))
    bisector = (math.cos(t / 2), math.sin(t / 2))
    assert _arc_case(tangents, bisector) == pytest.approx(360.0 - 120.0, abs=1e-9)
    assert _arc_case(tangents, (-bisector[0], -bisector[1])) == pytest.approx(120.0, abs=1e-9)


def _unit_beyond_one(sign):
    """A vector v whose normalized dot product with sign * v rounds beyond +-1 (as rest_arc_degrees computes it)."""
    rng = np.random.default_rng(0)
    for _ in range(10_000):
        v = rng.normal(size=2)
        u = v / np.hypot(*v)
        w = sign * v / np.hypot(*(sign * v))
        if abs(float(u @ w)) > 1.0:
            return v
    raise AssertionError("no such vector")


def test_opposite_radii_whose_dot_product_rounds_below_minus_one_give_half_the_circle():
    v = _unit_beyond_one(-1.0)
    tangents = (tuple(v), tuple(-v))
    assert _arc_case(tangents, (-v[1], v[0])) == pytest.approx(180.0, abs=1e-9)


def test_coinciding_radius_directions_whose_dot_product_rounds_above_one_give_no_or_all_of_the_rest():
    v = _unit_beyond_one(+1.0)
    tangents = (tuple(v), tuple(2.0 * v))
    assert _arc_case(tangents, tuple(v)) == pytest.approx(360.0, abs=1e-9)
    assert _arc_case(tangents, tuple(-v)) == pytest.approx(0.0, abs=1e-9)


def test_a_degenerate_side_keeps_no_rest_arc():
    # a tangent point at the joint itself
    assert _arc_case(((0.0, 0.0), (0.0, -1.0)), (1.0, 0.0)) == 0.0
    # a side of zero length: no direction to tell the moving part by
    sk, point, side = _one_edge([(0.0, 0.0, 1.0), (0.0, 0.0, 1.0)], (0.0, 0.0), 1.0,
                                tangents=((-1.0, 0.0), (0.0, -1.0)))
    assert rest_arc_degrees(sk, point, side) == 0.0


# ------------------------------------------------------------------------------ resolving, at the edges


def test_resolve_snaps_with_its_own_radius(tee):
    _, sk = tee
    # (165, 60) is 5 px from the node at the arm's end (170, 60): inside the snap radius 10, not 4 or 0
    assert resolve_joint(sk, 165.0, 60.0, 175.0, 60.0, snap=10.0).point.node is not None
    assert resolve_joint(sk, 165.0, 60.0, 175.0, 60.0, snap=10.0).point == snap_joint(sk, 170.0, 60.0, snap=0.5)
    for snap in (4.0, 0.0):
        p = resolve_joint(sk, 165.0, 60.0, 175.0, 60.0, snap=snap).point
        assert p.node is None and (p.x, p.y) == pytest.approx((165.0, 60.0))


def test_a_corner_gives_way_past_another_corner_to_the_tab_centre():
    # a 3 x 3 tab on a bar: its two outer corners are zero-radius nodes 3 px apart, its centre node has r = 1.5
    figure = normalize_figure(shapely.union(shapely.box(0, 0, 200, 40), shapely.box(100, 40, 103, 43)))
    sk = build_skeleton(figure)
    first = snap_joint(sk, 101.5, 44.5)
    assert first.r == 0.0 and first.node is not None
    j = resolve_joint(sk, 101.5, 44.5, 101.5, 20.0)
    # the other corner (r = 0) is the next candidate; it is passed over, not the end of the search
    assert (j.point.x, j.point.y, j.point.r) == pytest.approx((101.5, 41.5, 1.5))
    assert rest_arc_degrees(sk, j.point, j.side) >= 45.0
