"""``medialedit deform IMAGE --rotate X,Y,TX,TY,DEG [--rotate ...] -o OUT.png [--svg OUT] [--json OUT] [--gif OUT]
[--session OUT]``: rotations at joints, headless.

Each ``--rotate`` snaps the joint near (X, Y) and turns the side holding the skeleton point nearest (TX, TY) by
DEG degrees (counter-clockwise on screen), in order, rebuilding the skeleton in between. Coordinates are pixels,
x = column, y = row. Refusals (joint too far from the skeleton, joint on a loop around a hole, bad numbers, a
refused output) exit with status 2 and one line on stderr, and write nothing. ``medialedit replay`` (in
:mod:`medialedit.cli.replay`) replays the session saved with ``--session``.
"""

from __future__ import annotations

import argparse
import math

from medialedit.cli.common import (
    Timer,
    add_document_outputs,
    add_mask_options,
    document_outputs,
    mask_options,
    outputs,
    report_document,
    summary_stream,
    write_document_outputs,
)
from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.errors import DeformationError, MedialEditError, shorten


def parse_rotation(text: str) -> Rotation:
    """``X,Y,TX,TY,DEG`` as a :class:`Rotation`; raises :class:`DeformationError` with a one-line message."""
    parts = [p.strip() for p in str(text).split(",")]
    if len(parts) != 5:
        raise DeformationError(f"--rotate wants X,Y,TX,TY,DEG (five numbers), got {shorten(text)}")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise DeformationError(f"--rotate wants five numbers X,Y,TX,TY,DEG, got {shorten(text)}") from None
    if not all(math.isfinite(v) for v in values):
        raise DeformationError(f"--rotate wants finite numbers, got {shorten(text)}")
    return Rotation(*values)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``deform`` subcommand."""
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
    add_document_outputs(p)
    add_mask_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``medialedit deform``; returns the exit status."""
    rotations = [parse_rotation(text) for text in args.rotate]
    if not rotations:
        raise DeformationError("give at least one --rotate X,Y,TX,TY,DEG")
    timer = Timer()
    named = document_outputs(args)
    with outputs(named, inputs=[args.image]):
        with timer.stage("open"):
            doc = EditDocument.from_image(args.image, mask_options(args), max_pixels=args.max_pixels)
        for i, rotation in enumerate(rotations):
            with timer.stage("rotate"):
                try:
                    doc.apply(rotation)
                except MedialEditError as err:
                    raise type(err)(f"--rotate {i + 1} ({shorten(args.rotate[i])}): {err}") from None
        if args.session:
            doc.save_session(args.session)
        write_document_outputs(doc, args, timer)
    out = summary_stream(named)
    report_document(doc, out)
    timer.print(out)
    return 0
