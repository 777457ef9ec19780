"""Picking a joint (medialedit.core.deform.pick): one call tells the joint, its sides, the side a press turns,
whether it can bend and what would move; and it always agrees with what a rotation at the same click turns.

Oracles: the tee's analytic pieces (shapely boxes), :func:`resolve_joint` for the invariant, figure coverage of
the press for the side choice.
"""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, box

from medialedit.core.deform import Selection, cut_fragment, pick, resolve_joint
from medialedit.core.errors import DeformationError, SkeletonError
from medialedit.core.medial import build_skeleton
from tests.core.deform._deform import t_shape

ARM = box(140, 50, 180, 70)  # the part of the tee's arm beyond x = 140


def test_a_click_on_the_arm_offers_the_tip_and_shows_what_moves(tee):
    figure, sk = tee
    sel = pick(sk, (140.0, 57.0))
    assert isinstance(sel, Selection)
    assert sel.click == (140.0, 57.0)
    assert sel.centre == pytest.approx((140.0, 60.0)) and sel.radius == pytest.approx(10.0)
    assert sel.point == sel.joint.point and sel.side == sel.joint.side == sel.sides[sel.side_index]
    assert len(sel.sides) == 2 and len(sel.targets) == 2
    # without a target the smaller fragment (the tip) is offered first
    assert sel.bendable and sel.refusal == "" and sel.cut_error == ""
    assert sel.moving.symmetric_difference(ARM).area < 1e-6
    assert sel.cut.rest.union(sel.moving).symmetric_difference(figure).area < 1e-6
    assert sel.target == sel.targets[sel.side_index]


def test_every_side_target_maps_back_to_its_side(tee):
    _, sk = tee
    for click in ((140.0, 60.0), (60.0, 60.0), (120.0, 62.0), (170.0, 60.0)):
        sel = pick(sk, click)
        for i, target in enumerate(sel.targets):
            joint = resolve_joint(sk, *click, *target)
            if joint.point == sel.point:
                assert joint.side == sel.sides[i], (click, i)


def test_the_press_decides_the_side(tee):
    _, sk = tee
    sel = pick(sk, (140.0, 60.0))
    body = sel.towards(40.0, 40.0)
    assert body.click == sel.click and body.point == sel.point
    assert body.side != sel.side
    assert body.moving.covers(Point(40, 40)) and not body.moving.intersects(Point(175, 60))
    assert body.moving.symmetric_difference(box(20, 20, 140, 100).difference(box(100, 20, 140, 50))
                                            .difference(box(100, 70, 140, 100))).area < 1e-6
    tip = body.towards(175.0, 61.0)
    assert tip.side == sel.side and tip.moving.symmetric_difference(ARM).area < 1e-6
    assert pick(sk, (140.0, 60.0), target=(40.0, 40.0)).side == body.side


def test_with_side_switches_to_the_other_side(tee):
    _, sk = tee
    sel = pick(sk, (140.0, 60.0))
    other = sel.with_side(1 - sel.side_index)
    assert other.side_index == 1 - sel.side_index and other.side == sel.sides[1 - sel.side_index]
    assert other.moving.covers(Point(40, 40))
    # the current index or an index out of range gives the selection itself
    assert sel.with_side(sel.side_index) is sel
    assert sel.with_side(-1) is sel and sel.with_side(len(sel.sides)) is sel


@settings(max_examples=min(25, settings().max_examples), deadline=None)
@given(st.floats(22, 178), st.floats(22, 98), st.floats(0, 200), st.floats(0, 120))
def test_a_selection_is_what_a_rotation_at_the_click_turns(cx, cy, tx, ty):
    figure, sk = _tee()
    if not figure.covers(Point(cx, cy)):
        return
    try:
        sel = pick(sk, (cx, cy), target=(tx, ty))
    except SkeletonError:
        return
    joint = resolve_joint(sk, cx, cy, *sel.target)
    assert joint.point == sel.point and joint.side == sel.side
    assert sel.target == (tx, ty) or sel.side == resolve_joint(sk, cx, cy, tx, ty).side


_TEE = None


def _tee():
    global _TEE
    if _TEE is None:
        fig = t_shape()
        _TEE = fig, build_skeleton(fig)
    return _TEE


def test_a_joint_on_a_loop_cannot_bend():
    ring = shapely.Polygon([(0, 0), (100, 0), (100, 100), (0, 100)], [[(20, 20), (80, 20), (80, 80), (20, 80)]])
    sk = build_skeleton(ring)
    sel = pick(sk, (50.0, 10.0))
    assert not sel.bendable
    assert "loop" in sel.refusal and "(50.0, 10.0)" in sel.refusal and "\n" not in sel.refusal
    assert sel.cut is None and sel.moving is None and sel.cut_error == sel.refusal


def test_a_corner_cannot_bend(tee):
    _, sk = tee
    sel = pick(sk, (180.0, 50.0))
    assert sel.radius == 0.0 and not sel.bendable
    assert "radius 0.00 px" in sel.refusal and sel.moving is None


def test_a_failing_cut_is_reported_not_raised(tee, monkeypatch):
    pick_module = sys.modules["medialedit.core.deform.pick"]
    _, sk = tee

    def refuse(skeleton, joint):
        raise DeformationError("the cut at (1.0, 2.0) cuts nothing off: pick another joint or side")

    monkeypatch.setattr(pick_module, "cut_fragment", refuse)
    sel = pick(sk, (140.0, 60.0))
    assert sel.bendable  # no cut is needed to tell
    assert sel.cut is None and sel.moving is None and sel.cut_error.startswith("the cut at (1.0, 2.0)")


def test_the_cut_is_made_once_and_reused_for_the_same_joint(tee, monkeypatch):
    pick_module = sys.modules["medialedit.core.deform.pick"]
    _, sk = tee
    calls = []

    def counting(skeleton, joint):
        calls.append(joint)
        return cut_fragment(skeleton, joint)

    monkeypatch.setattr(pick_module, "cut_fragment", counting)
    sel = pick(sk, (140.0, 60.0))
    assert calls == []  # lazily
    cut = sel.cut
    assert sel.moving is cut.moving and len(calls) == 1
    again = sel.towards(176.0, 60.0)
    assert again.same_joint(sel) and again.cut is cut and len(calls) == 1
    other = sel.towards(40.0, 40.0)
    assert not other.same_joint(sel) and other.cut is not cut and len(calls) == 2
    # a selection on another skeleton is never the same joint
    assert not pick(build_skeleton(t_shape()), (140.0, 60.0)).same_joint(sel)
    assert not sel.same_joint(None)


def test_a_hidden_nearest_side_gives_way_to_the_shown_side_holding_the_press(tee):
    _, sk = tee
    click = tuple(sk.nodes[int(np.argmin(np.hypot(*(sk.nodes - (61.27, 60.0)).T)))])
    target = (94.8, 49.4)
    plain = pick(sk, click, target=target)
    shown = np.ones(sk.n_edges, dtype=bool)
    shown[plain.side.edge] = False
    sel = pick(sk, click, target=target, shown=shown)
    assert shown[sel.side.edge] and sel.point == plain.point
    assert sel.moving.covers(Point(target))
    assert sel.shown is shown


def test_a_hidden_spur_with_no_shown_part_holding_the_press_takes_the_first_shown_side(tee):
    _, sk = tee
    tip = int(np.argmin(np.hypot(*(sk.nodes - (170.0, 60.0)).T)))
    click = tuple(sk.nodes[tip])
    plain = pick(sk, click, target=(179.0, 51.0))
    assert sk.nodes[plain.side.towards] == pytest.approx([180.0, 50.0])  # the corner branch
    shown = np.ones(sk.n_edges, dtype=bool)
    shown[[s.edge for s in plain.sides if s.towards != 3 and sk.nodes[s.towards][0] == 180.0]] = False
    sel = pick(sk, click, target=(179.0, 51.0), shown=shown)
    assert shown[sel.side.edge]
    assert sk.nodes[sel.side.towards][0] < 170.0
    # the previous selection at the same click is kept instead, when there is one
    prev = pick(sk, click, target=(120.0, 60.0), shown=shown)
    assert pick(sk, click, target=(179.0, 51.0), shown=shown, previous=prev) is prev


def test_without_a_target_the_smallest_shown_side_is_offered(tee):
    _, sk = tee
    body = int(np.argmin(np.hypot(*(sk.nodes - (61.27, 60.0)).T)))  # where the body's corner branches meet
    click = tuple(sk.nodes[body])
    sel = pick(sk, click)
    assert sel.point.node == body and len(sel.sides) == 4
    corners = [s.edge for s in sel.sides if sk.nodes[s.towards][0] == 100.0]  # spurs to (100, 20), (100, 100)
    assert len(corners) == 2 and sel.side.edge in corners  # one edge each: the smallest fragments
    shown = np.ones(sk.n_edges, dtype=bool)
    shown[corners] = False
    left = pick(sk, click, shown=shown)  # the left part (3 edges) before the arm (3 edges): listed first
    assert left.point == sel.point and shown[left.side.edge]
    assert left.moving.covers(Point(21, 60)) and not left.moving.covers(Point(179, 60))
    shown[left.side.edge] = False
    arm = pick(sk, click, shown=shown)
    assert arm.moving.covers(Point(179, 60)) and not arm.moving.covers(Point(21, 60))
    # a mask of the wrong length is ignored
    assert pick(sk, click, shown=np.zeros(3, dtype=bool)).side == sel.side


def test_bad_clicks_are_refused_with_one_line(tee):
    _, sk = tee
    with pytest.raises(SkeletonError, match="no skeleton near"):
        pick(sk, (250.0, 200.0))
    for click, target, what in (((math.nan, 60.0), None, "joint"), ((140.0, 60.0), (math.inf, 0.0), "side")):
        with pytest.raises(DeformationError, match=f"^the {what} coordinates must be finite numbers, got ") as info:
            pick(sk, click, target=target)
        assert "\n" not in str(info.value)


def test_the_shown_edges_travel_with_every_derived_selection(tee):
    _, sk = tee
    shown = np.ones(sk.n_edges, dtype=bool)
    sel = pick(sk, (140.0, 60.0), shown=shown)
    assert sel.shown is shown
    assert sel.towards(40.0, 40.0).shown is shown
    assert sel.with_side(1 - sel.side_index).shown is shown
    assert pick(sk, (140.0, 60.0), target=(40.0, 40.0), shown=shown).shown is shown
    # towards() keeps honouring the mask: a press nearest a hidden spur still turns a shown side
    body = int(np.argmin(np.hypot(*(sk.nodes - (61.27, 60.0)).T)))
    plain = pick(sk, tuple(sk.nodes[body]), target=(94.8, 49.4))
    mask = np.ones(sk.n_edges, dtype=bool)
    mask[plain.side.edge] = False
    start = pick(sk, tuple(sk.nodes[body]), shown=mask)
    assert mask[start.towards(94.8, 49.4).side.edge]
    assert mask[start.with_side(start.side_index).side.edge]


def test_with_side_reaches_the_first_side_too(tee):
    _, sk = tee
    sel = pick(sk, (140.0, 60.0))
    second = sel.with_side(1) if sel.side_index == 0 else sel
    assert second.side_index == 1
    first = second.with_side(0)
    assert first.side_index == 0 and first.side == second.sides[0] and first.side != second.side
