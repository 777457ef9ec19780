"""project_point (scalar feet of one point on a few segments) against project_on_segments, bit for bit: random
points and segments (zero-length ones, points at the ends, on the lines, beyond them, with negative zeros and
huge and tiny coordinates), and the skeleton's tangent points through it on a real figure."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from medialedit.core.medial import build_skeleton
from medialedit.core.raster import figure_mask, read_image, trace_boundary
from medialedit.core.shape import project_on_segments, project_point

COORD = st.one_of(
    st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False),
    st.integers(-50, 50).map(float),
    st.sampled_from([0.0, -0.0, 1e-300, -1e-300, 0.5, 1e12]),
)


@given(COORD, COORD, st.lists(st.tuples(COORD, COORD, COORD, COORD), min_size=1, max_size=4), st.booleans())
def test_the_same_feet_as_the_array_version(x, y, rows, degenerate):
    segments = np.array(rows, dtype=float)
    if degenerate:
        segments[0, 2:] = segments[0, :2]  # a zero-length segment
    got = project_point(x, y, segments)
    want, _ = project_on_segments(np.array([x, y]), segments[:, 0:2], segments[:, 2:4])
    assert got.shape == want.shape == (len(rows), 2) and got.dtype == np.float64
    assert np.array_equal(got.view(np.int64), want.view(np.int64))  # bit for bit, signed zeros included


def test_a_foot_on_a_simple_segment():
    feet = project_point(2.0, 3.0, np.array([[0.0, 0.0, 4.0, 0.0], [5.0, 5.0, 5.0, 5.0], [-1.0, 0.0, -1.0, 1.0]]))
    assert feet.tolist() == [[2.0, 0.0], [5.0, 5.0], [-1.0, 1.0]]


def test_skeleton_tangent_points_are_the_array_feet():
    mask = figure_mask(read_image(Path(__file__).resolve().parents[3] / "examples" / "hand.png"))
    sk = build_skeleton(trace_boundary(mask).figure)
    for node in range(0, sk.n_nodes, 7):
        point = sk.node_point(node)
        for side in sk.sides(point):
            s = sk.sites[np.asarray(side.sites, dtype=np.int64)]
            want, _ = project_on_segments(np.array([point.x, point.y]), s[:, 0:2], s[:, 2:4])
            assert np.array_equal(np.asarray(side.tangents, dtype=float).reshape(-1, 2), want)
