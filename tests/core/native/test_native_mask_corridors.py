"""The corridors read from the mask itself (medialedit._native._core.mask_corridors, through
lattice.mask_corridor_table) against the corridors of the padded copy (the native ``corridors`` and the pure
``walk_corridors``): the same portals, corridor for corridor, in the same order, on random masks of every shape
(one row, one column, figures on the image's border, non-contiguous views) and on the real images; and
trace_boundary gives the same figure either way."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from medialedit import _native
from medialedit.core.raster import boundary, lattice, trace_boundary
from tests.core.native._images import IMAGE_PARAMS, image_id, image_mask


def _same(a, b) -> None:
    for x, y in zip(a, b, strict=True):
        assert x.dtype == y.dtype == np.int64
        assert np.array_equal(x, y)


@given(st.integers(0, 2**32 - 1), st.integers(1, 30), st.integers(1, 30), st.floats(0.02, 0.98))
@settings(deadline=None)
def test_mask_corridors_equal_the_padded_ones(native, seed, h, w, density):
    mask = (np.random.default_rng(seed).random((h, w)) < density).astype(np.uint8)
    padded = lattice.pad(mask)
    assert padded.shape == (h + 2, w + 2) and not padded[[0, -1]].any() and not padded[:, [0, -1]].any()
    assert np.array_equal(padded[1:-1, 1:-1], mask)
    got = native.mask_corridors(mask)
    _same(got, native.corridors(padded))
    # and the pure walk of the padded copy, corridor for corridor
    _native.core = None
    try:
        bs, ws, corridors = lattice.walk_corridors(padded)
        pure = lattice.mask_corridor_table(mask)
    finally:
        _native.core = native
    _same(got, (bs, ws, np.array(corridors, dtype=np.int64).reshape(-1, 4)))
    _same(got, pure)


@given(st.integers(0, 2**32 - 1), st.integers(1, 12), st.integers(33, 200), st.integers(1, 40))
@settings(deadline=None)
def test_wide_rows_with_long_runs_equal_the_padded_ones(native, seed, h, w, run):
    """Rows wide enough for the 32-pixel comparisons of the row scan, with runs of every length: a change at
    every offset within and across the blocks is found (against the padded copy's pixel-by-pixel scan)."""
    rng = np.random.default_rng(seed)
    mask = np.zeros((h, w), dtype=np.uint8)
    for row in mask:  # alternating runs of random lengths up to `run`, starting with either value
        lengths = rng.integers(1, run + 1, size=w)
        values = (np.arange(w) + rng.integers(2)) % 2
        row[:] = np.repeat(values, lengths)[:w]
    mask[rng.random(h) < 0.2] = 0  # and some empty rows
    _same(native.mask_corridors(mask), native.corridors(lattice.pad(mask)))


def test_corridors_refuse_a_mask_without_its_padding(native):
    """The padded variant reads its pixels without bounds checks: a non-zero border is refused, not walked."""
    for border in ((0, slice(None)), (-1, slice(None)), (slice(None), 0), (slice(None), -1)):
        padded = lattice.pad(np.ones((3, 4), np.uint8))
        padded[border] = 1
        with pytest.raises(ValueError, match="padding"):
            native.corridors(padded)


def test_full_and_empty_masks_and_views(native):
    for mask in (np.ones((5, 7), np.uint8), np.zeros((4, 4), np.uint8), np.ones((1, 1), np.uint8),
                 np.ones((1, 9), np.uint8), np.ones((9, 1), np.uint8)):
        _same(native.mask_corridors(mask), native.corridors(lattice.pad(mask)))
    assert len(native.mask_corridors(np.zeros((4, 4), np.uint8))[2]) == 0
    # a strided view goes in as a copy made by mask_corridor_table: the same corridors as the padded one
    big = (np.random.default_rng(3).random((40, 60)) < 0.5).astype(np.uint8)
    view = big[::2, 1::3]
    _same(lattice.mask_corridor_table(view), native.corridors(lattice.pad(view)))


@pytest.mark.parametrize("name", IMAGE_PARAMS, ids=image_id)
def test_trace_boundary_is_the_same_without_the_padded_copy(native, name, monkeypatch):
    mask = image_mask(name)
    _same(native.mask_corridors(np.ascontiguousarray(mask).view(np.uint8)), native.corridors(lattice.pad(mask)))
    monkeypatch.setattr(boundary, "trace_mask", lambda m, k: None)  # the steps, not the fused call
    direct = trace_boundary(mask)
    monkeypatch.setattr(lattice, "mask_corridor_table", lambda m: lattice.corridor_table(lattice.pad(m)))
    padded = trace_boundary(mask)
    assert direct.figure.equals_exact(padded.figure, 0.0)
    assert (direct.dropped_pixels, direct.filled_pixels, direct.holes) == (
        padded.dropped_pixels, padded.filled_pixels, padded.holes
    )
