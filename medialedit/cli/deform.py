"""``medialedit deform IMAGE --rotate X,Y,TX,TY,DEG [--bend X,Y,EX,EY,DEG] [--reach X1,Y1,X2,Y2,TX,TY] ...
-o OUT.png [--svg OUT] [--json OUT] [--gif OUT] [--session OUT]``: rotations, bends and reaches, headless.

Each ``--rotate`` snaps the joint near (X, Y) and turns the side holding the skeleton point nearest (TX, TY) by
DEG degrees (counter-clockwise on screen); each ``--bend`` bends the skeleton from the joint near (X, Y) to the
point nearest (EX, EY) further along the branch by DEG degrees in all, as a chain of short links (an optional
sixth number is the number of links); each ``--reach`` turns the joints near (X1, Y1) and (X2, Y2) so that the
limb's end meets (TX, TY). All of them are applied in the order given, rebuilding the skeleton in between.
Coordinates are pixels, x = column, y = row. Refusals (joint too far from the skeleton, joint on a loop around a
hole, an end point not beyond the joint, bad numbers, a refused output) exit with status 2 and one line on stderr,
and write nothing. ``medialedit replay`` (in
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
from medialedit.core.edit import Bend, EditDocument, Reach, Rotation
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


def _numbers(option: str, form: str, text: str, counts: tuple[int, ...]) -> list[float]:
    """The comma-separated finite numbers of an option's value; one line naming the form otherwise."""
    parts = [p.strip() for p in str(text).split(",")]
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(parts) not in counts or len(values) != len(parts):
        raise DeformationError(f"{option} wants {form} ({' or '.join(map(str, counts))} numbers), got {shorten(text)}")
    if not all(math.isfinite(v) for v in values):
        raise DeformationError(f"{option} wants finite numbers, got {shorten(text)}")
    return values


def parse_bend(text: str) -> Bend:
    """``X,Y,EX,EY,DEG[,K]`` as a :class:`Bend`; raises :class:`DeformationError` with a one-line message."""
    values = _numbers("--bend", "X,Y,EX,EY,DEG[,K]", text, (5, 6))
    if len(values) == 6 and values[5] != int(values[5]):
        raise DeformationError(f"--bend wants a whole number of links K, got {shorten(text)}")
    return Bend(*values[:5], k=int(values[5]) if len(values) == 6 else None)


def parse_reach(text: str) -> Reach:
    """``X1,Y1,X2,Y2,TX,TY`` as a :class:`Reach`; raises :class:`DeformationError` with a one-line message."""
    return Reach(*_numbers("--reach", "X1,Y1,X2,Y2,TX,TY", text, (6,)))


class _InOrder(argparse.Action):
    """``append``, and also the (option, value) pairs of every such option in the order given."""

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, [*(getattr(namespace, self.dest, None) or []), values])
        option = f"--{self.dest}"  # not option_string: argparse takes abbreviations (--rot)
        namespace.in_order = [*(getattr(namespace, "in_order", None) or []), (option, values)]


PARSERS = {"--rotate": parse_rotation, "--bend": parse_bend, "--reach": parse_reach}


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
        action=_InOrder,
        default=[],
        metavar="X,Y,TX,TY,DEG",
        help="joint near (X, Y), the part holding the skeleton point nearest (TX, TY), angle in degrees "
        "(counter-clockwise on screen); repeat for more rotations, applied in order",
    )
    p.add_argument(
        "--bend",
        action=_InOrder,
        default=[],
        metavar="X,Y,EX,EY,DEG[,K]",
        help="bend smoothly along the skeleton from the joint near (X, Y) to the point nearest (EX, EY) further "
        "along the same branch, by DEG degrees in all (K links, default: at least 8, no turn above 5 degrees); "
        "applied in order with --rotate and --reach",
    )
    p.add_argument(
        "--reach",
        action=_InOrder,
        default=[],
        metavar="X1,Y1,X2,Y2,TX,TY",
        help="turn the joints near (X1, Y1) and (X2, Y2) on one branch so that the limb's end meets (TX, TY) "
        "(straight towards it when out of reach); applied in order with --rotate and --bend",
    )
    p.set_defaults(in_order=[])
    p.add_argument("--session", metavar="OUT", help="also save the session (JSON) to replay it later")
    add_document_outputs(p)
    add_mask_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``medialedit deform``; returns the exit status."""
    given = list(args.in_order)
    count: dict[str, int] = {}
    labels = []
    for option, _text in given:
        count[option] = count.get(option, 0) + 1
        labels.append(f"{option} {count[option]}")
    rotations = [PARSERS[option](text) for option, text in given]
    if not rotations:
        raise DeformationError("give at least one --rotate X,Y,TX,TY,DEG, --bend X,Y,EX,EY,DEG or --reach "
                               "X1,Y1,X2,Y2,TX,TY")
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
                    raise type(err)(f"{labels[i]} ({shorten(given[i][1])}): {err}") from None
        if args.session:
            doc.save_session(args.session)
        write_document_outputs(doc, args, timer)
    out = summary_stream(named)
    report_document(doc, out)
    timer.print(out)
    return 0
