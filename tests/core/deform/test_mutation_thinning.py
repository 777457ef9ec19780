"""Thinning after a rotation (``medialedit.core.deform.thinning``): what ``fixed`` lets go (the overlay's new
vertices and their two neighbours, no more), that an untouched figure comes back as the very object, and the
point-to-segment distance behind the error bound, against shapely's."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
import shapely.affinity
from shapely.geometry import LineString, Point, Polygon

from medialedit.core.deform.thinning import THIN_TOLERANCE, _segment_distance, thin_figure, thin_ring, thinned

XS = [1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5, 8.5]
YS = [0.001, 0.003, 0.001, 0.006, 0.002, 0.006, 0.001, 0.003]  # a hair off the bottom side, off the lattice
RING = [(0.0, 0.0), *zip(XS, YS, strict=True), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]


def removed(before: Polygon, after: Polygon) -> list[float]:
    kept = {tuple(p) for p in np.asarray(after.exterior.coords)[:-1]}
    return sorted(p[0] for p in np.asarray(before.exterior.coords)[:-1] if tuple(p) not in kept)


def test_with_fixed_only_the_new_vertex_and_its_two_neighbours_may_go():
    figure = Polygon(RING)
    everything = thin_figure(figure)
    assert removed(figure, everything) == XS
    fixed = Polygon([p for p in RING if p[0] != 5.5])  # the overlay made the vertex at x = 5.5
    out = thin_figure(figure, fixed=[fixed])
    assert removed(figure, out) == [4.5, 5.5, 6.5]
    for got in (everything, out):
        assert got.is_valid and figure.hausdorff_distance(got) < THIN_TOLERANCE


def test_a_figure_with_nothing_to_thin_comes_back_itself():
    square = Polygon([(0, 0), (10, 0), (10, 10), (0, 10)])
    assert thinned(square) is square
    assert thin_figure(square) is square
    off = Polygon([(0.5, 0.5), (10.5, 0.5), (10.5, 10.5), (0.5, 10.5)])  # off the lattice, but every vertex a corner
    assert thinned(off) is off
    bumpy = Polygon(RING)
    out = thinned(bumpy)
    assert out is not bumpy and len(out.exterior.coords) == 5


@pytest.mark.parametrize("scale", [0.01, 0.3, 1.0, 40.0])
def test_the_segment_distance_is_shapelys(scale):
    rng = np.random.default_rng(int(scale * 100))
    a = rng.uniform(-1, 1, (300, 2)) * scale
    b = a + rng.uniform(-1, 1, (300, 2)) * scale
    b[::7] = a[::7]  # segments of zero length
    p = a + rng.uniform(-2, 2, (300, 2)) * scale  # many beyond either end
    got = _segment_distance(p, a, b)
    pieces = [Point(u) if np.array_equal(u, v) else LineString([u, v]) for u, v in zip(a, b, strict=True)]
    want = [Point(q).distance(piece) for q, piece in zip(p, pieces, strict=True)]
    assert np.allclose(got, want, rtol=1e-9, atol=1e-12 * scale)
    assert np.all(np.isfinite(got))


def test_every_ring_and_every_part_is_thinned_and_kept():
    """A bumpy exterior around a lattice hole: the exterior thins, the hole stays; two such parts stay two."""
    hole = [(3, 3), (3, 7), (7, 7), (7, 3)]
    holed = Polygon(RING, [hole])
    out = thin_figure(holed)
    assert out.geom_type == "Polygon" and len(out.interiors) == 1
    assert removed(holed, out) == XS and len(out.interiors[0].coords) == 5
    assert holed.hausdorff_distance(out) < THIN_TOLERANCE
    assert abs(out.area - holed.area) < 0.1
    far = shapely.affinity.translate(holed, 20.0, 0.0)
    two = thin_figure(shapely.MultiPolygon([holed, far]))
    assert two.geom_type == "MultiPolygon" and len(two.geoms) == 2
    assert all(len(p.exterior.coords) == 5 and len(p.interiors) == 1 for p in two.geoms)
    lattice_last = Polygon(RING, [hole])  # the changed ring first, an unchanged one after it
    assert thin_figure(lattice_last) is not lattice_last


def test_thinning_that_would_cross_two_rings_gives_the_figure_back():
    """The exterior dents 0.03 px outwards at x = 5.5 and a hole's corner sits in the dent: removing the dent's
    vertex would leave that corner outside."""
    figure = Polygon([(0, 0), (5.5, -0.03), (10, 0), (10, 10), (0, 10)], [[(5.5, -0.01), (6, 2), (5, 2)]])
    assert figure.is_valid
    assert thin_figure(figure) is figure


def test_small_rings_thin_down_to_three_vertices():
    four = np.array([(0.0, 0.0), (5.5, 0.01), (10.0, 0.0), (5.0, 10.0)])
    assert thin_ring(four).tolist() == [[0.0, 0.0], [10.0, 0.0], [5.0, 10.0]]
    five = np.array([(0.0, 0.0), (3.5, 0.01), (6.5, 0.02), (10.0, 0.0), (5.0, 10.0)])  # two neighbours: two passes
    assert thin_ring(five).tolist() == [[0.0, 0.0], [10.0, 0.0], [5.0, 10.0]]
    three = np.array([(0.0, 0.0), (10.5, 0.01), (5.0, 10.0)])
    assert thin_ring(three) is three


def test_a_ring_is_never_thinned_below_three_vertices():
    """A sliver of four vertices whose two off-lattice ones are both within the tolerance: removing both would
    leave two, so neither goes, and the ring itself comes back."""
    sliver = np.array([(0.0, 0.0), (5.5, 0.01), (10.0, 0.0), (5.5, -0.01)])
    assert thin_ring(sliver) is sliver
    square = np.array([(0.0, 0.0), (10.5, 0.0), (10.5, 10.5), (0.0, 10.5)])  # movable, but every vertex a corner
    assert thin_ring(square) is square
