"""The geometric core of medialedit: image -> mask -> figure -> skeleton -> deformation -> rendering.

The stages, lowest first, each using only those below it: :mod:`~medialedit.core.shape` (figures, rings,
geometry), :mod:`~medialedit.core.raster` (images, masks, the minimal-perimeter boundary),
:mod:`~medialedit.core.medial` (the exact skeleton), :mod:`~medialedit.core.deform` (joints, picking, the cut and
the rotation), :mod:`~medialedit.core.edit` (the document and its history) and :mod:`~medialedit.core.output`
(rendering and export); :mod:`~medialedit.core.errors` and :mod:`~medialedit.core.files` lie below them all.
Scripts import the names of ``__all__`` from here directly, for example
``from medialedit.core import read_image, figure_mask, trace_boundary, build_skeleton``.

The stages are imported on first use of one of their names, so that ``import medialedit.core`` stays cheap.

Coordinates everywhere: x = column, y = row, pixel centres at integers. Angles in degrees,
positive = counter-clockwise as seen on screen (where y grows downwards).
This package never imports Qt.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from medialedit.core.errors import (
    DeformationError,
    FigureError,
    ImageError,
    MedialEditError,
    SessionError,
    SkeletonError,
)

if TYPE_CHECKING:
    from medialedit.core.deform import Cut, Joint, Selection, cut_fragment, pick, resolve_joint, rotate_fragment
    from medialedit.core.edit import EditDocument, Rotation
    from medialedit.core.medial import Side, Skeleton, SkeletonPoint, build_skeleton, prune, reconstruct
    from medialedit.core.output import export_gif, export_json, export_png, export_svg, render, render_preview
    from medialedit.core.raster import Boundary, MaskOptions, SourceImage, figure_mask, read_image, trace_boundary
    from medialedit.core.shape import Figure, figure_from_points, normalize_figure

#: Where each public name lives: the stage package it is imported from on first use.
_STAGE_OF = {
    **dict.fromkeys(["Figure", "figure_from_points", "normalize_figure"], "shape"),
    **dict.fromkeys(
        ["Boundary", "MaskOptions", "SourceImage", "figure_mask", "read_image", "trace_boundary"], "raster"
    ),
    **dict.fromkeys(["Side", "Skeleton", "SkeletonPoint", "build_skeleton", "prune", "reconstruct"], "medial"),
    **dict.fromkeys(
        ["Cut", "Joint", "Selection", "cut_fragment", "pick", "resolve_joint", "rotate_fragment"], "deform"
    ),
    **dict.fromkeys(["EditDocument", "Rotation"], "edit"),
    **dict.fromkeys(
        ["export_gif", "export_json", "export_png", "export_svg", "render", "render_preview"], "output"
    ),
}

__all__ = [
    "Boundary",
    "Cut",
    "DeformationError",
    "EditDocument",
    "Figure",
    "FigureError",
    "ImageError",
    "Joint",
    "MaskOptions",
    "MedialEditError",
    "Rotation",
    "Selection",
    "SessionError",
    "Side",
    "Skeleton",
    "SkeletonError",
    "SkeletonPoint",
    "SourceImage",
    "build_skeleton",
    "cut_fragment",
    "export_gif",
    "export_json",
    "export_png",
    "export_svg",
    "figure_from_points",
    "figure_mask",
    "normalize_figure",
    "pick",
    "prune",
    "read_image",
    "reconstruct",
    "render",
    "render_preview",
    "resolve_joint",
    "rotate_fragment",
    "trace_boundary",
]


def __getattr__(name: str) -> Any:
    """A public name of a stage, imported from its stage package on first use (then kept here)."""
    stage = _STAGE_OF.get(name)
    if stage is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{stage}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
