"""``medialedit skeleton IMAGE [--prune EPS] [--json OUT] [--svg OUT]``: the exact skeleton of an image's figure.

Prints the figure's summary, the skeleton's counts (nodes, edges, ends, branch nodes, samples, cycles, and with
``--prune`` the edges kept) and the time of every stage (read, mask, boundary, voronoi, graph, prune, write).
``--json`` writes the boundary command's document plus ``"skeleton": {"nodes": [{"x", "y", "r", "degree"}],
"edges": [{"u", "v", "points": [[x, y, r], ...]}]}`` for the full skeleton (each edge's points run from node u to
node v, both included) and, with ``--prune``, the same under ``"pruned"`` for the kept edges (nodes renumbered,
degrees counted in the pruned graph). Image coordinates: x = column, y = row, pixel centres at integers.
``--svg`` draws the figure, the pruned skeleton (the full one without ``--prune``) and, faintly, the full one.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from medialedit.cli.common import Timer, add_mask_options, load_figure, print_dropped, write_json
from medialedit.core.medial.prune import prune
from medialedit.core.medial.skeleton import build_skeleton
from medialedit.core.output.jsondoc import figure_json, skeleton_json
from medialedit.core.output.svg import SvgDocument
from medialedit.core.shape.figure import figure_rings


def _eps(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, not {text}")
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
    p.add_argument("--svg", metavar="OUT", help="write an SVG picture of the figure and skeleton to OUT")
    add_mask_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    timer = Timer()
    source, _mask, boundary = load_figure(args, timer=timer)
    figure = boundary.figure
    sk = build_skeleton(figure)
    timer.stages["voronoi"] = sk.timings.get("voronoi", 0.0) * 1000.0
    timer.stages["graph"] = sk.timings.get("graph", 0.0) * 1000.0
    keep = None
    if args.prune is not None:
        with timer.stage("prune"):
            keep = prune(sk, args.prune)
    rings = figure_rings(figure)
    with timer.stage("write"):
        if args.json:
            doc = {
                "image": {"width": source.width, "height": source.height},
                "figure": figure_json(
                    figure, dropped_pixels=boundary.dropped_pixels, filled_pixels=boundary.filled_pixels
                ),
                "skeleton": skeleton_json(sk),
            }
            if keep is not None:
                doc["pruned"] = skeleton_json(sk, keep)
            write_json(args.json, doc)
        if args.svg:
            svg = SvgDocument(source.width, source.height, background="white")
            svg.add_rings(rings, fill="#4a90d9", fill_opacity=0.25, stroke="#2c3e50", stroke_width=0.4)
            full = [sk.edge_points(e)[:, :2] for e in range(sk.n_edges)]
            shown = full if keep is None else [full[e] for e in np.flatnonzero(keep)]
            if keep is not None:
                svg.add_polylines(full, stroke="#c0392b", stroke_opacity=0.3, stroke_width=0.3)
            svg.add_polylines(shown, stroke="#c0392b", stroke_width=0.8, stroke_linecap="round")
            svg.write(args.svg)
    ends = int(np.count_nonzero(sk.node_degree == 1))
    branch = int(np.count_nonzero(sk.node_degree >= 3))
    out = [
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
        out.append(f"pruned (eps {args.prune:g} px): {int(keep.sum())} of {sk.n_edges} edges kept")
    print("\n".join(out))
    if boundary.dropped_pixels or boundary.filled_pixels:
        print_dropped(boundary)
    timer.print()
    return 0
