"""Picking with a pruned skeleton (``medialedit.core.deform.pick``), on the T of ``_deform.t_shape`` with the
spoke to the body's top right corner (edge 3, from (100, 20) to the junction (61.3, 60)) hidden: a click on the
hidden spoke moves onto the shown skeleton and keeps its target; the selection keeps the shown edges; presses
from one click share the cuts they make."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from medialedit.core.deform import pick
from medialedit.core.deform.shown import point_is_shown, side_is_shown


@pytest.fixture
def hidden_spoke(tee):
    _, sk = tee
    shown = np.ones(len(sk.edge_nodes), dtype=bool)
    spoke = [e for e, (u, v) in enumerate(np.asarray(sk.edge_nodes)) if {tuple(sk.nodes[u]), tuple(sk.nodes[v])}
             & {(100.0, 20.0)}]
    assert len(spoke) == 1
    shown[spoke[0]] = False
    return sk, shown


def test_a_click_moved_off_a_hidden_spoke_keeps_its_target(hidden_spoke):
    sk, shown = hidden_spoke
    assert not point_is_shown(sk, sk.nearest_point(75.0, 45.0), shown)  # the click is on the hidden spoke
    body = pick(sk, (75.0, 45.0), target=(30.0, 60.0), shown=shown)
    assert np.allclose(body.point.xy, (75.0, 60.0)) and body.snap == 0.0  # moved onto the shown centre line
    assert body.moving.covers(shapely.Point(30.0, 60.0)) and not body.moving.covers(shapely.Point(150.0, 60.0))
    arm = pick(sk, (75.0, 45.0), target=(150.0, 60.0), shown=shown)
    assert arm.point == body.point and arm.side != body.side
    assert arm.moving.covers(shapely.Point(150.0, 60.0))


def test_the_selection_keeps_the_shown_edges(hidden_spoke):
    sk, shown = hidden_spoke
    for click in ((61.27, 60.0), (75.0, 60.0), (150.0, 60.0)):
        sel = pick(sk, click, shown=shown)
        assert sel.shown is not None and np.array_equal(sel.shown, shown)
        assert side_is_shown(sel.side, shown)


def test_presses_from_one_click_share_their_cuts(hidden_spoke):
    """At the junction, a press nearest the hidden spoke tries the shown sides' cuts; those cuts are kept for
    the click, so choosing one of those sides afterwards computes nothing again."""
    sk, shown = hidden_spoke
    sel = pick(sk, (61.27, 60.0), shown=shown)
    assert sel.point.node is not None
    press = sel.towards(90.0, 28.0)  # nearest the hidden spoke
    assert press.cut_cache is sel.cut_cache
    visible = [i for i, s in enumerate(sel.sides) if side_is_shown(s, shown)]
    assert len(visible) == 3
    for i in visible:
        other = sel.with_side(i)
        assert other.cut_cache is sel.cut_cache
        assert other.joint in sel.cut_cache  # made by the press, before this selection asked for it
        assert other.cut is sel.cut_cache[other.joint] or other.cut is None
