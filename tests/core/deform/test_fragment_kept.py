"""``fragment_distance`` from what a skeleton keeps per target: exactly the distance to the fragment's chords.

The per-edge distances (forwards and end to start), their per-node minima and the forest's ranges must give, bit
for bit, ``min(point_segment_distance(target, a, b))`` over the chords (a, b) of
:func:`~medialedit.core.deform.fragment.fragment_segments`: for every side of every node and of points inside
edges, on random figures with holes, for targets asked once and again (the kept values), in any order.
"""

from __future__ import annotations

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from medialedit.core.deform.fragment import fragment_distance, fragment_segments
from medialedit.core.medial import build_skeleton
from medialedit.core.raster import trace_boundary
from medialedit.core.shape import point_segment_distance
from tests.core._skeletons import probe_points, random_skeleton


def _want(sk, point, side, target) -> float:
    a, b, _ = fragment_segments(sk, point, side)
    return float(point_segment_distance(target, a, b).min()) if len(a) else np.inf


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(8, 28), st.integers(8, 28))
def test_the_kept_distances_are_the_distance_to_the_fragments_chords(seed, h, w):
    rng = np.random.default_rng(seed)
    sk = random_skeleton(rng, h, w, 0.7)
    points = probe_points(sk)
    jobs = [(p, s) for p in points for s in sk.sides(p)]
    assume(jobs)
    targets = [rng.uniform(-3, max(h, w) + 3, 2) for _ in range(3)] + [sk.points[0, :2].copy()]
    for _ in range(2):  # the second round reads what the first kept
        for k in rng.permutation(len(jobs)).tolist():
            point, side = jobs[k]
            for target in targets:
                assert fragment_distance(sk, point, side, target) == _want(sk, point, side, target), (point, side)
    assert any(not s.forward for _, s in jobs if _.node is not None)  # both ways along an edge were asked


def test_a_fresh_skeleton_and_a_used_one_agree():
    rng = np.random.default_rng(4)
    mask = rng.random((24, 24)) < 0.75
    sk = build_skeleton(trace_boundary(mask).figure)
    target = np.array([3.5, 20.25])
    used = build_skeleton(sk.figure)
    for k in range(used.n_nodes):
        for side in used.sides(used.node_point(k)):
            fragment_distance(used, used.node_point(k), side, np.array([1.0, 1.0]))
    for k in range(sk.n_nodes):
        for side in sk.sides(sk.node_point(k)):
            got = fragment_distance(sk, sk.node_point(k), side, target)
            assert got == fragment_distance(used, used.node_point(k), side, target) == _want(sk, sk.node_point(k),
                                                                                            side, target)
