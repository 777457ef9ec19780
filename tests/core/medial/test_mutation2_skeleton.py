"""The skeleton's node queries (``medial.skeleton``), second round of the mutation run of docs/testing.md: a node's
point and the (left, right) sites of the sides leaving it.

Oracle: geometry. Travelling from a node along a side, its left site's foot lies to the left of the direction of
travel (in (x, y) numbers) and its right site's foot to the right; both feet are the nearest points of the
sites, computed here with shapely.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from medialedit.core.medial import build_skeleton


def _figures():
    return [
        shapely.box(0, 0, 10, 60).union(shapely.box(40, 0, 50, 60)).union(shapely.box(10, 25, 40, 35)),
        shapely.Polygon([(0, 0), (30, 0), (30, 20), (0, 20)], [[(10, 5), (20, 5), (15, 15)]]),
    ]


@pytest.mark.parametrize("fig", _figures(), ids=["H", "holed"])
def test_sides_at_a_node_have_their_left_site_on_the_left(fig):
    sk = build_skeleton(fig)
    checked = 0
    for k in range(sk.n_nodes):
        point = sk.node_point(k)
        assert point.distance == 0.0 and point.node == k
        if sk.node_radius[k] < 1e-6:
            continue  # a corner: both feet are the node itself
        for side in sk.sides(point):
            pts = sk.edge_points(side.edge)[:, :2]
            ahead = pts[1] - pts[0] if side.forward else pts[-2] - pts[-1]
            assert len(side.sites) == 2 and side.tangents.shape == (2, 2)
            for m, (site, sign) in enumerate(zip(side.sites, (1.0, -1.0), strict=True)):
                s = sk.sites[site]
                line = shapely.LineString([s[0:2], s[2:4]]) if not sk.site_is_point[site] else shapely.Point(s[0:2])
                foot = shapely.get_coordinates(shapely.shortest_line(shapely.Point(point.xy), line))[1]
                assert np.allclose(side.tangents[m], foot, atol=1e-9)
                cross = ahead[0] * (foot[1] - point.y) - ahead[1] * (foot[0] - point.x)
                assert sign * cross > 0, (k, side.edge, side.forward, site)
            checked += 1
    assert checked >= 4
