"""The degenerate-node rule of ``resolve_joint`` (``medialedit.core.deform.joint``) at a flat roof's apex.

The figure is a house whose roof meets at (100, 127) at about 149 degrees. A click 0.8 px from the apex snaps to
that corner (radius 0), which gives way to the nearest point inside the apex's spoke. Turning the body from
there keeps only about 30 degrees of the joint circle for the rest (under the 45 degree limit), but with
nothing better within the snap radius that real circle is still preferred to the corner. Also: the snap radius
of the click."""

from __future__ import annotations

import math

import numpy as np
import pytest

from medialedit.core.deform import resolve_joint, snap_joint
from medialedit.core.deform.fragment import rest_arc_degrees
from medialedit.core.deform.joint import MIN_JOINT_RADIUS, MIN_REST_ARC
from medialedit.core.errors import SkeletonError
from medialedit.core.medial import build_skeleton
from medialedit.core.shape import figure_from_points

HOUSE = [(0, 0), (200, 0), (200, 100), (100, 127), (0, 100)]
APEX = (100.0, 127.0)


@pytest.fixture
def house():
    return build_skeleton(figure_from_points(HOUSE))


@pytest.mark.parametrize("click", [(100.0, 126.2), (100.0, 125.5)])
def test_a_corner_gives_way_to_a_real_circle_even_when_its_cut_keeps_little(house, click):
    sk = house
    first = snap_joint(sk, *click)
    assert np.allclose(first.xy, APEX) and first.r == 0.0
    body = resolve_joint(sk, *click, 100.0, 50.0)
    p = body.point
    assert p.node is None and np.allclose(p.xy, click, atol=1e-9)
    half_angle = math.atan2(100.0, 27.0)  # between the roof and the vertical bisector
    assert math.isclose(p.r, (APEX[1] - click[1]) * math.sin(half_angle), rel_tol=1e-9)
    assert p.r >= MIN_JOINT_RADIUS
    assert sk.nodes[int(body.side.towards)][1] < click[1]  # the side towards the body
    assert rest_arc_degrees(sk, p, body.side) < MIN_REST_ARC
    tip = resolve_joint(sk, *click, 100.0, 126.9)  # towards the apex: the same point, the other side
    assert tip.point == p and tip.side != body.side
    assert rest_arc_degrees(sk, p, tip.side) >= MIN_REST_ARC


def test_the_snap_radius_of_the_click():
    """24.5 px from the centre line of a bar 40 px wide: beyond the default 4 px, within an explicit 5."""
    sk = build_skeleton(figure_from_points([(20, 100), (420, 100), (420, 140), (20, 140)]))
    with pytest.raises(SkeletonError):
        resolve_joint(sk, 200.0, 144.5, 300.0, 120.0)
    joint = resolve_joint(sk, 200.0, 144.5, 300.0, 120.0, snap=5.0)
    assert np.allclose(joint.point.xy, (200.0, 120.0))
