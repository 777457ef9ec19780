"""The shape stage: figures (valid polygonal regions), ring cleaning and the small geometry helpers.

Public surface: :data:`Figure` and the functions that make and read figures (:func:`figure_from_points`,
:func:`normalize_figure`, :func:`polygonal_part`, :func:`figure_rings`, :func:`figure_covers`), ring cleaning
(:func:`clean_ring`, :func:`ring_kept`, :func:`rings_kept`), and rotations, disks, angles, projections and
distances (:mod:`medialedit.core.shape.geometry`). Depends on nothing else of medialedit but the errors.
"""

from medialedit.core.shape.figure import (
    MAX_COORDINATE,
    SLIVER_AREA,
    Figure,
    RingVertices,
    figure_covers,
    figure_from_points,
    figure_rings,
    normalize_figure,
    piece_holding,
    polygonal_part,
    ring_vertices,
)
from medialedit.core.shape.geometry import (
    disk,
    disk_segments,
    point_segment_distance,
    project_on_segments,
    project_point,
    rotate_geometry,
    rotate_points,
    rotation_matrix,
    wrap_angle,
)
from medialedit.core.shape.rings import clean_ring, ring_kept, rings_kept

__all__ = [
    "MAX_COORDINATE",
    "SLIVER_AREA",
    "Figure",
    "RingVertices",
    "clean_ring",
    "disk",
    "disk_segments",
    "figure_covers",
    "figure_from_points",
    "figure_rings",
    "normalize_figure",
    "piece_holding",
    "point_segment_distance",
    "polygonal_part",
    "project_on_segments",
    "project_point",
    "ring_kept",
    "ring_vertices",
    "rings_kept",
    "rotate_geometry",
    "rotate_points",
    "rotation_matrix",
    "wrap_angle",
]
