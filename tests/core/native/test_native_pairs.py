"""The native candidate pairs of the exact segment checks (medialedit._native._core.box_pairs) against a brute
force oracle and against the pure path's shapely STRtree: the same pairs, sorted the same way, on random boxes
(hypothesis) and on the segments of every real image; and the same prepared input and problems on both paths."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from medialedit.core.medial import prepare_input, segment_checks, segment_problems
from medialedit.core.raster import trace_boundary
from tests.core.native._images import IMAGE_PARAMS, image_id, image_mask


def _brute(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """All pairs i < j of closed boxes that overlap or touch, by comparing every pair."""
    over = np.all(lo[:, None, :] <= hi[None, :, :], axis=2) & np.all(lo[None, :, :] <= hi[:, None, :], axis=2)
    i, j = np.nonzero(np.triu(over, k=1))
    return i.astype(np.int64), j.astype(np.int64)


def _boxes(draw) -> tuple[np.ndarray, np.ndarray]:
    n = draw(st.integers(0, 40))
    coord = st.integers(-20, 20)
    a = np.array(draw(st.lists(st.tuples(coord, coord), min_size=n, max_size=n)), dtype=np.int64).reshape(-1, 2)
    b = np.array(draw(st.lists(st.tuples(coord, coord), min_size=n, max_size=n)), dtype=np.int64).reshape(-1, 2)
    return np.minimum(a, b), np.maximum(a, b)


@given(st.data())
def test_box_pairs_are_the_brute_force_pairs(native, data):
    lo, hi = _boxes(data.draw)
    i, j = native.box_pairs(lo, hi)
    bi, bj = _brute(lo, hi)
    order = np.lexsort((bj, bi))
    assert i.dtype == np.int64 and j.dtype == np.int64
    assert np.array_equal(i, bi[order]) and np.array_equal(j, bj[order])


def test_box_pairs_refuses_bad_shapes(native):
    with pytest.raises(ValueError):
        native.box_pairs(np.zeros((3, 2), dtype=np.int64), np.zeros((2, 2), dtype=np.int64))


def test_touching_boxes_pair_and_separate_ones_do_not(native):
    lo = np.array([[0, 0], [2, 2], [3, 0], [0, 5]], dtype=np.int64)
    hi = np.array([[2, 2], [4, 4], [5, 1], [1, 6]], dtype=np.int64)
    i, j = native.box_pairs(lo, hi)
    # 0 and 1 touch at a corner; 1 and 2 share x in [3, 4] but not y (2..4 against 0..1); 3 is apart
    assert list(zip(i.tolist(), j.tolist(), strict=True)) == [(0, 1)]


@pytest.mark.parametrize("name", IMAGE_PARAMS, ids=image_id)
def test_pairs_and_prepared_input_on_images_match_the_pure_path(switch, name):
    figure = trace_boundary(image_mask(name)).figure
    a, b = prepare_input(figure).segments()
    on_native, on_pure = switch(segment_checks._pair_orientations, a, b)
    for g, e in zip(on_native, on_pure, strict=True):
        assert g.dtype == e.dtype and np.array_equal(g, e)
    pn, pp = switch(prepare_input, figure)
    for field in ("vertices", "next", "ring", "polygon"):
        assert np.array_equal(getattr(pn, field), getattr(pp, field))
    assert pn.figure.equals_exact(pp.figure, 0) and pn.scale == pp.scale
    assert switch(segment_problems, a, b) == ([], [])


def test_broken_segments_get_the_same_problems_on_both_paths(switch):
    a = np.array([[0, 0], [10, 0], [5, -5], [5, 0], [20, 20]], dtype=np.int64)
    b = np.array([[10, 0], [10, 10], [5, 5], [8, 0], [20, 20]], dtype=np.int64)
    on_native, on_pure = switch(segment_problems, a, b)
    assert on_native == on_pure and any("zero-length" in p for p in on_native)
    on_native, on_pure = switch(segment_problems, a[:4], b[:4])
    assert on_native == on_pure and any("cross" in p for p in on_native) and any("inside" in p for p in on_native)
