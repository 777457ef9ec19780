"""``medialedit boundary IMAGE [--json OUT] [--svg OUT]``: the minimal-perimeter figure of an image.

Prints the components, holes, vertex count, area, perimeter, dropped (and filled) pixels and the time taken.
``--json`` writes ``{"image": {"width", "height"}, "figure": {"components", "holes", "area", "perimeter",
"rings": [[[x, y], ...], ...], "dropped_pixels", "filled_pixels"}}`` with each outer ring followed by its
holes, in image coordinates (x = column, y = row, pixel centres at integers). ``--svg`` draws the figure over
the image.
"""

from __future__ import annotations

import argparse
import contextlib
import sys

from medialedit.cli.common import (
    DROPPED_ADVICE,
    FILLED_NOTE,
    Timer,
    add_mask_options,
    load_figure,
    write_json,
)
from medialedit.core.output.jsondoc import figure_json
from medialedit.core.output.svg import SvgDocument
from medialedit.core.shape.figure import figure_rings


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``boundary`` subcommand."""
    p = subparsers.add_parser(
        "boundary",
        help="trace the minimal-perimeter polygon of the figure in an image",
        description="Trace the minimal-perimeter polygon of the figure in IMAGE and print its summary.",
    )
    p.add_argument("image", metavar="IMAGE", help="PNG, JPEG, BMP, TIFF or GIF file")
    p.add_argument("--json", metavar="OUT", help="write the figure as JSON to OUT ('-' for stdout)")
    p.add_argument("--svg", metavar="OUT", help="write an SVG picture of the figure over the image to OUT")
    add_mask_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    timer = Timer()
    source, _mask, boundary = load_figure(args, timer=timer)
    figure = boundary.figure
    rings = figure_rings(figure)
    if args.json or args.svg:
        timer_stage = timer.stage("write")
    else:
        timer_stage = contextlib.nullcontext()
    with timer_stage:
        if args.json:
            write_json(
                args.json,
                {
                    "image": {"width": source.width, "height": source.height},
                    "figure": figure_json(
                        figure, dropped_pixels=boundary.dropped_pixels, filled_pixels=boundary.filled_pixels
                    ),
                },
            )
        if args.svg:
            doc = SvgDocument(source.width, source.height, background="white")
            doc.add_raster(source.rgba, opacity=0.5)
            doc.add_rings(rings, fill="#4a90d9", fill_opacity=0.35, stroke="#c0392b", stroke_width=0.4)
            doc.write(args.svg)
    lines = [
        f"image: {source.width} x {source.height} ({source.mode})",
        f"components: {boundary.components}",
        f"holes: {boundary.holes}",
        f"vertices: {boundary.vertex_count}",
        f"area: {figure.area:.1f} px^2",
        f"perimeter: {figure.length:.2f} px",
        f"dropped pixels: {boundary.dropped_pixels}"
        + (f" ({DROPPED_ADVICE})" if boundary.dropped_pixels else ""),
    ]
    if boundary.filled_pixels:
        lines.append(f"filled pixels: {boundary.filled_pixels} ({FILLED_NOTE})")
    lines.append(timer.line())
    # With the JSON on stdout, the summary goes to stderr so that the JSON can be piped.
    out = sys.stderr if args.json == "-" else sys.stdout
    out.write("\n".join(lines) + "\n")
    return 0
