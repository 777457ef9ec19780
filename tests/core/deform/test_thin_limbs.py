"""Joints on a bar one pixel wide (medialedit.core.deform): the inscribed radius is exactly
:data:`~medialedit.core.deform.MIN_JOINT_RADIUS` there, the smallest radius that still bends.

Written for the mutation run of docs/testing.md. Oracles: the bar's analytic halves (shapely boxes).
"""

from __future__ import annotations

import pytest
import shapely

from medialedit.core.deform import MIN_JOINT_RADIUS, Joint, choose_side, cut_fragment, pick, resolve_joint, snap_joint
from medialedit.core.medial import build_skeleton


@pytest.fixture(scope="module")
def bar():
    return build_skeleton(shapely.box(0, 0, 20, 1))


def test_a_joint_of_the_smallest_radius_is_cut(bar):
    p = snap_joint(bar, 10.0, 0.5)
    assert p.r == MIN_JOINT_RADIUS == 0.5
    cut = cut_fragment(bar, Joint(p, choose_side(bar, p, 19.0, 0.5)))
    assert cut.moving.symmetric_difference(shapely.box(10, 0, 20, 1)).area < 1e-9
    assert pick(bar, (10.0, 0.5), target=(19.0, 0.5)).bendable


@pytest.mark.parametrize("click", [(0.5, 0.5), (19.5, 0.5)])
def test_a_node_of_the_smallest_radius_is_kept_as_the_joint(bar, click):
    first = snap_joint(bar, *click)
    assert first.node is not None and first.r == MIN_JOINT_RADIUS
    joint = resolve_joint(bar, *click, 10.0, 0.5)
    assert joint.point == first
