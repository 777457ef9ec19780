"""The raster stage: reading images, binarizing them into figure masks, and the minimal-perimeter boundary.

Public surface: :func:`read_image` and :class:`SourceImage` (decoded pixels), :class:`MaskOptions` and
:func:`figure_mask` (the binarization), :func:`clean_specks`, the border's colour (:func:`border_colour`,
:func:`border_is_plain`), and :func:`trace_boundary` with its :class:`Boundary` (mask -> figure). The lattice
walk (:mod:`medialedit.core.raster.lattice`) is private to the boundary. Uses the shape stage only.
"""

from medialedit.core.raster.binarize import MaskError, clean_specks, figure_mask
from medialedit.core.raster.boundary import Boundary, trace_boundary
from medialedit.core.raster.image import MAX_PIXELS, MaskOptions, read_image
from medialedit.core.raster.matte import border_colour, border_is_plain
from medialedit.core.raster.source import SourceImage

__all__ = [
    "MAX_PIXELS",
    "Boundary",
    "MaskError",
    "MaskOptions",
    "SourceImage",
    "border_colour",
    "border_is_plain",
    "clean_specks",
    "figure_mask",
    "read_image",
    "trace_boundary",
]
