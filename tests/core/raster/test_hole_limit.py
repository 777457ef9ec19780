"""The hole limit of the traced boundary (medialedit.core.raster.boundary.MAX_HOLES): of more holes than the limit,
the smallest are filled before tracing and counted; checked against scipy's labels as the oracle."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy import ndimage
from shapely.geometry import Polygon

from medialedit.core.errors import FigureError
from medialedit.core.raster import trace_boundary
from medialedit.core.raster.boundary import MAX_HOLES


def _holes(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Labels of the background (4-connected) and the labels of its components off the border."""
    labels, _ = ndimage.label(np.pad(~mask, 1, constant_values=True))
    ids = np.setdiff1d(np.unique(labels), [0, labels[0, 0]])
    return labels[1:-1, 1:-1], ids


def _oracle(mask: np.ndarray, keep: int) -> tuple[np.ndarray, int]:
    """``mask`` with all but the ``keep`` largest holes filled (ties: the first in reading order stays), and the
    pixels filled."""
    labels, ids = _holes(mask)
    if len(ids) <= keep:
        return mask, 0
    sizes = np.array([np.count_nonzero(labels == i) for i in ids])
    order = sorted(range(len(ids)), key=lambda k: (-sizes[k], ids[k]))
    out = mask.copy()
    filled = 0
    for k in order[keep:]:
        out[labels == ids[k]] = True
        filled += int(sizes[k])
    return out, filled


def _square_with_holes(sizes: list[int]) -> np.ndarray:
    mask = np.zeros((12, 8 * len(sizes) + 4), dtype=bool)
    mask[1:-1, 1:-1] = True
    for i, s in enumerate(sizes):
        mask[3 : 3 + s, 3 + 8 * i : 3 + 8 * i + s] = False
    return mask


def test_the_largest_holes_are_kept_and_the_rest_counted():
    mask = _square_with_holes([2, 5, 3, 1, 4, 2])  # square holes of these sides; the 1 is a pinhole
    full = trace_boundary(mask)
    assert full.holes == 5 and full.filled_pixels == 1 and full.holes_filled == 0
    limited = trace_boundary(mask, max_holes=3)
    assert limited.holes == 3 and limited.holes_filled == 3
    assert limited.filled_pixels == 4 + 1 + 4  # the two 2 x 2 holes and the pinhole
    kept = sorted(round(Polygon(h).area) for h in limited.figure.interiors)
    assert kept == [4, 9, 16]  # the 5, 4 and 3 px squares: (s - 1)^2 between the pixel centres


def test_ties_keep_the_first_holes_in_reading_order():
    mask = _square_with_holes([3, 3, 3, 3])
    limited = trace_boundary(mask, max_holes=2)
    xs = sorted(Polygon(h).centroid.x for h in limited.figure.interiors)
    assert limited.holes == 2 and xs == [4.0, 12.0]


def test_no_limit_reached_changes_nothing():
    mask = _square_with_holes([2, 3])
    assert trace_boundary(mask, max_holes=2).figure.equals_exact(trace_boundary(mask).figure, 0.0)
    assert MAX_HOLES >= 100


def test_a_limit_of_zero_fills_every_hole():
    mask = _square_with_holes([2, 3, 4])
    b = trace_boundary(mask, max_holes=0)
    assert b.holes == 0 and b.holes_filled == 3 and b.filled_pixels == 4 + 9 + 16


@settings(max_examples=min(40, settings().max_examples))
@given(mask=arrays(np.bool_, st.tuples(st.integers(6, 18), st.integers(6, 18)), elements=st.booleans()),
       keep=st.integers(0, 4))
def test_the_limit_equals_filling_by_the_oracle_first(mask, keep):
    expected_mask, expected_filled = _oracle(mask, keep)
    try:
        expected = trace_boundary(expected_mask)
    except FigureError:
        return
    got = trace_boundary(mask, max_holes=keep)
    assert got.figure.equals_exact(expected.figure, 0.0)
    assert got.holes <= keep
    assert got.filled_pixels == expected.filled_pixels + expected_filled
    assert got.dropped_pixels == expected.dropped_pixels
    _, ids = _holes(mask)
    assert got.holes_filled == max(0, len(ids) - keep)
