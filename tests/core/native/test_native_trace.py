"""The boundary in one native call (medialedit._native._core.trace_mask, through raster.traced.trace_mask)
against its steps called one by one (mask_corridors, closed_paths, corridor_loops, polygon_wkb, distinct), on
random masks and on the real images; and trace_boundary gives the very same Boundary whether the fused call
answers or the steps run in Python, for every hole limit, including the pure path's."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from medialedit import _native
from medialedit.core.raster import boundary, trace_boundary
from medialedit.core.raster.traced import QuickFigure
from tests.core.native._images import IMAGE_PARAMS, image_id, image_mask

MASKS = st.tuples(st.integers(0, 2**32 - 1), st.integers(1, 24), st.integers(1, 24), st.floats(0.05, 0.95))


def _mask(seed: int, h: int, w: int, density: float) -> np.ndarray:
    rng = np.random.default_rng(seed)
    mask = rng.random((h, w)) < density
    if seed % 3 == 0:  # blobs with holes and thin parts, not only noise
        yy, xx = np.mgrid[:h, :w]
        mask = ((yy - h / 2) ** 2 + (xx - w / 2) ** 2 < (min(h, w) / 2.2) ** 2) & ~(rng.random((h, w)) < 0.1)
    return mask.astype(np.uint8)


def _steps(core, mask: np.ndarray, max_holes: int):
    """What trace_mask should answer, from the separate native calls."""
    bs, ws, table = core.mask_corridors(mask)
    if np.count_nonzero(table[:, 2] == 0) > max_holes:
        return (bs, ws, table, None, None)
    wp = mask.shape[1] + 2
    wy, wx = np.divmod(ws[table[:, 0]], wp)
    white = np.stack([wx - 1, wy - 1], axis=1).astype(np.int64)
    loops = core.corridor_loops(*core.closed_paths(bs, ws, wp, table), white)
    pts, offsets, path, sign, boxes, box_path, certified, owner = loops
    has_loop = np.bincount(path, minlength=len(table)) > 0
    quick = (certified and not (owner[sign < 0] < 0).any() and (sign > 0).any()
             and not has_loop[box_path].any())
    if not quick:
        return (bs, ws, table, loops, None)
    outer = table[:, 2] != 0
    lost_outer, lost_hole = ~has_loop & outer, ~has_loop & ~outer
    dropped = core.distinct(bs, table[lost_outer, 0], table[lost_outer, 1])
    filled = core.distinct(ws, table[lost_hole, 0], table[lost_hole, 1])
    figure = (core.polygon_wkb(pts, offsets, sign, owner), dropped, filled, int((sign > 0).sum()),
              int((sign < 0).sum()))
    return (None, None, None, None, figure)


def _equal(got, expected) -> None:
    assert type(got) is type(expected)
    if isinstance(expected, tuple):
        assert len(got) == len(expected)
        for g, e in zip(got, expected, strict=True):
            _equal(g, e)
    elif isinstance(expected, np.ndarray):
        assert got.dtype == expected.dtype and np.array_equal(got, expected)
    else:
        assert got == expected


@given(MASKS, st.sampled_from([0, 1, 2, 1000]))
@settings(deadline=None)
def test_trace_mask_answers_what_its_steps_answer(native, spec, max_holes):
    mask = _mask(*spec)
    _equal(native.trace_mask(mask, max_holes), _steps(native, mask, max_holes))


@pytest.mark.parametrize("name", IMAGE_PARAMS, ids=image_id)
def test_trace_mask_on_real_images(native, name):
    mask = np.ascontiguousarray(image_mask(name)).view(np.uint8)
    for max_holes in (0, boundary.MAX_HOLES):
        _equal(native.trace_mask(mask, max_holes), _steps(native, mask, max_holes))


def _stepwise(mask, max_holes) -> boundary.Boundary:
    with pytest.MonkeyPatch.context() as m:
        m.setattr(boundary, "trace_mask", lambda pixels, k: None)  # the corridors, loops and figure in Python
        return trace_boundary(mask, max_holes=max_holes)


def _same_boundary(a: boundary.Boundary, b: boundary.Boundary) -> None:
    assert shapely.to_wkb(a.figure) == shapely.to_wkb(b.figure)
    assert (a.dropped_pixels, a.filled_pixels, a.components, a.holes, a.holes_filled) == (
        b.dropped_pixels, b.filled_pixels, b.components, b.holes, b.holes_filled
    )


@given(MASKS, st.sampled_from([-1, 0, 1, 1000]))
@settings(deadline=None, max_examples=150)
def test_trace_boundary_is_the_same_fused_or_stepwise(native, spec, max_holes):
    mask = _mask(*spec).astype(bool)
    try:
        fused = trace_boundary(mask, max_holes=max_holes)
    except Exception as err:  # noqa: BLE001 - the stepwise path must refuse alike
        with pytest.raises(type(err)):
            _stepwise(mask, max_holes)
        return
    _same_boundary(fused, _stepwise(mask, max_holes))


@pytest.mark.parametrize("name", IMAGE_PARAMS, ids=image_id)
def test_trace_boundary_fused_on_real_images(native, name):
    mask = image_mask(name)
    for max_holes in (0, 3, boundary.MAX_HOLES):
        _same_boundary(trace_boundary(mask, max_holes=max_holes), _stepwise(mask, max_holes))


def test_the_fused_call_answers_alone_on_clean_silhouettes(native, monkeypatch):
    """The point of the fused call: on the examples and scikit-image's horse it answers with the figure, and no
    step runs in Python."""
    from tests.core.native._images import EXAMPLES

    calls = []
    monkeypatch.setattr(boundary, "_corridor_rings", lambda *a: calls.append(a))
    for name in [str(p) for p in EXAMPLES] + ["horse"]:
        mask = np.ascontiguousarray(image_mask(name)).view(np.uint8)
        quick = boundary.trace_mask(mask, boundary.MAX_HOLES)
        assert isinstance(quick, QuickFigure) and quick.figure.is_valid
        trace_boundary(image_mask(name))
    assert calls == []


def test_the_pure_path_has_no_fused_call(native):
    _native.core = None
    try:
        assert boundary.trace_mask(np.ones((3, 3), np.uint8), 10) is None
    finally:
        _native.core = native


@given(MASKS, st.lists(st.integers(1, 255), min_size=1, max_size=4))
@settings(deadline=None)
def test_any_non_zero_byte_is_black(native, spec, inks):
    """A mask of other bytes than 0 and 1 (as a caller of the native functions may pass) gives the corridors and
    the figure of its non-zero pixels: two different non-zero bytes side by side are not an edge."""
    mask = _mask(*spec)
    rng = np.random.default_rng(spec[0])
    inked = np.where(mask != 0, rng.choice(np.array(inks, dtype=np.uint8), size=mask.shape), 0).astype(np.uint8)
    _equal(native.mask_corridors(inked), native.mask_corridors(mask))
    _equal(native.corridors(np.pad(inked, 1)), native.corridors(np.pad(mask, 1)))
    _equal(native.trace_mask(inked, 1000), native.trace_mask(mask, 1000))


def test_any_non_zero_byte_is_black_on_wide_rows(native):
    """The same on scikit-image's horse (rows wide enough for the row scan's 32-pixel comparisons)."""
    mask = np.ascontiguousarray(image_mask("horse")).view(np.uint8)
    inked = np.where(mask != 0, np.random.default_rng(7).integers(1, 256, size=mask.shape), 0).astype(np.uint8)
    _equal(native.mask_corridors(inked), native.mask_corridors(mask))
    _equal(native.trace_mask(inked, 1000), native.trace_mask(mask, 1000))
