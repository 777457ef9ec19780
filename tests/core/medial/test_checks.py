"""The skeleton's invariants (medialedit.core.medial.checks): a correct skeleton passes, and every kind of
tampering with its arrays or its figure is caught with a one-line SkeletonError naming what broke."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import shapely

from medialedit.core.errors import SkeletonError
from medialedit.core.medial import build_skeleton, check_skeleton
from medialedit.core.medial.checks import RADIUS_RTOL


def _h_shape() -> shapely.Polygon:
    return shapely.box(0, 0, 10, 60).union(shapely.box(40, 0, 50, 60)).union(shapely.box(10, 25, 40, 35))


@pytest.fixture(scope="module")
def h():
    sk = build_skeleton(_h_shape())
    check_skeleton(sk)
    return sk


def _refused(sk, words: str) -> None:
    with pytest.raises(SkeletonError, match=words) as info:
        check_skeleton(sk)
    assert str(info.value).startswith("skeleton check failed: ") and "\n" not in str(info.value)


def test_check_catches_tampering():
    import dataclasses

    sk = build_skeleton(_h_shape())
    sk.check()
    pts = sk.points.copy()
    pts[len(pts) // 2, 2] *= 1.001  # one radius off by 0.1 %
    with pytest.raises(SkeletonError, match="radius"):
        dataclasses.replace(sk, points=pts).check()
    pts = sk.points.copy()
    pts[len(pts) // 2, 0] += 0.5  # one sample moved off the medial axis
    with pytest.raises(SkeletonError):
        dataclasses.replace(sk, points=pts).check()
    swapped = sk.piece_sites[:, ::-1].copy()
    with pytest.raises(SkeletonError, match="left, right"):
        dataclasses.replace(sk, piece_sites=swapped).check()
    deg = sk.node_degree.copy()
    deg[0] += 1
    with pytest.raises(SkeletonError, match="degree"):
        dataclasses.replace(sk, node_degree=deg).check()


@pytest.mark.parametrize(
    "fig",
    [
        shapely.box(0, 0, 10, 4),
        shapely.Polygon([(0, 0), (20, 0), (20, 8), (9, 8), (9, 20), (0, 20)]).difference(shapely.box(3, 3, 6, 6)),
        shapely.MultiPolygon([shapely.box(0, 0, 10, 10), shapely.box(20, 0, 30, 10)]),
        shapely.Polygon([(0.5, 0.25), (30.1, 0), (20, 20.7)]),
    ],
)
def test_correct_skeletons_pass(fig):
    check_skeleton(build_skeleton(fig))  # raises on any failure


def test_array_shapes_and_offsets_are_checked(h):
    _refused(dataclasses.replace(h, edge_offsets=np.append(h.edge_offsets, h.edge_offsets[-1])), "wrong lengths")
    _refused(dataclasses.replace(h, piece_offsets=h.piece_offsets[:-1]), "wrong lengths")
    off = h.edge_offsets.copy()
    off[0] = 1
    _refused(dataclasses.replace(h, edge_offsets=off), "edge offsets")
    off = h.edge_offsets.copy()
    off[-1] -= 1
    _refused(dataclasses.replace(h, edge_offsets=off), "edge offsets")
    off = h.edge_offsets.copy()
    off[1] = off[0] + 1  # an edge of one sample
    _refused(dataclasses.replace(h, edge_offsets=off), "edge offsets")
    po = h.piece_offsets.copy()
    po[2] = po[1]
    _refused(dataclasses.replace(h, piece_offsets=po), "edge order")
    pe = h.piece_edge.copy()
    pe[[0, -1]] = pe[[-1, 0]]
    _refused(dataclasses.replace(h, piece_edge=pe), "edge order")


def test_non_finite_and_negative_radii_are_caught(h):
    for value, column in ((np.nan, 0), (np.inf, 1), (-1e-3, 2)):
        pts = h.points.copy()
        pts[3, column] = value
        _refused(dataclasses.replace(h, points=pts), "not finite or has a negative radius")


def test_edges_run_from_u_to_v(h):
    en = h.edge_nodes.copy()
    k = int(np.flatnonzero(en[:, 0] != en[:, 1])[0])
    en[k] = en[k, ::-1]
    _refused(dataclasses.replace(h, edge_nodes=en), "from its node u to its node v")
    nr = h.node_radius.copy()
    nr[int(h.edge_nodes[0, 0])] += 1e-9  # the node's radius differs from its edge's first sample
    _refused(dataclasses.replace(h, node_radius=nr), "from its node u to its node v")
    nodes = h.nodes.copy()
    nodes[int(h.edge_nodes[0, 1])] += (0.0, 1e-9)
    _refused(dataclasses.replace(h, nodes=nodes), "from its node u to its node v")


def test_radius_tolerance_is_relative(h):
    big = int(np.argmax(h.points[:, 2]))
    edge_ends = set(h.edge_offsets[:-1].tolist()) | set((h.edge_offsets[1:] - 1).tolist())
    inner = [i for i in np.argsort(-h.points[:, 2]).tolist() if i not in edge_ends]
    i = inner[0]
    r = h.points[i, 2]
    assert r > 1.0 and big is not None
    pts = h.points.copy()
    pts[i, 2] = r * (1 + 0.5 * RADIUS_RTOL)  # within the tolerance
    check_skeleton(dataclasses.replace(h, points=pts))
    pts[i, 2] = r * (1 + 2 * RADIUS_RTOL)
    _refused(dataclasses.replace(h, points=pts), "radius")


def test_a_sample_outside_the_figure_is_caught(h):
    moved = shapely.affinity.translate(h.figure, 0.0, 0.5)
    _refused(dataclasses.replace(h, figure=moved), "outside the figure")


def test_cycles_must_match_the_holes(h):
    # a hole the skeleton does not go round, away from every sample
    xy = h.points[:, :2]
    holed = h.figure.difference(shapely.box(41.0, 1.0, 42.0, 2.0))
    assert not shapely.intersects_xy(shapely.box(41.0, 1.0, 42.0, 2.0), xy[:, 0], xy[:, 1]).any()
    _refused(dataclasses.replace(h, figure=holed), "1 independent cycles|0 independent cycles but its part has 1")


def test_components_must_match_the_parts(h):
    two = shapely.MultiPolygon([h.figure, shapely.box(100, 0, 110, 10)])
    _refused(dataclasses.replace(h, figure=two), "1 skeleton components for 2 parts")


def test_a_branch_node_touching_too_few_sites_is_caught(h):
    node = int(np.flatnonzero(h.node_degree >= 3)[0])
    ps = h.piece_sites.copy()
    # every piece at the node now names the same two sites
    at = [p for p in range(len(h.piece_edge)) if node in h.edge_nodes[h.piece_edge[p]]]
    s0, s1 = ps[at[0]]
    ps[at] = (s0, s1)
    with pytest.raises(SkeletonError):
        check_skeleton(dataclasses.replace(h, piece_sites=ps))
