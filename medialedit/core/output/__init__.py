"""The output stage: rendering the edited picture, and exporting it as PNG, SVG, JSON or an animated GIF.

Public surface: :func:`render` (the picture of a document) and :func:`render_preview` (the picture during a
drag), :class:`Motion` and :func:`document_motions` (how each pixel moved), the exporters :func:`export_png`,
:func:`export_svg`, :func:`export_json`, :func:`export_gif` (with :func:`gif_frames`), :func:`export_figure_json`
and :func:`export_figure_svg` (a figure alone), the JSON documents (:func:`figure_json`, :func:`skeleton_json`,
:func:`figure_document`) and :class:`SvgDocument`. Uses every stage below it.
"""

from medialedit.core.output.export import (
    export_figure_json,
    export_figure_svg,
    export_gif,
    export_json,
    export_png,
    export_svg,
    gif_frames,
)
from medialedit.core.output.jsondoc import figure_document, figure_json, skeleton_json
from medialedit.core.output.motion import Motion, document_motions
from medialedit.core.output.render import render, render_preview
from medialedit.core.output.svg import SvgDocument

__all__ = [
    "Motion",
    "SvgDocument",
    "document_motions",
    "export_figure_json",
    "export_figure_svg",
    "export_gif",
    "export_json",
    "export_png",
    "export_svg",
    "figure_document",
    "figure_json",
    "gif_frames",
    "render",
    "render_preview",
    "skeleton_json",
]
