"""The medial stage: the exact skeleton of a figure, from its segment Voronoi diagram, and what is read off it.

Public surface: :func:`build_skeleton` and :class:`Skeleton` (with its values :class:`SkeletonPoint`,
:class:`Side` and :class:`Walk`), :func:`prune` (which edges are shown), :func:`reconstruct` and
:func:`reconstruct_raster` (the union of the maximal circles), :func:`check_skeleton` (the invariants), and the
Voronoi stage underneath: :func:`prepare_input` / :class:`SegmentInput` / :func:`segment_problems` (the checked
integer segments) and :func:`voronoi_diagram` / :class:`Diagram`. Uses the shape stage only.
"""

from medialedit.core.medial.build import build_skeleton
from medialedit.core.medial.checks import check_skeleton
from medialedit.core.medial.parabola import CHORD_TOLERANCE
from medialedit.core.medial.points import Side, SkeletonPoint, Walk
from medialedit.core.medial.prune import prune
from medialedit.core.medial.reconstruct import reconstruct, reconstruct_raster
from medialedit.core.medial.segment_checks import segment_problems
from medialedit.core.medial.segments import SegmentInput, prepare_input
from medialedit.core.medial.skeleton import Skeleton
from medialedit.core.medial.voronoi import Diagram, voronoi_diagram

__all__ = [
    "CHORD_TOLERANCE",
    "Diagram",
    "SegmentInput",
    "Side",
    "Skeleton",
    "SkeletonPoint",
    "Walk",
    "build_skeleton",
    "check_skeleton",
    "prepare_input",
    "prune",
    "reconstruct",
    "reconstruct_raster",
    "segment_problems",
    "voronoi_diagram",
]
