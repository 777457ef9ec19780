"""Reaching with two joints (issue 14): the analytic two-link solution (exact end, kept link lengths, the bend's
side kept, straight towards a target out of reach), and the reach applied to a figure: the limb's end within
1 px of the target, the links within 0.5 px of their lengths, one step, exact undo, refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from medialedit.core.deform import cut_reach, two_link
from medialedit.core.deform.reach import turned_end
from medialedit.core.edit import EditDocument, Reach
from medialedit.core.errors import DeformationError

BAR = [(20, 100), (420, 100), (420, 140), (20, 140)]
SHOULDER, ELBOW = (120.0, 120.0), (270.0, 120.0)


def screen_turn(p, centre, deg):
    """An independent screen-CCW rotation (y points down): +x turns towards -y."""
    t = math.radians(deg)
    dx, dy = p[0] - centre[0], p[1] - centre[1]
    return np.array([centre[0] + dx * math.cos(t) + dy * math.sin(t), centre[1] - dx * math.sin(t) + dy * math.cos(t)])


def cross(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


coord = st.floats(-200, 200, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(coord, coord, coord, coord, st.floats(0.05, 0.95), st.floats(-math.pi, math.pi))
def test_two_link_reaches_every_reachable_target(x2, y2, ex, ey, where, heading):
    p1 = np.zeros(2)
    p2, pe = np.array([x2, y2]), np.array([ex, ey])
    l1, l2 = np.hypot(*p2), np.hypot(*(pe - p2))
    if min(l1, l2) < 1.0 or abs(cross(p2 - p1, pe - p2)) < 1e-3 * l1 * l2:
        return
    lo, hi = abs(l1 - l2), l1 + l2
    d = lo + (hi - lo) * where
    target = d * np.array([math.cos(heading), math.sin(heading)])
    sol = two_link(p1, p2, pe, target)
    assert sol.reachable
    elbow = screen_turn(p2, p1, sol.angles[0])
    end = screen_turn(screen_turn(pe, p2, sol.angles[1]), p1, sol.angles[0])  # outer joint first, as the chain
    assert np.allclose(end, target, atol=1e-6) and np.allclose(sol.end, target, atol=1e-6)
    assert np.allclose(elbow, sol.elbow, atol=1e-6)
    assert math.isclose(np.hypot(*(elbow - p1)), l1, rel_tol=1e-9)
    assert math.isclose(np.hypot(*(end - elbow)), l2, rel_tol=1e-9, abs_tol=1e-6)
    # the elbow bends to the side it bent to before
    assert cross(elbow - p1, end - elbow) * cross(p2 - p1, pe - p2) > 0


def test_out_of_reach_stretches_straight_towards_the_target():
    p1, p2, pe = np.zeros(2), np.array([100.0, 0.0]), np.array([150.0, 30.0])
    target = np.array([-300.0, 400.0])
    sol = two_link(p1, p2, pe, target)
    assert not sol.reachable
    l1, l2 = 100.0, math.hypot(50.0, 30.0)
    u = target / np.hypot(*target)
    assert np.allclose(sol.end, u * (l1 + l2), atol=1e-6)
    assert np.allclose(sol.elbow, u * l1, atol=1e-6)
    with pytest.raises(DeformationError, match="first joint"):
        two_link(p1, p2, pe, p1)


@pytest.mark.parametrize("target", [(300.0, 20.0), (250.0, 250.0), (200.0, 200.0), (380.0, 60.0)])
def test_reach_lands_on_the_target_and_keeps_the_links(target):
    doc = EditDocument.from_polygon(BAR, size=(640, 480))
    before = doc.figure
    cut = cut_reach(doc.skeleton, *SHOULDER, *ELBOW)
    sol = cut.solve(*target)
    assert sol.reachable
    assert np.allclose(turned_end(cut, sol.angles), target, atol=1e-6)
    l1 = float(np.hypot(*np.subtract(cut.chain.centres[1], cut.chain.centres[0])))
    l2 = float(np.hypot(*np.subtract(cut.end, cut.chain.centres[1])))
    assert doc.apply(Reach(*SHOULDER, *ELBOW, *target))
    assert len(doc.steps) == 1 and doc.operations[0].as_dict()["kind"] == "reach"
    sk = doc.skeleton
    # the limb's end: a vertex of the new figure (and a leaf of its skeleton) within 1 px of the target
    leaves = sk.nodes[np.asarray(sk.node_degree) == 1]
    assert np.hypot(*(leaves - target).T).min() <= 1.0
    corners = np.asarray(doc.figure.exterior.coords)
    assert np.hypot(*(corners - target).T).min() <= 1.0
    # the links: the new skeleton passes within 0.5 px of where the elbow went, so both lengths are kept
    elbow = sk.nearest_point(*sol.elbow)
    assert elbow.distance <= 0.5
    assert abs(math.dist(elbow.xy, cut.chain.centres[0]) - l1) <= 0.5
    assert abs(math.dist(elbow.xy, target) - l2) <= 0.5 + 1.0  # the end itself within 1 px
    doc.undo()
    assert doc.figure is before


def test_reach_out_of_range_points_the_limb_at_the_target():
    doc = EditDocument.from_polygon(BAR, size=(900, 480))
    cut = cut_reach(doc.skeleton, *SHOULDER, *ELBOW)
    target = (800.0, -200.0)
    sol = cut.solve(*target)
    assert not sol.reachable
    doc.apply(Reach(*SHOULDER, *ELBOW, *target))
    leaves = doc.skeleton.nodes[np.asarray(doc.skeleton.node_degree) == 1]
    hit = leaves[np.argmin(np.hypot(*(leaves - sol.end).T))]
    assert math.dist(hit, sol.end) <= 1.0
    u = np.subtract(target, SHOULDER) / math.dist(target, SHOULDER)
    v = (hit - SHOULDER) / math.dist(hit, SHOULDER)
    assert float(u @ v) > math.cos(math.radians(1.0))  # straight towards the target


def test_reach_refusals():
    doc = EditDocument.from_polygon(BAR, size=(640, 480))
    with pytest.raises(DeformationError, match="not on the part beyond"):
        doc.apply(Reach(*SHOULDER, *SHOULDER, 300, 20))
    with pytest.raises(DeformationError, match="finite"):
        Reach(*SHOULDER, *ELBOW, math.nan, 0)
    assert not doc.steps
    # a reach at the current pose turns nothing and is no step
    cut = cut_reach(doc.skeleton, *SHOULDER, *ELBOW)
    assert not doc.apply(Reach(*SHOULDER, *ELBOW, *cut.end))
    assert not doc.steps
