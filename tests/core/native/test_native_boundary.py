"""The native corridor walk and funnel (medialedit._native._core.corridors / closed_paths) against the pure
Python ones of medialedit.core.raster.lattice: identical portals, identical paths and identical polygons, on
random masks (hypothesis) and on every real image."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from medialedit.core.errors import FigureError
from medialedit.core.raster import lattice, trace_boundary
from medialedit.core.raster import loops as ring_loops_module
from tests.core.native._images import IMAGE_PARAMS, image_id, image_mask


def _random_mask(seed: int, h: int, w: int, density: float) -> np.ndarray:
    return np.random.default_rng(seed).random((h, w)) < density


def _pad(mask: np.ndarray) -> np.ndarray:
    padded = np.zeros((mask.shape[0] + 2, mask.shape[1] + 2), dtype=np.uint8)
    padded[1:-1, 1:-1] = mask
    return padded


def _boundary_or_error(mask: np.ndarray):
    try:
        b = trace_boundary(mask)
    except FigureError as err:
        return str(err)
    return shapely.to_wkb(b.figure), b.dropped_pixels, b.filled_pixels, b.components, b.holes


MASKS = st.tuples(st.integers(0, 2**32 - 1), st.integers(1, 30), st.integers(1, 30), st.floats(0.05, 0.95))


@given(MASKS)
def test_random_masks_give_identical_corridors_and_paths(switch, spec):
    padded = _pad(_random_mask(*spec))
    wp = padded.shape[1]
    (bn, wn, cn), (bq, wq, cq) = switch(lattice.walk_corridors, padded)
    assert bn.dtype == bq.dtype == np.int64
    assert np.array_equal(bn, bq) and np.array_equal(wn, wq) and cn == cq
    (points, offsets), pure = switch(lattice.closed_paths, bn, wn, wp, cn)
    assert len(offsets) == len(cn) + 1
    native_paths = [list(map(tuple, points[s:e].tolist())) for s, e in zip(offsets[:-1], offsets[1:], strict=True)]
    assert native_paths == pure
    assert ring_loops_module.ring_loops((points, offsets)) == ring_loops_module.ring_loops(pure)


@given(MASKS)
def test_random_masks_give_identical_polygons(switch, spec):
    mask = _random_mask(*spec)
    got, expected = switch(_boundary_or_error, mask)
    assert got == expected


def test_checkerboards_and_one_pixel_parts_give_identical_polygons(switch):
    board = (np.indices((12, 12)).sum(axis=0) % 2).astype(bool)
    board[4:8, 4:8] = True
    line = np.zeros((9, 9), bool)
    line[4, 1:8] = True
    line[1:3, 1:3] = True
    for mask in (board, ~board, line, np.ones((3, 3), bool), np.zeros((3, 3), bool)):
        got, expected = switch(_boundary_or_error, mask)
        assert got == expected


@pytest.mark.parametrize("name", IMAGE_PARAMS, ids=image_id)
def test_real_images_give_identical_polygons(switch, name):
    mask = image_mask(name)
    got, expected = switch(_boundary_or_error, mask)
    assert got == expected
    assert not isinstance(got, str)


def test_upscaled_horse_gives_identical_polygons(switch):
    mask = image_mask("horse")
    mask = np.repeat(np.repeat(mask, 3, axis=0), 3, axis=1)
    got, expected = switch(_boundary_or_error, mask)
    assert got == expected


def test_bad_arrays_are_refused(native):
    with pytest.raises(ValueError):
        native.corridors(np.zeros(5, np.uint8))
    flat = np.arange(4, dtype=np.int64)
    with pytest.raises(ValueError, match="out of bounds"):
        native.closed_paths(flat, flat, 5, np.array([[0, 9, 1, 0]], dtype=np.int64))


def _as_lists(found):
    """corridor_loops' output in ring_loops' form (loops as lists of (x, y)), with the area signs apart."""
    return [([list(map(tuple, q.tolist())) for q in loops], lost) for loops, _, lost in found], [
        signs for _, signs, _ in found
    ]


@given(MASKS)
def test_vectorized_corridor_loops_are_ring_loops(switch, spec):
    """corridor_loops (all rings at once) gives ring_loops' loops and boxes, with their areas' signs, whether the
    paths come as the native core's flat arrays or as the pure path's lists."""
    padded = _pad(_random_mask(*spec))
    bs, ws, corridors = lattice.walk_corridors(padded)
    (flat, listed) = switch(lattice.closed_paths, bs, ws, padded.shape[1], corridors)
    expected = ring_loops_module.ring_loops(listed)
    for paths in (flat, listed):
        loops, signs = _as_lists(ring_loops_module.corridor_loops(paths))
        assert loops == expected
        for (rings, _), sign in zip(expected, signs, strict=True):
            assert sign == [1 if ring_loops_module.signed_area2(r) > 0 else -1 for r in rings]


def test_corridor_loops_split_a_ring_that_touches_itself():
    eight = [(0, 0), (2, 0), (2, 2), (4, 2), (4, 4), (2, 4), (2, 2), (0, 2)]
    loops, signs, lost = ring_loops_module.corridor_loops([eight])[0]
    assert [q.tolist() for q in loops] == [list(map(list, q)) for q in ring_loops_module.ring_loops([eight])[0][0]]
    assert len(loops) == 2 and signs == [1, 1] and (2, 2, 2, 2) in lost
