"""Pieces shared by the subcommands: the mask options, loading an image as a figure, the outputs, timings.

A subcommand module typically does::

    def register(subparsers):
        p = subparsers.add_parser("mycommand", help="...")
        p.add_argument("image")
        p.add_argument("--json", metavar="OUT")
        add_mask_options(p)
        p.set_defaults(func=_run)

    def _run(args):
        timer = Timer()
        named = {"--json": args.json}
        with outputs(named, inputs=[args.image]):        # every output checked now, before any work
            source, mask, boundary = load_figure(args, timer=timer)
            export_figure_json(args.json, {...})         # staged; all renamed into place when the block ends
        summary_stream(named).write(...)
        return 0

Everything raises :class:`~medialedit.core.errors.MedialEditError` for bad input; the dispatcher in
:mod:`medialedit.cli` turns it into one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from typing import TYPE_CHECKING, TextIO

import numpy as np

from medialedit.core.errors import MedialEditError, shorten
from medialedit.core.files import STDOUT, Transaction, transaction
from medialedit.core.raster import MAX_PIXELS, Boundary, MaskOptions, SourceImage, read_image, trace_boundary
from medialedit.core.raster.objects import ObjectReport

if TYPE_CHECKING:
    from medialedit.core.edit import EditDocument


def add_mask_options(parser: argparse.ArgumentParser) -> None:
    """Add ``--threshold``, ``--invert``, ``--ignore-alpha``, ``--min-speck`` and ``--max-pixels`` (see
    :func:`medialedit.core.raster.image.figure_mask` and :func:`~medialedit.core.raster.image.read_image`)."""
    group = parser.add_argument_group("mask options")
    group.add_argument(
        "--threshold",
        type=_unit_float,
        default=None,
        metavar="T",
        help="threshold in [0, 1] on the grey value, the colour distance from the background, or the alpha "
        "(default: Otsu's; alpha 0.5)",
    )
    group.add_argument("--invert", action="store_true", help="swap figure and background")
    group.add_argument(
        "--ignore-alpha",
        action="store_true",
        help="mask the grey or colour values even when the image has an alpha channel",
    )
    group.add_argument(
        "--min-speck",
        type=_non_negative_int,
        default=0,
        metavar="N",
        help="remove figure specks and fill pinholes of fewer than N pixels (default 0: keep everything); "
        "the specks left out are reported",
    )
    group.add_argument(
        "--object",
        type=_point,
        default=None,
        metavar="X,Y",
        help="edit only the object (connected component) holding the pixel (X, Y), or nearest to it; the "
        "other objects stay as they are (default: every component)",
    )
    add_max_pixels(group)


def add_max_pixels(parser: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """Add ``--max-pixels N``, the limit on an image's (or a drawn canvas's) width x height."""
    parser.add_argument(
        "--max-pixels",
        type=_positive_int,
        default=MAX_PIXELS,
        metavar="N",
        help=f"refuse images (and drawn canvases) of more than N pixels (default {MAX_PIXELS:,})",
    )


def mask_options(args: argparse.Namespace) -> MaskOptions:
    """The :class:`MaskOptions` given on the command line (see :func:`add_mask_options`)."""
    return MaskOptions(
        threshold=getattr(args, "threshold", None),
        invert=bool(getattr(args, "invert", False)),
        min_speck=int(getattr(args, "min_speck", 0) or 0),
        ignore_alpha=bool(getattr(args, "ignore_alpha", False)),
        pick=getattr(args, "object", None),
    )


def load_figure(
    args: argparse.Namespace, *, path: str | None = None, timer: Timer | None = None
) -> tuple[SourceImage, np.ndarray, Boundary]:
    """Read ``path`` (default ``args.image``), mask it with the mask options and trace its boundary.

    Returns the image, the mask (H, W) bool and the :class:`Boundary`. When a ``timer`` is given, the
    stages are timed as "read", "mask" and "boundary". Raises ``ImageError`` / ``FigureError``.
    """
    timer = timer or Timer()
    with timer.stage("read"):
        source = read_image(path or args.image, max_pixels=getattr(args, "max_pixels", MAX_PIXELS))
    with timer.stage("mask"):
        mask, report = mask_options(args).apply_report(source)
    with timer.stage("boundary"):
        boundary = trace_boundary(mask)
    if report.components is None:
        report = dataclasses.replace(report, components=int(boundary.components))
    args.objects = report  # for object_notes
    return source, mask, boundary


def object_notes(report: ObjectReport | None) -> list[str]:
    """The summary lines about objects: specks left out, the object picked, or a hint about picking one when
    the mask holds many (see :class:`~medialedit.core.raster.objects.ObjectReport`)."""
    return [] if report is None else report.lines()


#: What the user is told about dropped and filled pixels (see :class:`~medialedit.core.raster.boundary.Boundary`):
#: the one wording, used by every subcommand.
DROPPED_ADVICE = (
    "parts of zero width: isolated pixels and straight one-pixel lines; upsample the image to keep them"
)
FILLED_NOTE = (
    "one-pixel pinholes and straight cracks of the background, or the smallest holes beyond the 1000 a figure "
    "keeps: inside the figure now"
)


def pixel_notes(dropped: int, filled: int, *, always: bool = False) -> list[str]:
    """The summary lines about pixels left out of or filled into the figure (never silent).

    Parameters
    ----------
    dropped, filled : int
        The counts of :class:`~medialedit.core.raster.boundary.Boundary` (or of an edit document).
    always : bool
        Also give the "dropped pixels: 0" line (the boundary summary lists it always).

    Returns
    -------
    list of str
        ``dropped pixels: N (advice)`` and ``filled pixels: N (note)``, each when its count is positive.
    """
    lines = []
    if dropped or always:
        lines.append(f"dropped pixels: {dropped}" + (f" ({DROPPED_ADVICE})" if dropped else ""))
    if filled:
        lines.append(f"filled pixels: {filled} ({FILLED_NOTE})")
    return lines


def print_dropped(boundary: Boundary, out: TextIO | None = None) -> None:
    """Write :func:`pixel_notes` of ``boundary`` to ``out`` (default stdout), one line each."""
    for line in pixel_notes(boundary.dropped_pixels, boundary.filled_pixels):
        (out or sys.stdout).write(line + "\n")


#: Outputs that are binary data, never written to a terminal.
_BINARY = ("-o", "--output", "--gif", "--png")


@contextmanager
def outputs(named: Mapping[str, str | None], *, inputs: Iterable[str | None] = ()) -> Iterator[Transaction]:
    """Check every output named on the command line now, then write them all or none when the block ends.

    Every write inside the block (the core's exports, sessions) joins the transaction (see
    :func:`medialedit.core.files.transaction`): the files appear together when the block ends, and nothing
    new is left when it raises. ``-`` means standard output, written after the files.

    Parameters
    ----------
    named : mapping
        Option (``"--json"``) to the path given, ``None`` when not given.
    inputs : iterable of str
        The command's input files, which no output may be.

    Yields
    ------
    Transaction
        The transaction (add inputs found later with :meth:`~medialedit.core.files.Transaction.add_input`).

    Raises
    ------
    MedialEditError
        For a refused output (see :mod:`medialedit.core.files`) or binary data bound for a terminal.
    """
    with transaction([p for p in inputs if p is not None], stdout=STDOUT) as tx:
        for label, path in named.items():
            if path is None:
                continue
            if path == STDOUT and label in _BINARY and _is_terminal(sys.stdout):
                raise MedialEditError(f"{label} -: binary data is not written to a terminal; redirect it")
            tx.reserve(path, label)
        yield tx


def summary_stream(named: Mapping[str, str | None]) -> TextIO:
    """Where the summary goes: stderr when one of the outputs ``named`` (as for :func:`outputs`) goes to
    standard output, so that it can be piped; stdout otherwise."""
    return sys.stderr if any(path == STDOUT for path in named.values()) else sys.stdout


def _is_terminal(stream: TextIO) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


def add_document_outputs(p: argparse.ArgumentParser) -> None:
    """Add the outputs of ``deform`` and ``replay``: ``-o``, ``--svg``, ``--json``, ``--gif`` and the PNG's
    options ``--antialias`` and ``--background``."""
    p.add_argument("-o", "--output", required=True, metavar="OUT.png", help="the deformed image (PNG; '-' for stdout)")
    p.add_argument("--svg", metavar="OUT", help="also write an SVG of the figure and its pruned skeleton")
    p.add_argument("--json", metavar="OUT", help="also write the skeleton document of the final figure")
    p.add_argument("--gif", metavar="OUT", help="also write an animated GIF of the rotations")
    p.add_argument("--antialias", action="store_true", help="antialiased edges in the PNG")
    p.add_argument(
        "--background",
        choices=("auto", "border", "inpaint"),
        default="auto",
        help="fill where a colour object no longer covers: the border colour, inpainting from around, or "
        "auto (default: the border colour when the border is plain, else inpainting)",
    )


def document_outputs(args: argparse.Namespace) -> dict[str, str | None]:
    """The outputs of :func:`add_document_outputs` (and ``--session`` when the subcommand has it), by option."""
    named = {"-o": args.output, "--svg": args.svg, "--json": args.json, "--gif": args.gif}
    if hasattr(args, "session"):
        named["--session"] = args.session
    return named


def write_document_outputs(doc: EditDocument, args: argparse.Namespace, timer: Timer) -> None:
    """Export ``doc`` to the outputs of :func:`add_document_outputs` (inside :func:`outputs`: all or none)."""
    from medialedit.core.output import export_gif, export_json, export_png, export_svg

    with timer.stage("write"):
        export_png(doc, args.output, antialias=args.antialias, background=args.background)
        if args.svg:
            export_svg(doc, args.svg, full=True)
        if args.json:
            export_json(doc, args.json)
        if args.gif:
            export_gif(doc, args.gif)


def report_document(doc: EditDocument, out: TextIO) -> None:
    """The summary of an edited document: rotations, figure, skeleton, and :func:`pixel_notes`."""
    figure = doc.figure
    parts = getattr(figure, "geoms", [figure])
    lines = [
        f"rotations: {len(doc.operations)}; figure: {len(parts)} component(s), area {figure.area:.1f} px^2; "
        f"skeleton: {len(doc.skeleton.nodes)} vertices, {len(doc.skeleton.edge_nodes)} edges",
        *pixel_notes(doc.dropped_pixels, doc.filled_pixels),
        *object_notes(getattr(doc, "objects", None)),
    ]
    out.write("\n".join(lines) + "\n")


class Timer:
    """Wall-clock times of named stages, in milliseconds, in the order they ran."""

    def __init__(self) -> None:
        self.stages: dict[str, float] = {}
        self._t0 = time.perf_counter()

    @contextmanager
    def stage(self, name: str) -> Iterator[None]:
        t0 = time.perf_counter()
        try:
            yield
        finally:
            self.stages[name] = self.stages.get(name, 0.0) + (time.perf_counter() - t0) * 1000.0

    @property
    def total_ms(self) -> float:
        return (time.perf_counter() - self._t0) * 1000.0

    def line(self) -> str:
        """``time: 12.3 ms (read 1.0, mask 2.0, boundary 9.3)``."""
        parts = ", ".join(f"{k} {_ms(v)}" for k, v in self.stages.items())
        return f"time: {_ms(self.total_ms)} ms" + (f" ({parts})" if parts else "")

    def print(self, out: TextIO | None = None) -> None:
        (out or sys.stdout).write(self.line() + "\n")


def _ms(v: float) -> str:
    return f"{v:.1f}" if v < 100 else f"{v:.0f}"


def _point(text: str) -> tuple[float, float]:
    parts = text.split(",")
    try:
        x, y = (float(v) for v in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"wants X,Y (two numbers), got {text!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise argparse.ArgumentTypeError(f"wants finite numbers, got {text!r}")
    return (x, y)


def _unit_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {shorten(text)}") from None
    if not (math.isfinite(value) and 0.0 <= value <= 1.0):
        raise argparse.ArgumentTypeError(f"must lie in [0, 1], not {shorten(text)}")
    return value


def _non_negative_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {shorten(text)}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, not {shorten(text)}")
    return value


def _positive_int(text: str) -> int:
    try:
        value = int(text.replace("_", "").replace(",", ""))
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {shorten(text)}") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, not {shorten(text)}")
    return value
