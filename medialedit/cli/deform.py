"""``medialedit deform`` and ``medialedit replay``: rotations at joints, headless.

``medialedit deform IMAGE --rotate X,Y,TX,TY,DEG [--rotate ...] -o OUT.png [--svg OUT] [--json OUT]
[--session OUT]``: each ``--rotate`` snaps the joint near (X, Y), turns the side holding the skeleton point
nearest (TX, TY) by DEG degrees (counter-clockwise on screen), in order, rebuilding the skeleton in between.
``medialedit replay SESSION.json -o OUT.png`` replays a saved session. Coordinates are pixels, x = column,
y = row. Refusals (joint too far from the skeleton, joint on a loop around a hole, bad numbers) exit with
status 2 and one line on stderr.
"""

from __future__ import annotations

import argparse
import math
import sys

from medialedit.cli.common import Timer, add_mask_options, mask_options
from medialedit.core.edit.document import EditDocument, Rotation
from medialedit.core.errors import DeformationError, MedialEditError
from medialedit.core.output.export import export_gif, export_json, export_png, export_svg


def parse_rotation(text: str) -> Rotation:
    """``X,Y,TX,TY,DEG`` as a :class:`Rotation`; raises :class:`DeformationError` with a one-line message."""
    parts = [p.strip() for p in str(text).split(",")]
    if len(parts) != 5:
        raise DeformationError(f"--rotate wants X,Y,TX,TY,DEG (five numbers), got {text!r}")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise DeformationError(f"--rotate wants five numbers X,Y,TX,TY,DEG, got {text!r}") from None
    if not all(math.isfinite(v) for v in values):
        raise DeformationError(f"--rotate wants finite numbers, got {text!r}")
    return Rotation(*values)


def _add_outputs(p: argparse.ArgumentParser) -> None:
    p.add_argument("-o", "--output", required=True, metavar="OUT.png", help="the deformed image (PNG)")
    p.add_argument("--svg", metavar="OUT", help="also write an SVG of the figure and its pruned skeleton")
    p.add_argument("--json", metavar="OUT", help="also write the skeleton document of the final figure")
    p.add_argument("--gif", metavar="OUT", help="also write an animated GIF of the rotations")
    p.add_argument("--antialias", action="store_true", help="antialiased edges in the PNG")
    p.add_argument(
        "--background",
        choices=("border", "inpaint"),
        default="border",
        help="fill where a colour object no longer covers: the border colour (default) or inpainting",
    )


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``deform`` and ``replay`` subcommands."""
    p = subparsers.add_parser(
        "deform",
        help="turn parts of the figure in an image at joints of its skeleton",
        description="Turn parts of the figure in IMAGE around joints of its skeleton, one --rotate after "
        "another, and write the result.",
    )
    p.add_argument("image", metavar="IMAGE", help="PNG, JPEG, BMP, TIFF or GIF file")
    p.add_argument(
        "--rotate",
        action="append",
        default=[],
        metavar="X,Y,TX,TY,DEG",
        help="joint near (X, Y), the part holding the skeleton point nearest (TX, TY), angle in degrees "
        "(counter-clockwise on screen); repeat for more rotations, applied in order",
    )
    p.add_argument("--session", metavar="OUT", help="also save the session (JSON) to replay it later")
    _add_outputs(p)
    add_mask_options(p)
    p.set_defaults(func=run_deform)

    r = subparsers.add_parser(
        "replay",
        help="replay a saved session and write the result",
        description="Load SESSION (written by 'deform --session' or the editor), replay it, write the result.",
    )
    r.add_argument("session_file", metavar="SESSION.json", help="the session file")
    _add_outputs(r)
    r.set_defaults(func=run_replay)


def _write_outputs(doc: EditDocument, args: argparse.Namespace, timer: Timer) -> None:
    with timer.stage("write"):
        export_png(doc, args.output, antialias=args.antialias, background=args.background)
        if args.svg:
            export_svg(doc, args.svg, full=True)
        if args.json:
            export_json(doc, args.json)
        if args.gif:
            export_gif(doc, args.gif)


def run_deform(args: argparse.Namespace) -> int:
    rotations = [parse_rotation(text) for text in args.rotate]
    if not rotations:
        raise DeformationError("give at least one --rotate X,Y,TX,TY,DEG")
    timer = Timer()
    with timer.stage("open"):
        doc = EditDocument.from_image(args.image, mask_options(args), max_pixels=args.max_pixels)
    for i, rotation in enumerate(rotations):
        with timer.stage("rotate"):
            try:
                doc.apply(rotation)
            except MedialEditError as err:
                raise type(err)(f"--rotate {i + 1} ({args.rotate[i]}): {err}") from None
    _report(doc)
    if args.session:
        doc.save_session(args.session)
    _write_outputs(doc, args, timer)
    timer.print()
    return 0


def run_replay(args: argparse.Namespace) -> int:
    timer = Timer()
    with timer.stage("replay"):
        doc = EditDocument.load_session(args.session_file)
    _report(doc)
    _write_outputs(doc, args, timer)
    timer.print()
    return 0


def _report(doc: EditDocument) -> None:
    figure = doc.figure
    parts = getattr(figure, "geoms", [figure])
    sys.stdout.write(
        f"rotations: {len(doc.operations)}; figure: {len(parts)} component(s), area {figure.area:.1f} px^2; "
        f"skeleton: {len(doc.skeleton.nodes)} vertices, {len(doc.skeleton.edge_nodes)} edges\n"
    )
    if doc.dropped_pixels:
        sys.stdout.write(
            f"dropped pixels: {doc.dropped_pixels} (parts of zero width; upsample the image to keep them)\n"
        )
    if doc.filled_pixels:
        sys.stdout.write(f"filled pixels: {doc.filled_pixels} (one-pixel pinholes and cracks of the background)\n")
