"""The exact segment checks and ring orientations (``medial.segments``), second round of the mutation run of
docs/testing.md: a trailing empty ring, and duplicates whose coordinates mix x and y values.

Oracles: shoelace sums in Python integers and duplicates found by comparing endpoint sets.
"""

from __future__ import annotations

import numpy as np
import pytest

from medialedit import _native
from medialedit.core.medial import segment_problems
from medialedit.core.medial.segment_checks import _any_duplicate
from medialedit.core.medial.segments import _rings_orientation


def test_an_empty_ring_at_the_end_has_no_orientation_and_breaks_nothing():
    pts = np.array([[0, 0], [4, 0], [0, 4], [10, 10], [10, 14], [14, 10]], dtype=np.int64)
    for offsets, want in (([0, 3, 3], [1, 0]), ([0, 3, 6, 6], [1, -1, 0]), ([0, 3, 6, 6, 6], [1, -1, 0, 0])):
        assert _rings_orientation(pts[: offsets[-1]], np.array(offsets)).tolist() == want


@pytest.mark.parametrize("pure", [False, True], ids=["native", "pure"])
def test_a_reversed_duplicate_is_found_whatever_its_coordinates_equal(pure, monkeypatch):
    if pure:
        monkeypatch.setattr(_native, "core", None)
    # the first segment runs right to left and its start's y equals its end's x: (5, 3) -> (3, 7)
    a = np.array([[5, 3], [3, 7], [20, 20]], dtype=np.int64)
    b = np.array([[3, 7], [5, 3], [30, 20]], dtype=np.int64)
    assert segment_problems(a, b) == ["duplicate segment (5, 3)-(3, 7)"]
    # the same pair with x and y swapped, and without the third segment
    assert segment_problems(a[:2, ::-1], b[:2, ::-1]) == ["duplicate segment (3, 5)-(7, 3)"]


def test_packed_keys_never_collide_for_rows_that_differ():
    # (1, 0) after (0, 62): equal under a stride of 62; (0, 0) and (1, 0): equal once divided by 2**31 in floats
    lo = np.array([[0, 62], [1, 0]], dtype=np.int64)
    same = np.array([[5, 5], [5, 5]], dtype=np.int64)
    assert not _any_duplicate(lo, same) and not _any_duplicate(same, lo)
    near = np.array([[0, 0], [1, 0]], dtype=np.int64)
    assert not _any_duplicate(same, near) and not _any_duplicate(near, same)
    assert _any_duplicate(np.vstack([lo, lo[:1]]), np.vstack([same, same[:1]]))


def _problems(*segs, pure: bool, monkeypatch) -> list[str]:
    if pure:
        monkeypatch.setattr(_native, "core", None)
    a = np.array([s[0] for s in segs], dtype=np.int64)
    b = np.array([s[1] for s in segs], dtype=np.int64)
    return segment_problems(a, b)


@pytest.mark.parametrize("pure", [False, True], ids=["native", "pure"])
def test_t_junctions_are_ends_inside_and_not_crossings(pure, monkeypatch):
    # the second segment's end (5, 0) on the first one, its start below it
    got = _problems(((0, 0), (10, 0)), ((5, -5), (5, 0)), pure=pure, monkeypatch=monkeypatch)
    assert got == ["a segment end lies inside another segment near (0, 0)"]
    # the first segment's end (5, 0) on the second one
    got = _problems(((5, -5), (5, 0)), ((0, 0), (10, 0)), pure=pure, monkeypatch=monkeypatch)
    assert got == ["a segment end lies inside another segment near (5, -5)"]
    # the first segment's start (5, 0) on the second one
    got = _problems(((5, 0), (5, 5)), ((0, 0), (10, 0)), pure=pure, monkeypatch=monkeypatch)
    assert got == ["a segment end lies inside another segment near (5, 0)"]


@pytest.mark.parametrize("pure", [False, True], ids=["native", "pure"])
def test_a_crossing_names_the_first_segments_start(pure, monkeypatch):
    got = _problems(((3, 1), (9, 7)), ((3, 7), (9, 1)), pure=pure, monkeypatch=monkeypatch)
    assert got == ["segments cross near (3, 1)"]
