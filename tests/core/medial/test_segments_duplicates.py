"""The duplicate-segment check of ``segment_problems`` (packed keys) against ``np.unique`` on the rows."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from medialedit.core.medial import segment_problems
from medialedit.core.medial.segment_checks import MAX_SCALED, _any_duplicate

_coord = st.sampled_from([-MAX_SCALED, -1, 0, 1, 2, MAX_SCALED]) | st.integers(-MAX_SCALED, MAX_SCALED)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(_coord, _coord, _coord, _coord), min_size=1, max_size=12))
def test_any_duplicate_is_a_repeated_row(rows):
    key = np.array(rows, dtype=np.int64)
    _, counts = np.unique(key, axis=0, return_counts=True)
    assert _any_duplicate(key[:, 0:2], key[:, 2:4]) == bool((counts > 1).any())


def test_a_reversed_copy_of_a_segment_is_reported_once():
    a = np.array([[0, 0], [10, 0], [10, 10], [10, 0]])
    b = np.array([[10, 0], [10, 10], [0, 0], [0, 0]])
    assert segment_problems(a, b) == ["duplicate segment (0, 0)-(10, 0)"]
    assert segment_problems(a[:3], b[:3]) == []


def test_points_one_column_apart_never_collide():
    """(1, 0) and (0, 2**k) would share a key under any packing with a smaller stride than 2**31."""
    for k in range(1, 30):
        lo = np.zeros((2, 2), dtype=np.int64)
        hi = np.array([[1, 0], [0, 2**k]], dtype=np.int64)
        assert not _any_duplicate(lo, hi)
        assert not _any_duplicate(hi, lo)
        assert not _any_duplicate(np.array([[1, -MAX_SCALED], [0, MAX_SCALED]]), lo)
