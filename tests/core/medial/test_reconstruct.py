"""The figure rebuilt from circles: polygon and raster, for the full skeleton and for subsets of edges."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from medialedit.core.medial import build_skeleton, reconstruct, reconstruct_raster
from medialedit.core.raster import trace_boundary
from tests.core import _masks
from tests.core._skeleton_oracles import iou


def _closed_raster(figure, shape):
    xs, ys = _masks.centres(shape)
    return shapely.intersects_xy(figure, xs.ravel(), ys.ravel()).reshape(shape)


def test_rectangle_is_rebuilt():
    fig = shapely.box(0, 0, 10, 4)
    rec = reconstruct(build_skeleton(fig))
    assert iou(rec, fig) > 0.9999
    assert shapely.hausdorff_distance(rec, fig) < 0.05


def test_circles_of_chosen_edges_only():
    fig = shapely.box(0, 0, 10, 4)
    sk = build_skeleton(fig)
    middle = int(np.flatnonzero([np.ptp(sk.edge_points(e)[:, 0]) == 6 for e in range(sk.n_edges)])[0])
    rec = reconstruct(sk, [middle])
    # circles of radius 2 along y = 2 from x = 2 to x = 8: a stadium
    stadium = shapely.LineString([(2, 2), (8, 2)]).buffer(2, quad_segs=64)
    assert shapely.hausdorff_distance(rec, stadium) < 0.03  # circles drawn to 0.02 px
    assert iou(rec, stadium) > 0.99
    mask = np.zeros(sk.n_edges, dtype=bool)
    mask[middle] = True
    assert shapely.equals_exact(reconstruct(sk, mask), rec, 1e-9)
    assert reconstruct(sk, np.zeros(sk.n_edges, dtype=bool)).is_empty


def test_reflex_corners_and_point_point_pieces():
    # two notches facing each other: the neck between their reflex corners is a point-point piece
    fig = shapely.box(0, 0, 30, 20).difference(shapely.box(14, -1, 16, 8)).difference(shapely.box(14, 12, 16, 21))
    sk = build_skeleton(fig)
    both = sk.site_is_point[sk.piece_sites[:, 0]] & sk.site_is_point[sk.piece_sites[:, 1]]
    assert both.any()
    rec = reconstruct(sk)
    assert iou(rec, fig) > 0.9995
    assert rec.difference(fig.buffer(0.05)).area < 1e-9  # nothing bulges past the reflex corners


@pytest.mark.parametrize("name", ["O", "B", "Q"])
def test_raster_of_letters_is_the_closed_figure(name):
    mask = _masks.letter_masks(48)[name]
    boundary = trace_boundary(mask)
    sk = build_skeleton(boundary.figure)
    raster = reconstruct_raster(sk, mask.shape)
    expected = _closed_raster(boundary.figure, mask.shape)
    np.testing.assert_array_equal(raster, expected)
    # and that is the mask, up to white pixel centres lying on the polygon's boundary (concave corners)
    extra = raster & ~mask
    ys, xs = np.nonzero(extra)
    d = shapely.distance(boundary.figure.boundary, shapely.points(np.column_stack([xs, ys])))
    assert np.all(d < 1e-9) or boundary.filled_pixels
    assert not (mask & ~raster).any() or boundary.dropped_pixels


def test_horse_raster():
    from skimage import data

    mask = ~data.horse().astype(bool)
    boundary = trace_boundary(mask)
    sk = build_skeleton(boundary.figure)
    raster = reconstruct_raster(sk, mask.shape)
    np.testing.assert_array_equal(raster, _closed_raster(boundary.figure, mask.shape))
