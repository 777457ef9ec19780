"""``medialedit boundary IMAGE [--json OUT] [--svg OUT]``: the minimal-perimeter figure of an image.

Prints the components, holes, vertex count, area, perimeter, dropped (and filled) pixels and the time taken.
``--json`` writes the figure document of :mod:`medialedit.core.output.jsondoc` (``"image"`` and ``"figure"``
with its rings, in image coordinates: x = column, y = row, pixel centres at integers); ``--svg`` draws the
figure over the image (:func:`medialedit.core.output.export.export_figure_svg`). ``-`` as OUT is standard
output (the summary then goes to stderr).
"""

from __future__ import annotations

import argparse

from medialedit.cli.common import (
    Timer,
    add_mask_options,
    load_figure,
    object_notes,
    outputs,
    pixel_notes,
    summary_stream,
)
from medialedit.core.output import export_figure_json, export_figure_svg, figure_document


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``boundary`` subcommand."""
    p = subparsers.add_parser(
        "boundary",
        help="trace the minimal-perimeter polygon of the figure in an image",
        description="Trace the minimal-perimeter polygon of the figure in IMAGE and print its summary.",
    )
    p.add_argument("image", metavar="IMAGE", help="PNG, JPEG, BMP, TIFF or GIF file")
    p.add_argument("--json", metavar="OUT", help="write the figure as JSON to OUT ('-' for stdout)")
    p.add_argument("--svg", metavar="OUT", help="write an SVG picture of the figure over the image ('-' for stdout)")
    add_mask_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``medialedit boundary``; returns the exit status."""
    timer = Timer()
    named = {"--json": args.json, "--svg": args.svg}
    with outputs(named, inputs=[args.image]):
        source, _mask, boundary = load_figure(args, timer=timer)
        figure = boundary.figure
        size = (source.width, source.height)
        with timer.stage("write"):
            if args.json:
                doc = figure_document(
                    size, figure, dropped_pixels=boundary.dropped_pixels, filled_pixels=boundary.filled_pixels
                )
                export_figure_json(args.json, doc)
            if args.svg:
                export_figure_svg(args.svg, size, figure, picture=source.rgba)
    if not (args.json or args.svg):
        timer.stages.pop("write", None)
    lines = [
        f"image: {source.width} x {source.height} ({source.mode})",
        f"components: {boundary.components}",
        f"holes: {boundary.holes}",
        f"vertices: {boundary.vertex_count}",
        f"area: {figure.area:.1f} px^2",
        f"perimeter: {figure.length:.2f} px",
        *pixel_notes(boundary.dropped_pixels, boundary.filled_pixels, always=True),
        *object_notes(getattr(args, "objects", None)),
        timer.line(),
    ]
    summary_stream(named).write("\n".join(lines) + "\n")
    return 0
