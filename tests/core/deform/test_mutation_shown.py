"""The skeleton the user sees (``medialedit.core.deform.shown``): the shown point nearest a click, against
shapely's nearest point on the shown edges' polylines, on the T of ``_deform.t_shape`` with only its arm shown
(the centre line from the junction to x = 170 and the two spokes to the arm's corners)."""

from __future__ import annotations

import numpy as np
import pytest
from shapely.geometry import LineString, MultiLineString, Point
from shapely.ops import nearest_points

from medialedit.core.deform.shown import nearest_shown, point_is_shown


def arm_edges(sk) -> np.ndarray:
    """The edges with a node at x >= 170 (the arm's centre line and its two spokes)."""
    xy = np.asarray(sk.nodes)[np.asarray(sk.edge_nodes)]
    return np.any(xy[:, :, 0] >= 170.0, axis=1)


def shown_lines(sk, shown) -> MultiLineString:
    return MultiLineString([LineString(np.asarray(sk.edge_points(e))[:, :2]) for e in np.flatnonzero(shown)])


@pytest.mark.parametrize("click", [(176.0, 67.0), (176.0, 53.0), (150.0, 52.0), (120.0, 66.0), (40.0, 60.0)])
def test_the_nearest_shown_point_is_shapelys(tee, click):
    _, sk = tee
    shown = arm_edges(sk)
    assert shown.sum() == 3
    got = nearest_shown(sk, click, shown, 4.0)
    assert got is not None and point_is_shown(sk, got, shown)
    _, want = nearest_points(Point(click), shown_lines(sk, shown))
    assert Point(got.xy).distance(want) < 1e-6, (got.xy, want)


def test_nothing_shown_near_enough_is_none(tee):
    _, sk = tee
    spokes = arm_edges(sk)
    spokes[int(np.argmax([len(sk.edge_points(e)) if spokes[e] else 0 for e in range(len(spokes))]))] = False
    assert spokes.sum() == 2  # the two spokes to the arm's corners only (radius under 10 there)
    assert nearest_shown(sk, (40.0, 60.0), spokes, 4.0) is None
    got = nearest_shown(sk, (171.0, 60.0), spokes, 4.0)
    _, want = nearest_points(Point(171.0, 60.0), shown_lines(sk, spokes))
    assert got is not None and Point(got.xy).distance(want) < 1e-6 and point_is_shown(sk, got, spokes)
    assert nearest_shown(sk, (40.0, 60.0), np.zeros(len(spokes), dtype=bool), 4.0) is None
