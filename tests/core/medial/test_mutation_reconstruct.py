"""The union of circles (medialedit.core.medial.reconstruct), pinned down for the mutation run of
docs/testing.md: consecutive circles where one holds the next (never on a built skeleton, whose radius changes
slower than the arc length, but allowed by ``reconstruct``'s input), against shapely's buffered disks.
"""

from __future__ import annotations

import numpy as np
import shapely

from medialedit.core.medial import Skeleton, reconstruct
from medialedit.core.medial.parabola import CHORD_TOLERANCE


def _chain(samples: list[tuple[float, float, float]]) -> Skeleton:
    """One straight edge through the given samples (x, y, r), one straight piece between two segment sites."""
    pts = np.array(samples, dtype=float)
    P = len(pts)
    return Skeleton(
        figure=shapely.box(-100, -100, 100, 100), nodes=pts[[0, -1], :2], node_radius=pts[[0, -1], 2],
        node_degree=np.array([1, 1]), edge_nodes=np.array([[0, 1]]), edge_offsets=np.array([0, P]), points=pts,
        sites=np.zeros((4, 4)), site_is_point=np.array([False, False, True, True]), piece_edge=np.array([0]),
        piece_sites=np.array([[0, 1]]), piece_offsets=np.array([0, P]), piece_curved=np.array([False]),
    )


def test_a_circle_holding_the_next_one_is_that_circle():
    got = reconstruct(_chain([(0.0, 0.0, 5.0), (1.0, 0.0, 1.0)]))
    disk = shapely.Point(0, 0).buffer(5.0, quad_segs=256)
    assert shapely.hausdorff_distance(got, disk) <= 0.06 and got.difference(disk).area < 1e-5
    # the smaller one first: the same disk
    got = reconstruct(_chain([(1.0, 0.0, 1.0), (0.0, 0.0, 5.0)]))
    assert shapely.hausdorff_distance(got, disk) <= 0.06


def test_nested_and_separate_circles_along_one_edge():
    got = reconstruct(_chain([(0.0, 0.0, 5.0), (1.0, 0.0, 1.0), (20.0, 0.0, 3.0)]))
    # circles at 0 (r 5) and 1 (r 1, inside it), then the hull from the circle at 1 to the one at 20
    expected = shapely.union_all([shapely.Point(0, 0).buffer(5.0, quad_segs=256),
                                  shapely.LineString([(1, 0), (20, 0)]).buffer(1.0, quad_segs=256),
                                  shapely.Point(20, 0).buffer(3.0, quad_segs=256)])
    hull = shapely.convex_hull(shapely.union_all([shapely.Point(1, 0).buffer(1.0, quad_segs=256),
                                                  shapely.Point(20, 0).buffer(3.0, quad_segs=256)]))
    expected = shapely.union(expected, hull)
    assert shapely.hausdorff_distance(got, expected) <= 0.06 + CHORD_TOLERANCE
    assert abs(got.area - expected.area) < 0.01 * expected.area
