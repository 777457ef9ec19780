"""ring_vertices (all rings of some polygons as flat arrays) against the rings read one by one with shapely's
own accessors, on polygons with holes and on a thresholded photo's many components (scikit-image's coins)."""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import Polygon, box

from medialedit.core.raster import SourceImage, figure_mask, trace_boundary
from medialedit.core.shape import ring_vertices


def _one_by_one(polygons):
    rings, owners = [], []
    for k, p in enumerate(polygons):
        for ring in [p.exterior, *p.interiors]:
            rings.append(np.asarray(ring.coords)[:-1])
            owners.append(k)
    return rings, owners


def _check(polygons) -> None:
    got = ring_vertices(np.asarray(polygons, dtype=object))
    rings, owners = _one_by_one(polygons)
    assert got.part_of.tolist() == owners
    assert got.size.tolist() == [len(r) for r in rings]
    assert np.array_equal(got.xy, np.concatenate(rings))
    assert got.ring_of.tolist() == [i for i, r in enumerate(rings) for _ in range(len(r))]
    assert all(a.equals(shapely.linearrings(np.vstack([r, r[:1]]))) for a, r in zip(got.rings, rings, strict=True))


def test_polygons_with_holes():
    holed = Polygon(box(0, 0, 10, 10).exterior.coords, [box(1, 1, 3, 3).exterior.coords,
                                                        [(5, 5), (8, 5), (6, 8)]])
    _check([holed, box(20, 0, 25, 4), holed])


def test_a_photo_figure():
    from skimage import data

    figure = trace_boundary(figure_mask(SourceImage.from_array(data.coins()))).figure
    _check(list(shapely.get_parts(figure)))
