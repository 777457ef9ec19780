"""The side geometry of a joint (``medialedit.core.deform.fragment``): the one-line refusal of a side of zero
length, word for word, the strict threshold of a sample "clearly away", and the distance from a target to a
fragment against shapely's. For the first two the skeleton is a hand-made stand-in with the few attributes the
function reads (one edge whose samples and far node sit at or near the joint), as in ``test_joint_edges.py``."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
import shapely

from medialedit.core.deform.fragment import fragment_distance, fragment_segments, tangent_direction
from medialedit.core.errors import DeformationError
from medialedit.core.medial import Side, SkeletonPoint


@pytest.mark.parametrize("forward", [True, False])
def test_a_side_of_zero_length_is_refused_with_its_message(forward):
    pts = np.array([(5.0, 5.0, 1.0), (5.0, 5.0, 1.0)])
    sk = SimpleNamespace(edge_points=lambda e: pts, edge_nodes=np.array([[0, 1]]), nodes=np.array([[5.0, 5.0]] * 2))
    here = 0 if forward else 1
    point = SkeletonPoint(5.0, 5.0, 1.0, here, None, None, 0.0, np.zeros((2, 2)), (0, 1))
    side = Side(0, 1 - here, (0, 1), np.zeros((2, 2)), forward)
    with pytest.raises(DeformationError, match="^the chosen side of the joint has zero length: nothing to turn$"):
        tangent_direction(sk, point, side)


def test_a_sample_exactly_at_the_threshold_is_not_clearly_away():
    """The threshold is strict: a sample exactly 1e-6 px from a joint of radius under 1 does not give the direction
    (the chord to the far node, straight down, does)."""
    pts = np.array([(0.0, 0.0, 0.5), (1e-6, 0.0, 0.5)])
    assert float(np.hypot(*pts[1, :2])) == 1e-6
    nodes = np.array([[0.0, 0.0], [0.0, 4.0]])
    sk = SimpleNamespace(edge_points=lambda e: pts, edge_nodes=np.array([[0, 1]]), nodes=nodes)
    point = SkeletonPoint(0.0, 0.0, 0.5, 0, None, None, 0.0, np.zeros((2, 2)), (0, 1))
    side = Side(0, 1, (0, 1), np.zeros((2, 2)), True)
    assert tangent_direction(sk, point, side) == pytest.approx([0.0, 1.0], abs=1e-12)


@pytest.mark.parametrize("target", [(72.0, 52.0), (90.0, 26.0), (66.0, 58.0), (150.0, 40.0), (30.0, 90.0)])
def test_the_distance_to_a_fragment_is_shapelys_distance_to_its_chords(tee, target):
    """On the T of ``_deform.t_shape``, joints on the curved edge to the body's top right corner, on the arm and
    at the junction: the distance from a target to each side's fragment is shapely's distance to the chords of
    ``fragment_segments`` (the polyline a press is measured against)."""
    _, sk = tee
    points = [sk.nearest_point(67.45, 52.75), sk.nearest_point(150.0, 60.0), sk.nearest_point(61.27, 60.0)]
    for point in points:
        for side in sk.sides(point):
            a, b, _ = fragment_segments(sk, point, side)
            want = shapely.MultiLineString([[tuple(u), tuple(v)] for u, v in zip(a, b, strict=True)]).distance(
                shapely.Point(target)
            )
            got = fragment_distance(sk, point, side, np.asarray(target, dtype=float))
            assert math.isclose(got, want, rel_tol=1e-9, abs_tol=1e-9), (point.xy, side.edge, got, want)
