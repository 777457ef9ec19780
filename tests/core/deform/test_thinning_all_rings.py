"""``thin_figure`` thins all rings of a figure at once: the same figures, bit for bit, as ring by ring.

The oracle is the ring-by-ring thinning that came before (each ring through
:func:`~medialedit.core.deform.thinning.thin_ring`, the overlay's vertices found ring by ring), written out here.
Inputs: unions of disks (non-lattice vertices on arcs), with holes, several parts, rotated, some snapped to a
grid; tolerances from the edit's to coarse ones (where rings stop at three vertices), with and without ``fixed``.
"""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import MultiPolygon, Polygon

from medialedit.core.deform.thinning import THIN_TOLERANCE, _ring_neighbours, thin_figure, thin_ring, thinned
from medialedit.core.shape import normalize_figure


def _ring_by_ring(figure, tolerance=THIN_TOLERANCE, fixed=()):
    """The thinning of one ring at a time (the oracle)."""
    known = None
    if fixed:
        xy = np.concatenate([shapely.get_coordinates(g) for g in fixed])
        known = xy[:, 0] + 1j * xy[:, 1]
    polygons, changed = [], False
    for part in shapely.get_parts(figure):
        rings = []
        for ring in (part.exterior, *part.interiors):
            coords = np.asarray(ring.coords)[:-1, :2]
            movable = None
            if known is not None:
                new = ~np.isin(coords[:, 0] + 1j * coords[:, 1], known)
                movable = new | np.roll(new, 1) | np.roll(new, -1)
            kept = thin_ring(coords, tolerance, movable)
            changed |= len(kept) < len(coords)
            rings.append(kept)
        polygons.append(Polygon(rings[0], rings[1:]))
    if not changed:
        return figure
    out = polygons[0] if len(polygons) == 1 else MultiPolygon(polygons)
    return out if out.is_valid else figure


def _figure(rng: np.random.Generator):
    disks = [shapely.Point(rng.uniform(0, 25, 2)).buffer(rng.uniform(1, 7), quad_segs=int(rng.integers(2, 40)))
             for _ in range(int(rng.integers(1, 6)))]
    geom = shapely.union_all(disks)
    for _ in range(int(rng.integers(0, 3))):
        geom = geom.difference(shapely.Point(rng.uniform(0, 25, 2)).buffer(rng.uniform(0.3, 3)))
    geom = shapely.affinity.rotate(geom, float(rng.uniform(0, 90)), origin=(0, 0))
    if rng.random() < 0.3:
        geom = shapely.set_precision(geom, float(rng.choice([0.01, 0.25, 1.0])))
    return normalize_figure(geom)


def _same(a, b) -> bool:
    return a.geom_type == b.geom_type and shapely.to_wkb(a) == shapely.to_wkb(b)


@settings(max_examples=120, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([THIN_TOLERANCE, 0.1, 0.5, 3.0]))
def test_all_rings_at_once_give_the_ring_by_ring_figure(seed, tolerance):
    rng = np.random.default_rng(seed)
    figure = _figure(rng)
    want, got = _ring_by_ring(figure, tolerance), thin_figure(figure, tolerance)
    assert (got is figure) == (want is figure) and _same(got, want)
    # with the figure's own vertices, or a part of them, as the overlay's input
    moved = shapely.affinity.rotate(figure, 0.5, origin=(10, 10))
    xy = shapely.get_coordinates(figure)
    some = shapely.MultiPoint(xy[rng.random(len(xy)) < 0.7])  # the overlay made the others
    for fixed in ([figure], [moved], [shapely.Point(0.5, 0.5), moved], [some]):
        want, got = _ring_by_ring(figure, tolerance, fixed), thin_figure(figure, tolerance, fixed=fixed)
        assert (got is figure) == (want is figure) and _same(got, want)


def test_thinned_normalizes_the_same_figure():
    rng = np.random.default_rng(3)
    for _ in range(40):
        figure = _figure(rng)
        out = _ring_by_ring(figure)
        want = figure if out is figure else normalize_figure(out)
        got = thinned(figure)
        assert (got is figure) == (want is figure) and _same(got, want)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.integers(1, 6), min_size=1, max_size=6))
def test_ring_neighbours_close_each_ring(sizes):
    ring_of = np.repeat(np.arange(len(sizes)), sizes)
    prv, nxt = _ring_neighbours(ring_of)
    start = 0
    for n in sizes:
        ids = list(range(start, start + n))
        assert nxt[ids].tolist() == ids[1:] + ids[:1]
        assert prv[ids].tolist() == ids[-1:] + ids[:-1]
        start += n


@settings(max_examples=80, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_small_rings_stop_at_three_vertices_alike(seed):
    # coarse tolerances on small disks and holes: rings thin down to their last few vertices, and a pass that would
    # leave fewer than three is not taken (in that ring only)
    rng = np.random.default_rng(seed)
    big = shapely.Point(20.0, 20.0).buffer(15.0, quad_segs=int(rng.integers(2, 12)))
    holes = [shapely.Point(rng.uniform(12, 28, 2)).buffer(rng.uniform(0.3, 1.5), quad_segs=int(rng.integers(1, 6)))
             for _ in range(3)]
    small = [shapely.Point(rng.uniform(40, 60, 2)).buffer(rng.uniform(0.3, 2.0), quad_segs=int(rng.integers(1, 6)))
             for _ in range(3)]
    figure = normalize_figure(shapely.union_all([big.difference(shapely.union_all(holes)), *small]))
    for tolerance in (0.3, 1.0, 5.0, 50.0):
        want, got = _ring_by_ring(figure, tolerance), thin_figure(figure, tolerance)
        assert (got is figure) == (want is figure) and _same(got, want)
