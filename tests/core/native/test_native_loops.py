"""The native loops of the corridors' paths (medialedit._native._core.corridor_loops, through
medialedit.core.raster.loops.traced_loops) against the pure corridor_loops, and its certificate against GEOS:
when the native core says the loops make valid polygons as they are, GEOS agrees, every hole lies in the outer
loop it was given and in no smaller one, and the figure is the one the pure path builds with GEOS's tests and
repairs. Masks that make rings touch (one-pixel links, pinch points) must not be certified."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st
from scipy import ndimage
from shapely.geometry import Polygon

from medialedit.core.raster import lattice, trace_boundary
from medialedit.core.raster import loops as loops_module
from medialedit.core.raster.traced import traced_loops
from tests.core.native._images import IMAGE_PARAMS, image_id, image_mask

MASKS = st.tuples(
    st.integers(0, 2**32 - 1), st.integers(2, 40), st.integers(2, 40), st.floats(0.1, 0.9), st.sampled_from(
        ["raw", "open", "close"]
    )
)


def _mask(seed: int, h: int, w: int, density: float, smooth: str) -> np.ndarray:
    m = np.random.default_rng(seed).random((h, w)) < density
    if smooth == "open":
        m = ndimage.binary_opening(m)
    elif smooth == "close":
        m = ndimage.binary_closing(m)
    return m


def _paths(mask: np.ndarray):
    padded = np.zeros((mask.shape[0] + 2, mask.shape[1] + 2), dtype=np.uint8)
    padded[1:-1, 1:-1] = mask
    wp = padded.shape[1]
    bs, ws, corridors = lattice.walk_corridors(padded)
    first = np.array([c[0] for c in corridors], dtype=np.int64)
    wy, wx = np.divmod(ws[first], wp)
    white = np.stack([wx - 1, wy - 1], axis=1)
    return lattice.closed_paths(bs, ws, wp, corridors), white


def _traced(paths, white):
    """(the loops path by path, the certified TracedLoops or None)."""
    traced = traced_loops(paths, white)
    return traced.per_path(len(white)), (traced if traced.owner is not None else None)


def _normal(found):
    return [([q.tolist() for q in loops], list(signs), sorted(map(tuple, lost))) for loops, signs, lost in found]


def _check_certificate(found, certified) -> None:
    """GEOS's verdicts on what the native core certified."""
    polys = certified.polygons()
    assert shapely.is_valid(polys).all()
    figure = polys[0] if len(polys) == 1 else shapely.multipolygons(polys)
    assert figure.is_valid
    loops = [q for ls, _, _ in found for q in ls]
    signs = [s for _, ss, _ in found for s in ss]
    outers = {i: Polygon(q) for i, (q, s) in enumerate(zip(loops, signs, strict=True)) if s > 0}
    for i, (q, s) in enumerate(zip(loops, signs, strict=True)):
        if s > 0:
            assert certified.owner[i] == -1
            continue
        hole = Polygon(q)
        owner = int(certified.owner[i])
        assert outers[owner].covers(hole)
        smaller = [j for j, p in outers.items() if p.area < outers[owner].area and p.covers(hole)]
        assert smaller == []


@given(MASKS)
def test_native_loops_are_the_pure_loops_and_certified_ones_are_valid(switch, spec):
    mask = _mask(*spec)
    if not mask.any():
        return
    paths, white = _paths(mask)
    (native_found, native_cert), (pure_found, pure_cert) = switch(_traced, paths, white)
    assert pure_cert is None
    assert _normal(native_found) == _normal(loops_module.corridor_loops(paths)) == _normal(pure_found)
    if native_cert is not None:
        _check_certificate(native_found, native_cert)


@given(MASKS)
def test_certified_figure_is_the_figure_of_the_geos_path(switch, spec):
    mask = _mask(*spec)
    if not mask.any() or not (mask.sum() - ndimage.binary_erosion(mask).sum()):
        return
    try:
        on_native, on_pure = switch(trace_boundary, mask)
    except Exception:  # noqa: BLE001 - no figure: both must refuse alike (test_native_boundary checks the words)
        return
    assert shapely.to_wkb(on_native.figure) == shapely.to_wkb(on_pure.figure)
    assert (on_native.dropped_pixels, on_native.filled_pixels, on_native.components, on_native.holes) == (
        on_pure.dropped_pixels, on_pure.filled_pixels, on_pure.components, on_pure.holes
    )


def _ring(n: int, width: int = 1) -> np.ndarray:
    m = np.zeros((n + 4, n + 4), dtype=bool)
    m[2:-2, 2:-2] = True
    m[2 + width : -2 - width, 2 + width : -2 - width] = False
    return m


def _flat(*rings):
    pts = np.array([p for r in rings for p in r], dtype=np.int64)
    offsets = np.concatenate(([0], np.cumsum([len(r) for r in rings]))).astype(np.int64)
    return pts, offsets


SQUARE = [(0, 0), (6, 0), (6, 6), (0, 6)]  # counter-clockwise in (x, y) numbers: an outer loop


@pytest.mark.parametrize(
    ("rings", "white"),
    [
        # a path that touches itself at (2, 2): two loops from one path
        ([[(0, 0), (2, 0), (2, 2), (4, 2), (4, 4), (2, 4), (2, 2), (0, 2)]], [(1, 1)]),
        # a hole whose vertex (0, 3) lies inside a side of its outer loop (no shared vertex)
        ([SQUARE, [(0, 3), (3, 5), (4, 3), (3, 1)]], [(-1, 0), (2, 3)]),
        # a hole sharing a stretch of side with its outer loop
        ([SQUARE, [(0, 1), (0, 4), (3, 4), (3, 1)][::-1]], [(-1, 0), (1, 2)]),
        # two outer loops meeting at a lattice point in the middle of a side of each
        ([SQUARE, [(6, 3), (9, 0), (12, 3), (9, 6)]], [(-1, 0), (13, 3)]),
    ],
    ids=["self-touch", "vertex-on-side", "shared-side", "outer-loops-meet"],
)
def test_touching_loops_are_not_certified(native, rings, white):
    pts, offsets = _flat(*rings)
    *_, certified, owners = native.corridor_loops(pts, offsets, np.array(white, dtype=np.int64))
    assert not certified and len(owners) == 0


def test_apart_loops_are_certified_with_their_owners(native):
    """An outer loop with a hole, and a second outer loop with a hole, inside that hole: hole 1 -> loop 0,
    hole 3 -> loop 2 (not loop 0, which holds its white point too but is larger)."""
    big = [(0, 0), (20, 0), (20, 20), (0, 20)]
    big_hole = [(2, 2), (2, 18), (18, 18), (18, 2)]
    small = [(5, 5), (15, 5), (15, 15), (5, 15)]
    small_hole = [(7, 7), (7, 13), (13, 13), (13, 7)]
    pts, offsets = _flat(big, big_hole, small, small_hole)
    white = np.array([(-1, 0), (3, 3), (4, 4), (8, 8)], dtype=np.int64)
    *_, sign, _, _, certified, owners = native.corridor_loops(pts, offsets, white)
    assert certified and sign.tolist() == [1, -1, 1, -1] and owners.tolist() == [-1, 0, -1, 2]
    # a white point on the hole's owner's ring is not inside it: that hole has no owner
    white[3] = (5, 8)
    *_, owners = native.corridor_loops(pts, offsets, white)
    assert owners.tolist() == [-1, 0, -1, 0]


def test_holes_go_to_the_smallest_outer_loop_around_them(native):
    """A ring inside the hole of a ring inside the hole of a ring: each hole to its own ring."""
    m = _ring(40, 3)
    m[10:34, 10:34] |= _ring(20, 3)
    m[17:27, 17:27] |= _ring(6, 2)
    paths, white = _paths(m)
    found, certified = _traced(paths, white)
    assert certified is not None
    _check_certificate(found, certified)
    figure = trace_boundary(m).figure
    parts = shapely.get_parts(figure)
    assert len(parts) == 3 and all(len(p.interiors) == 1 for p in parts)
    # the oracle: the figure covers every pixel centre of the mask's interior and none of the background's
    inner = ndimage.binary_erosion(m)
    ys, xs = np.nonzero(inner)
    assert shapely.contains_xy(figure, xs.astype(float), ys.astype(float)).all()
    ys, xs = np.nonzero(~ndimage.binary_dilation(m))
    assert not shapely.intersects_xy(figure, xs.astype(float), ys.astype(float)).any()


@pytest.mark.parametrize("name", IMAGE_PARAMS, ids=image_id)
def test_real_images_are_certified_and_valid(native, name):
    paths, white = _paths(image_mask(name))
    found, certified = _traced(paths, white)
    assert _normal(found) == _normal(loops_module.corridor_loops(paths))
    if certified is not None:
        _check_certificate(found, certified)


def test_bad_arrays_are_refused(native):
    pts = np.zeros((4, 2), dtype=np.int64)
    with pytest.raises(ValueError):
        native.corridor_loops(pts, np.array([0, 5]), np.zeros((1, 2), dtype=np.int64))
    with pytest.raises(ValueError):
        native.corridor_loops(pts, np.array([0, 4]), np.zeros((2, 2), dtype=np.int64))
    with pytest.raises(ValueError):
        native.corridor_loops(pts.ravel(), np.array([0, 4]), np.zeros((1, 2), dtype=np.int64))


@given(st.lists(st.integers(0, 200), max_size=60), st.lists(st.tuples(st.integers(0, 60), st.integers(0, 60)),
                                                             max_size=6))
def test_distinct_counts_as_numpy_unique(native, values, ranges):
    flat = np.array(values, dtype=np.int64)
    spans = [(min(a, b, len(values)), min(max(a, b), len(values))) for a, b in ranges]
    starts = np.array([a for a, _ in spans], dtype=np.int64)
    ends = np.array([b for _, b in spans], dtype=np.int64)
    chosen = np.concatenate([flat[a:b] for a, b in spans]) if spans else flat[:0]
    assert native.distinct(flat, starts, ends) == len(np.unique(chosen))
    with pytest.raises(ValueError):
        native.distinct(flat, np.array([0]), np.array([len(values) + 1]))


@given(MASKS)
def test_polygon_wkb_groups_each_outer_loop_with_its_holes(native, spec):
    """The native ordering of certified loops into polygons against one built loop by loop with shapely: every
    outer loop in order, with the holes it owns in loop order."""
    mask = _mask(*spec)
    if not mask.any():
        return
    paths, white = _paths(mask)
    traced = traced_loops(paths, white)
    if traced.owner is None or not np.any(traced.sign > 0):
        return
    loops = [traced.loop(i) for i in range(len(traced.sign))]
    expected = [
        Polygon(loops[i], [loops[h] for h in range(len(loops)) if traced.owner[h] == i])
        for i in range(len(loops)) if traced.sign[i] > 0
    ]
    assert [shapely.to_wkb(p) for p in traced.polygons()] == [shapely.to_wkb(p) for p in expected]


def test_polygon_wkb_refuses_a_hole_without_an_outer_loop(native):
    pts, offsets = _flat(SQUARE, [(1, 1), (1, 2), (2, 2), (2, 1)])
    with pytest.raises(ValueError, match="owner"):
        native.polygon_wkb(pts, offsets, np.array([1, -1]), np.array([-1, 1]))
    with pytest.raises(ValueError, match="no outer loop"):
        none = np.zeros(0, dtype=np.int64)
        native.polygon_wkb(np.zeros((0, 2), dtype=np.int64), np.zeros(1, dtype=np.int64), none, none)
