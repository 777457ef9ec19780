"""Fragments and sides at the edges of their rules (medialedit.core.deform.joint): joints a hair before or after
a sample of a curved edge, the chords of single edges, ties between sides, and refusals of bad coordinates.

Written for the mutation run of docs/testing.md. Oracles: the skeleton's own samples walked by hand (which
chord holds the joint), brute-force concatenation of the edges' chords, and the L-shape's mirror symmetry.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from medialedit.core.deform import choose_side, snap_joint
from medialedit.core.deform.fragment import _edge_part, _edge_segments
from medialedit.core.errors import DeformationError, SkeletonError
from medialedit.core.medial import SkeletonPoint, build_skeleton
from medialedit.core.shape import figure_from_points

# an L: the inner corner (40, 60) bends the skeleton along parabolic arcs sampled at several points
L_SHAPE = [(0, 0), (40, 0), (40, 60), (100, 60), (100, 100), (0, 100)]


@pytest.fixture(scope="module")
def ell():
    return build_skeleton(figure_from_points(L_SHAPE))


def _curved_edges(sk):
    return [e for e in range(sk.n_edges) if len(sk.edge_points(e)) >= 4]


@pytest.mark.parametrize("offset", [-1e-3, 1e-3, -0.05, 0.05])
def test_a_joint_beside_a_sample_walks_from_the_samples_ahead_of_it(ell, offset):
    sk = ell
    edges = _curved_edges(sk)
    assert edges
    for e in edges:
        pts = np.asarray(sk.edge_points(e), dtype=float)
        for i in range(1, len(pts) - 1):
            # a point on the chord next to sample i: before it (offset < 0) or after it (offset > 0)
            j = i - 1 if offset < 0 else i + 1
            chord = pts[j, :2] - pts[i, :2]
            xy = pts[i, :2] + abs(offset) * chord / np.hypot(*chord)
            p = SkeletonPoint(float(xy[0]), float(xy[1]), float(pts[i, 2]), None, e, None, 0.0, np.zeros((2, 2)), ())
            u, v = (int(n) for n in sk.edge_nodes[e])
            for side in sk.sides(sk.node_point(u)) + sk.sides(sk.node_point(v)):
                if int(side.edge) != e:
                    continue
                part = _edge_part(sk, p, side)
                # the samples strictly ahead of the point, in walking order
                if side.forward:
                    ahead = pts[i:] if offset < 0 else pts[i + 1 :]
                else:
                    ahead = pts[: i + 1][::-1] if offset > 0 else pts[:i][::-1]
                assert part[0] == pytest.approx([xy[0], xy[1], pts[i, 2]])
                assert np.array_equal(part[1:], ahead), (e, i, offset, side.forward)


def test_the_chords_of_edges_are_their_consecutive_samples(ell):
    sk = ell
    for edges in ([0], [sk.n_edges - 1], _curved_edges(sk)[:1], list(range(sk.n_edges)), [2, 0]):
        a, b = _edge_segments(sk, np.asarray(edges))
        expected_a = np.vstack([sk.edge_points(e)[:-1, :2] for e in edges])
        expected_b = np.vstack([sk.edge_points(e)[1:, :2] for e in edges])
        assert np.array_equal(a, expected_a) and np.array_equal(b, expected_b)
    a, b = _edge_segments(sk, np.asarray([], dtype=int))
    assert a.shape == (0, 2) and b.shape == (0, 2)


def test_a_target_as_near_to_two_sides_takes_the_one_listed_first(tee):
    _, sk = tee
    # the arm's end node (170, 60): its two corner branches to (180, 50) and (180, 70) are mirror images, and
    # (180, 60) lies 7.07 px from both
    p = snap_joint(sk, 170.0, 60.0)
    corners = [s for s in sk.sides(p) if sk.nodes[int(s.towards)][0] == 180.0]
    assert len(corners) == 2
    assert choose_side(sk, p, 180.0, 60.0) == corners[0]
    assert choose_side(sk, p, 180.0, 59.0) == next(s for s in corners if sk.nodes[int(s.towards)][1] == 50.0)
    assert choose_side(sk, p, 180.0, 61.0) == next(s for s in corners if sk.nodes[int(s.towards)][1] == 70.0)


@pytest.mark.parametrize(("tx", "ty"), [(175.0, math.nan), (math.inf, 60.0), (175.0, -math.inf)])
def test_choose_side_refuses_each_bad_coordinate(tee, tx, ty):
    _, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    with pytest.raises(DeformationError, match=r"^the side coordinates must be finite numbers, got "):
        choose_side(sk, p, tx, ty)


@pytest.mark.parametrize(("x", "y"), [(math.nan, 60.0), (140.0, math.nan), (140.0, math.inf)])
def test_snap_refuses_each_bad_coordinate(tee, x, y):
    _, sk = tee
    with pytest.raises(DeformationError, match=r"^the joint coordinates must be finite numbers, got (nan|inf)$"):
        snap_joint(sk, x, y)


def test_choose_side_at_a_point_that_nothing_leaves_is_refused_in_one_line():
    point = SkeletonPoint(5.0, 5.0, 2.0, 0, None, None, 0.0, np.zeros((2, 2)), ())
    sk = SimpleNamespace(sides=lambda p: [])
    with pytest.raises(SkeletonError, match=r"^nothing leaves the skeleton point \(5\.0, 5\.0\): no side to turn$"):
        choose_side(sk, point, 1.0, 1.0)
