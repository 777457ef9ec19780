"""The cursor over the figure (``medialedit.core.deform.hover``): what one call tells the editor, on a bar whose
skeleton and inscribed radii are known by hand (rows 100-140, columns 20-420: the centre line y = 120, radius
20 along it)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import shapely

from medialedit.core.deform import Hovered, hover, pick
from medialedit.core.deform.shown import point_is_shown
from medialedit.core.errors import DeformationError
from medialedit.core.medial import build_skeleton
from medialedit.core.shape import figure_from_points

BAR = [(20, 100), (420, 100), (420, 140), (20, 140)]


@pytest.fixture(scope="module")
def bar():
    figure = figure_from_points(BAR)
    return figure, build_skeleton(figure)


def test_on_the_centre_line_without_a_selection(bar):
    figure, sk = bar
    got = hover(sk, figure, (200, 120), tolerance=3.0)
    assert isinstance(got, Hovered)
    assert got.point == (200.0, 120.0) and type(got.point[0]) is float
    assert got.near and got.inside and got.press is None
    assert got.radius == pytest.approx(20.0, abs=1e-9)
    assert got.joint is not None and got.joint.point == pick(sk, (200, 120)).point
    assert math.isclose(got.joint.radius, 20.0) and got.joint.bendable


def test_the_tolerance_is_inclusive(bar):
    figure, sk = bar
    assert sk.nearest_point(200.0, 123.0).distance == 3.0
    assert hover(sk, figure, (200, 123), tolerance=3.0).near
    assert not hover(sk, figure, (200, 123), tolerance=2.999).near


def test_inside_but_far_from_the_skeleton_still_picks(bar):
    figure, sk = bar
    got = hover(sk, figure, (200, 102), tolerance=3.0)
    assert not got.near and got.inside
    assert got.joint is not None and got.joint.point == pick(sk, (200, 102)).point
    assert got.radius == pytest.approx(20.0, abs=1e-9)


def test_outside_the_figure(bar):
    figure, sk = bar
    far = hover(sk, figure, (200, 300), tolerance=3.0)
    assert (far.near, far.inside, far.joint, far.press, far.radius) == (False, False, None, None, None)
    # near the skeleton by a wide tolerance, but outside: no radius; the click is beyond the radius + 4 px snap,
    # so a click there picks nothing
    wide = hover(sk, figure, (200, 145), tolerance=30.0)
    assert wide.near and not wide.inside and wide.radius is None and wide.joint is None
    close = hover(sk, figure, (200, 142), tolerance=30.0)  # within the snap: a click there picks
    assert close.near and not close.inside and close.radius is None
    assert close.joint is not None and close.joint.point == pick(sk, (200, 142)).point


def test_with_a_selection_the_press_turns_the_side_that_holds_it(bar):
    figure, sk = bar
    sel = pick(sk, (120, 120))
    right = hover(sk, figure, (300, 120), tolerance=3.0, selection=sel)
    assert right.press is not None and right.press.point == sel.point
    assert right.press.cut is not None and right.press.moving.covers(shapely.Point(300, 120))
    assert not right.press.moving.covers(shapely.Point(60, 120))
    assert right.joint is not None and right.joint.point == pick(sk, (300, 120)).point  # near: a new joint
    left = hover(sk, figure, (60, 105), tolerance=3.0, selection=sel)
    assert left.press is not None and left.press.moving.covers(shapely.Point(60, 105))
    assert left.joint is None  # not near the skeleton: only the press
    assert left.inside and left.radius == pytest.approx(20.0, abs=1e-9)
    assert right.press.side != left.press.side


def test_shown_edges_are_passed_to_the_pick(bar):
    """With only the centre line shown, a cursor at a corner spoke picks on the centre line."""
    figure, sk = bar
    xy = np.asarray(sk.nodes)[np.asarray(sk.edge_nodes)]
    shown = np.all(np.abs(xy[:, :, 1] - 120.0) < 1e-9, axis=1)
    assert shown.sum() == 1
    spoke = (410.0, 110.0)
    assert not point_is_shown(sk, hover(sk, figure, spoke, tolerance=3.0).joint.point, shown)
    got = hover(sk, figure, spoke, tolerance=3.0, shown=shown)
    assert got.joint is not None and point_is_shown(sk, got.joint.point, shown)
    assert np.allclose(got.joint.point.xy, (400.0, 120.0))  # the end of the centre line, nearest the cursor
    with_sel = hover(sk, figure, spoke, tolerance=3.0, selection=pick(sk, (120, 120)), shown=shown)
    assert with_sel.joint is not None and np.allclose(with_sel.joint.point.xy, (400.0, 120.0))


@pytest.mark.parametrize("point", [(math.nan, 120.0), (200.0, math.inf)])
def test_a_cursor_that_is_not_a_number_is_refused(bar, point):
    figure, sk = bar
    with pytest.raises(DeformationError, match=re.escape("the cursor coordinates must be finite numbers")):
        hover(sk, figure, point, tolerance=3.0)
