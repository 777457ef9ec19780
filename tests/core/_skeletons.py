"""Skeletons of random masks and the points to probe them at, shared by the walk, nearest-point and fragment tests."""

from __future__ import annotations

import numpy as np
from hypothesis import assume

from medialedit.core.errors import FigureError
from medialedit.core.medial import Skeleton, SkeletonPoint, build_skeleton
from medialedit.core.raster import trace_boundary


def random_skeleton(rng: np.random.Generator, h: int, w: int, density: float) -> Skeleton:
    """The skeleton of the mask ``rng.random((h, w)) < density`` (holes, and so loops, and several components);
    a mask with nothing of area is rejected as a hypothesis example."""
    mask = rng.random((h, w)) < density
    try:
        return build_skeleton(trace_boundary(mask).figure)
    except FigureError:
        assume(False)
        raise  # not reached: assume(False) raises


def probe_points(sk: Skeleton) -> list[SkeletonPoint]:
    """Every node, and a point inside every edge of more than two samples (at its second sample)."""
    points = [sk.node_point(k) for k in range(sk.n_nodes)]
    points += [sk.nearest_point(*sk.edge_points(e)[1, :2]) for e in range(sk.n_edges) if len(sk.edge_points(e)) > 2]
    return points
