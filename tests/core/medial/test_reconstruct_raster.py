"""The union of circles as a raster (medialedit.core.medial.reconstruct): holes, several parts, an image smaller
than the figure, subsets of edges, and bad edge masks.

Written for the mutation run of docs/testing.md. Oracles: shapely's closed-figure test of every pixel centre
(away from the outline, where the chord error of the circles cannot matter) and slices of a larger raster.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from medialedit.core.medial import build_skeleton, reconstruct, reconstruct_raster


def _centres(shape):
    rows, cols = np.mgrid[0 : shape[0], 0 : shape[1]]
    return cols.astype(float), rows.astype(float)


def _agrees_away_from_the_outline(raster, figure, margin=0.5):
    xs, ys = _centres(raster.shape)
    inside = shapely.intersects_xy(figure, xs, ys)
    far = shapely.distance(figure.boundary, shapely.points(xs, ys)) > margin
    assert np.array_equal(raster[far], inside[far])
    return inside


def test_a_ring_is_rebuilt_with_its_hole():
    figure = shapely.Polygon([(2, 2), (30, 2), (30, 26), (2, 26)], [[(10, 9), (22, 9), (22, 19), (10, 19)]])
    sk = build_skeleton(figure)
    raster = reconstruct_raster(sk, (30, 34))
    inside = _agrees_away_from_the_outline(raster, figure)
    assert not raster[14, 16] and raster[5, 5]
    assert raster.sum() == pytest.approx(inside.sum(), rel=0.05)


def test_every_part_of_a_figure_is_rebuilt():
    figure = shapely.MultiPolygon([shapely.box(2, 2, 12, 10), shapely.box(20, 4, 30, 14)])
    sk = build_skeleton(figure)
    raster = reconstruct_raster(sk, (18, 34))
    _agrees_away_from_the_outline(raster, figure)
    assert raster[6, 7] and raster[9, 25]


@pytest.mark.parametrize("shape", [(10, 12), (1, 1), (25, 8)])
def test_an_image_smaller_than_the_figure_is_the_larger_raster_cut_down(shape):
    figure = shapely.Polygon([(2, 2), (30, 2), (30, 26), (2, 26)], [[(10, 9), (22, 9), (22, 19), (10, 19)]])
    sk = build_skeleton(figure)
    full = reconstruct_raster(sk, (40, 40))
    small = reconstruct_raster(sk, shape)
    assert small.shape == shape and small.dtype == bool
    assert np.array_equal(small, full[: shape[0], : shape[1]])


def test_a_subset_of_edges_rebuilds_only_their_circles():
    figure = shapely.box(0, 0, 30, 8)
    sk = build_skeleton(figure)
    middle = int(np.argmax([np.ptp(sk.edge_points(e)[:, 0]) for e in range(sk.n_edges)]))
    part = reconstruct_raster(sk, (10, 32), edges=[middle])
    whole = reconstruct_raster(sk, (10, 32))
    xs, ys = _centres((10, 32))
    expected = shapely.intersects_xy(reconstruct(sk, [middle]).buffer(1e-3), xs, ys)
    assert np.array_equal(part, expected)
    assert part.sum() < whole.sum() and not np.any(part & ~whole)
    mask = np.zeros(sk.n_edges, dtype=bool)
    mask[middle] = True
    assert np.array_equal(reconstruct_raster(sk, (10, 32), edges=mask), part)
    assert not reconstruct_raster(sk, (10, 32), edges=[]).any()


def test_an_edge_mask_of_the_wrong_length_is_refused():
    sk = build_skeleton(shapely.box(0, 0, 30, 8))
    with pytest.raises(ValueError, match=rf"^an edge mask must have {sk.n_edges} entries$"):
        reconstruct(sk, np.ones(sk.n_edges + 1, dtype=bool))
