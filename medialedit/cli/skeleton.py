"""``medialedit skeleton IMAGE [--prune EPS] [--json OUT] [--svg OUT]``: the exact skeleton of an image's figure.

Prints the figure's summary, the skeleton's counts (nodes, edges, ends, branch nodes, samples, cycles, and with
``--prune`` the edges kept) and the time of every stage (read, mask, boundary, voronoi, graph, prune, write).
``--json`` writes the figure document of :mod:`medialedit.core.output.jsondoc` with ``"skeleton"`` (the full
skeleton: nodes with their radius and degree, edges with their points [x, y, r] from node u to node v) and,
with ``--prune``, ``"pruned"`` (the kept edges, nodes renumbered, degrees counted in the pruned graph). Image
coordinates: x = column, y = row, pixel centres at integers. ``--svg`` draws the figure, the pruned skeleton (the
full one without ``--prune``) and, faintly, the full one. ``-`` as OUT is standard output (the summary then goes
to stderr).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from medialedit.cli.common import (
    Timer,
    add_mask_options,
    load_figure,
    object_notes,
    outputs,
    pixel_notes,
    summary_stream,
)
from medialedit.core.errors import shorten
from medialedit.core.medial import build_skeleton, prune
from medialedit.core.output import export_figure_json, export_figure_svg, figure_document


def _eps(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {shorten(text)}") from None
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, not {shorten(text)}")
    return value


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``skeleton`` subcommand."""
    p = subparsers.add_parser(
        "skeleton",
        help="build the exact skeleton (medial axis) of the figure in an image",
        description="Build the exact skeleton of the figure in IMAGE with its radial function and print its "
        "counts and the time of each stage.",
    )
    p.add_argument("image", metavar="IMAGE", help="PNG, JPEG, BMP, TIFF or GIF file")
    p.add_argument(
        "--prune", type=_eps, default=None, metavar="EPS",
        help="also prune end branches that move the union of circles by less than EPS px (e.g. 1.5)",
    )
    p.add_argument("--json", metavar="OUT", help="write the figure and skeleton as JSON to OUT ('-' for stdout)")
    p.add_argument("--svg", metavar="OUT", help="write an SVG picture of the figure and skeleton ('-' for stdout)")
    add_mask_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``medialedit skeleton``; returns the exit status."""
    timer = Timer()
    named = {"--json": args.json, "--svg": args.svg}
    with outputs(named, inputs=[args.image]):
        source, _mask, boundary = load_figure(args, timer=timer)
        figure = boundary.figure
        sk = build_skeleton(figure)
        timer.stages["voronoi"] = sk.timings.get("voronoi", 0.0) * 1000.0
        timer.stages["graph"] = sk.timings.get("graph", 0.0) * 1000.0
        keep = None
        if args.prune is not None:
            with timer.stage("prune"):
                keep = prune(sk, args.prune)
        size = (source.width, source.height)
        with timer.stage("write"):
            if args.json:
                doc = figure_document(
                    size, figure, skeleton=sk, keep=keep,
                    dropped_pixels=boundary.dropped_pixels, filled_pixels=boundary.filled_pixels,
                )
                export_figure_json(args.json, doc)
            if args.svg:
                export_figure_svg(args.svg, size, figure, skeleton=sk, keep=keep)
    ends = int(np.count_nonzero(sk.node_degree == 1))
    branch = int(np.count_nonzero(sk.node_degree >= 3))
    lines = [
        f"image: {source.width} x {source.height} ({source.mode})",
        f"components: {boundary.components}",
        f"holes: {boundary.holes}",
        f"vertices: {boundary.vertex_count}",
        f"skeleton nodes: {sk.n_nodes} ({ends} ends, {branch} branch nodes)",
        f"skeleton edges: {sk.n_edges} ({len(sk.piece_edge)} Voronoi pieces, "
        f"{int(np.count_nonzero(sk.piece_curved))} parabolic)",
        f"samples: {len(sk.points)}",
        f"cycles: {sk.cycle_count()}",
        f"largest circle: r = {float(sk.points[:, 2].max()):.2f} px",
    ]
    if keep is not None:
        lines.append(f"pruned (eps {args.prune:g} px): {int(keep.sum())} of {sk.n_edges} edges kept")
    lines += pixel_notes(boundary.dropped_pixels, boundary.filled_pixels)
    lines += object_notes(getattr(args, "objects", None))
    lines.append(timer.line())
    summary_stream(named).write("\n".join(lines) + "\n")
    return 0
