"""Picking at the edges of the policy (medialedit.core.deform.pick): a click that names a degenerate node, whose
joint the core moves to another point, and the derived selections of such a click.

Written for the mutation run of docs/testing.md. Oracles: the tee's analytic corner squares (shapely boxes),
:func:`resolve_joint` for the selection's invariant, and the skeleton's own walk sizes.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from shapely.geometry import box

from medialedit.core.deform import pick, resolve_joint, snap_joint
from medialedit.core.deform.pick import DEFAULT_SNAP
from medialedit.core.deform.shown import point_is_shown
from medialedit.core.errors import DeformationError
from medialedit.core.medial import SkeletonPoint

# clicks 1-3 px from the tee's corners (20, 20) and (20, 100): they snap to a zero-radius corner node
CORNER_CLICKS = [((22.0, 21.0), (20.0, 20.0)), ((23.0, 22.0), (20.0, 20.0)), ((22.0, 98.0), (20.0, 100.0))]


@pytest.mark.parametrize(("click", "corner"), CORNER_CLICKS)
def test_a_click_at_a_corner_offers_the_corner_part_of_the_point_that_replaces_it(tee, click, corner):
    _, sk = tee
    first = snap_joint(sk, *click)
    assert first.node is not None and first.r == 0.0 and (first.x, first.y) == corner
    sel = pick(sk, click)
    # the corner gives way to a point inside its diagonal edge: the inscribed square's corner at distance r
    p = sel.point
    assert p.node is None and p.r >= 0.5
    assert abs(p.x - corner[0]) == pytest.approx(p.r, abs=1e-9)
    assert abs(p.y - corner[1]) == pytest.approx(p.r, abs=1e-9)
    # that point has two sides; the one offered leads to the corner, the smaller fragment by the walk's size
    assert len(sel.sides) == 2
    sizes = [len(sk.walk(p, s).edges) for s in sel.sides]
    assert sizes[sel.side_index] == min(sizes) < max(sizes)
    assert sk.nodes[int(sel.side.towards)] == pytest.approx(corner)
    assert sel.target == pytest.approx(corner)
    # what moves is the r x r square in the corner
    x0, x1 = sorted((corner[0], p.x))
    y0, y1 = sorted((corner[1], p.y))
    assert sel.moving.symmetric_difference(box(x0, y0, x1, y1)).area < 1e-9
    # and it is what a rotation at the click towards the selection's target turns
    joint = resolve_joint(sk, *sel.click, *sel.target, snap=sel.snap)
    assert joint.point == sel.point and joint.side == sel.side


def test_the_other_side_of_a_corner_pick_turns_the_rest_of_the_figure(tee):
    figure, sk = tee
    sel = pick(sk, (22.0, 21.0))
    other = sel.with_side(1 - sel.side_index)
    assert other.point == sel.point and other.side != sel.side
    assert other.moving.area == pytest.approx(figure.area - sel.moving.area, abs=1e-6)
    assert other.with_side(sel.side_index).side == sel.side


# ------------------------------------------------------------------ a click on a hidden branch of the skeleton


def _axis_only(sk):
    """Only the tee's axis shown: the short edge at the body's centre and the arm's axis (both along y = 60)."""
    shown = np.zeros(sk.n_edges, dtype=bool)
    for e in range(sk.n_edges):
        pts = sk.edge_points(e)
        shown[e] = bool(np.all(pts[:, 1] == 60.0))
    assert shown.sum() == 2
    return shown


def _brute_nearest_shown_node(sk, shown, click):
    """The end node of a shown edge nearest to ``click`` (on the tee every hidden branch meets the axis at one)."""
    ends = np.unique(np.asarray(sk.edge_nodes)[shown])
    d = [np.hypot(*(np.asarray(sk.nodes[k]) - click)) for k in ends]
    return int(ends[int(np.argmin(d))])


@pytest.mark.parametrize("click", [(176.0, 54.0), (176.0, 66.0), (40.0, 40.0), (30.0, 90.0), (45.0, 75.0)])
@pytest.mark.parametrize("target", [None, (175.0, 60.0)])
def test_a_click_on_a_hidden_branch_moves_onto_the_nearest_shown_node(tee, click, target):
    _, sk = tee
    shown = _axis_only(sk)
    plain = pick(sk, click)
    assert not point_is_shown(sk, plain.point, shown)
    sel = pick(sk, click, shown=shown, target=target)
    node = _brute_nearest_shown_node(sk, shown, np.asarray(click))
    assert sel.point.node == node and point_is_shown(sk, sel.point, shown)
    # the click becomes the point's own coordinates, named with a snap radius of 0
    assert sel.click == (float(sk.nodes[node][0]), float(sk.nodes[node][1]))
    assert sel.snap == 0.0 and sel.shown is shown
    joint = resolve_joint(sk, *sel.click, *sel.target, snap=sel.snap)
    assert joint.point == sel.point and joint.side == sel.side
    if target is None:
        # the first side offered is a shown one
        assert shown[int(sel.side.edge)]


@pytest.mark.parametrize("click", [(22.0, 24.0), (24.0, 96.0)])
def test_a_hidden_click_too_far_from_the_shown_skeleton_stays_where_it_is(tee, click):
    _, sk = tee
    shown = _axis_only(sk)
    sel = pick(sk, click, shown=shown)
    plain = pick(sk, click)
    # 50 px from the body's centre, whose radius is 40: beyond the radius plus the 4 px snap
    assert np.hypot(click[0] - 60.0, click[1] - 60.0) > 40.0 + DEFAULT_SNAP
    assert sel.point == plain.point and not point_is_shown(sk, sel.point, shown)
    assert sel.click == click and sel.snap == DEFAULT_SNAP


def test_nothing_shown_or_a_mask_of_another_length_keeps_the_plain_pick(tee):
    _, sk = tee
    plain = pick(sk, (40.0, 40.0))
    nothing = pick(sk, (40.0, 40.0), shown=np.zeros(sk.n_edges, dtype=bool))
    assert nothing.point == plain.point and nothing.click == (40.0, 40.0) and nothing.snap == DEFAULT_SNAP
    wrong = pick(sk, (40.0, 40.0), shown=np.zeros(sk.n_edges + 1, dtype=bool))
    assert wrong.shown is None and wrong.point == plain.point


def test_a_selections_own_click_and_snap_are_kept_on_a_hidden_point(tee):
    _, sk = tee
    shown = _axis_only(sk)
    plain = pick(sk, (40.0, 40.0))
    # with an explicit snap the click names the joint as it is: it is not moved onto the shown skeleton
    kept = pick(sk, (40.0, 40.0), shown=shown, snap=DEFAULT_SNAP)
    assert kept.point == plain.point and kept.snap == DEFAULT_SNAP and kept.click == (40.0, 40.0)


def test_point_is_shown_for_nodes_and_edge_points(tee):
    _, sk = tee
    shown = _axis_only(sk)
    assert point_is_shown(sk, pick(sk, (140.0, 60.0)).point, shown)  # inside the arm's axis
    assert point_is_shown(sk, pick(sk, (140.0, 60.0)).point, None)
    centre = sk.node_point(int(np.flatnonzero(np.all(np.asarray(sk.nodes) == (60.0, 60.0), axis=1))[0]))
    assert point_is_shown(sk, centre, shown)  # a node of a shown edge
    assert not point_is_shown(sk, centre, np.zeros(sk.n_edges, dtype=bool))
    corner = sk.node_point(int(np.flatnonzero(np.all(np.asarray(sk.nodes) == (20.0, 20.0), axis=1))[0]))
    assert not point_is_shown(sk, corner, shown) and point_is_shown(sk, corner, ~shown)


# ------------------------------------------------------------------ what derived selections keep and share


def test_selections_of_one_click_share_their_cuts_and_other_clicks_do_not(tee):
    _, sk = tee
    sel = pick(sk, (140.0, 60.0))
    assert sel.cut is not None
    # every way to derive a selection from the same click shares the cuts made so far
    derived = [sel.towards(40.0, 40.0), sel.with_side(1 - sel.side_index), pick(sk, (140.0, 60.0), previous=sel),
               pick(sk, (140.0, 60.0), target=(175.0, 60.0), previous=sel)]
    for other in derived:
        assert other.cut_cache is sel.cut_cache
    assert derived[-1].cut is sel.cut  # the same joint and side: the cut is not made again
    # a selection at another click, or on another skeleton, starts its own
    assert pick(sk, (141.0, 60.0), previous=sel).cut_cache is not sel.cut_cache
    assert pick(sk, (141.0, 60.0), target=(175.0, 60.0), previous=sel).cut_cache is not sel.cut_cache
    corner = pick(sk, (22.0, 21.0))
    again = pick(sk, (22.0, 21.0), previous=corner)
    assert again.cut_cache is corner.cut_cache and again.side == corner.side


def test_a_moved_click_keeps_its_zero_snap_through_presses_and_side_changes(tee):
    _, sk = tee
    shown = _axis_only(sk)
    sel = pick(sk, (176.0, 54.0), shown=shown)
    assert sel.snap == 0.0
    for other in (sel.towards(40.0, 40.0), sel.towards(175.0, 60.0), sel.with_side(1 - sel.side_index)):
        assert other.snap == 0.0 and other.click == sel.click and other.point == sel.point
        assert other.cut_cache is sel.cut_cache


def test_the_first_shown_side_fallback_keeps_the_mask_and_the_cuts(tee):
    _, sk = tee
    tip = int(np.argmin(np.hypot(*(sk.nodes - (170.0, 60.0)).T)))
    click = tuple(sk.nodes[tip])
    plain = pick(sk, click, target=(179.0, 51.0))
    shown = np.ones(sk.n_edges, dtype=bool)
    shown[[s.edge for s in plain.sides if sk.nodes[s.towards][0] == 180.0]] = False
    start = pick(sk, click, shown=shown)
    sel = start.towards(179.0, 51.0)
    assert shown[sel.side.edge] and sel.shown is shown and sel.cut_cache is start.cut_cache


def _isolated_node_skeleton():
    """A stand-in skeleton of one isolated node: a click snaps to it, and nothing leaves it."""
    point = SkeletonPoint(5.0, 5.0, 2.0, 0, None, None, 0.0, np.zeros((2, 2)), ())
    return SimpleNamespace(
        nearest_point=lambda x, y, snap=4.0: point, sides=lambda p: [], edge_nodes=np.zeros((0, 2), dtype=int),
        nodes=np.array([[5.0, 5.0]]),
    )


def test_a_click_on_a_node_that_nothing_leaves_is_refused_in_one_line():
    with pytest.raises(DeformationError, match=r"^nothing to turn at this point of the skeleton$"):
        pick(_isolated_node_skeleton(), (5.0, 5.0))
