"""``medialedit replay SESSION.json -o OUT.png [--svg OUT] [--json OUT] [--gif OUT]``: replay a saved session.

The session (written by ``medialedit deform --session`` or the editor) names its source image (checked by its
SHA-256) or holds a drawn polygon, its mask options and its operations (rotations, bends, reaches); they are
replayed in order and the result is written as ``deform`` writes it. Session files are read up to
:data:`~medialedit.core.edit.session.MAX_SESSION_BYTES` (64 MiB). No output may be the session or its image.
"""

from __future__ import annotations

import argparse

from medialedit.cli.common import (
    Timer,
    add_document_outputs,
    add_max_pixels,
    document_outputs,
    outputs,
    report_document,
    summary_stream,
    write_document_outputs,
)
from medialedit.core.edit import EditDocument


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``replay`` subcommand."""
    r = subparsers.add_parser(
        "replay",
        help="replay a saved session and write the result",
        description="Load SESSION (written by 'deform --session' or the editor), replay it, write the result.",
    )
    r.add_argument("session_file", metavar="SESSION.json", help="the session file")
    add_document_outputs(r)
    add_max_pixels(r)
    r.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``medialedit replay``; returns the exit status."""
    timer = Timer()
    named = document_outputs(args)
    with outputs(named, inputs=[args.session_file]) as tx:
        with timer.stage("replay"):
            doc = EditDocument.load_session(args.session_file, max_pixels=args.max_pixels)
        tx.add_input(doc.source.path if doc.source is not None else None)
        write_document_outputs(doc, args, timer)
    out = summary_stream(named)
    report_document(doc, out)
    timer.print(out)
    return 0
