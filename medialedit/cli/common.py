"""Pieces shared by the subcommands: the mask options, loading an image as a figure, writers and timings.

A subcommand module typically does::

    def register(subparsers):
        p = subparsers.add_parser("mycommand", help="...")
        p.add_argument("image")
        add_mask_options(p)
        p.set_defaults(func=_run)

    def _run(args):
        timer = Timer()
        source, mask, boundary = load_figure(args, timer=timer)
        ...
        write_json(args.json, {...})
        timer.print()
        return 0

Everything raises :class:`~medialedit.core.errors.MedialEditError` for bad input; the dispatcher in
:mod:`medialedit.cli` turns it into one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

import numpy as np

from medialedit.core.files import write_text_atomic
from medialedit.core.raster.boundary import Boundary, trace_boundary
from medialedit.core.raster.image import MAX_PIXELS, MaskOptions, SourceImage, read_image


def add_mask_options(parser: argparse.ArgumentParser) -> None:
    """Add ``--threshold``, ``--invert``, ``--min-speck`` and ``--max-pixels`` (see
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
        "--min-speck",
        type=_non_negative_int,
        default=0,
        metavar="N",
        help="remove figure specks and fill pinholes of fewer than N pixels (default 0: keep everything)",
    )
    group.add_argument(
        "--max-pixels",
        type=_positive_int,
        default=MAX_PIXELS,
        metavar="N",
        help=f"refuse images of more than N pixels (default {MAX_PIXELS:,})",
    )


def mask_options(args: argparse.Namespace) -> MaskOptions:
    """The :class:`MaskOptions` given on the command line (see :func:`add_mask_options`)."""
    return MaskOptions(
        threshold=getattr(args, "threshold", None),
        invert=bool(getattr(args, "invert", False)),
        min_speck=int(getattr(args, "min_speck", 0) or 0),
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
        mask = mask_options(args).apply(source)
    with timer.stage("boundary"):
        boundary = trace_boundary(mask)
    return source, mask, boundary


#: What the user is told about dropped and filled pixels (see :class:`~medialedit.core.raster.boundary.Boundary`).
DROPPED_ADVICE = (
    "parts of zero width: isolated pixels and straight one-pixel lines; upsample the image to keep them"
)
FILLED_NOTE = "one-pixel pinholes and straight cracks of the background, inside the figure now"


def print_dropped(boundary: Boundary, out: TextIO | None = None) -> None:
    """Tell the user, on one line each, about pixels left out of or filled into the figure (never silent;
    prints nothing when there are none)."""
    out = out or sys.stdout
    if boundary.dropped_pixels:
        out.write(f"dropped pixels: {boundary.dropped_pixels} ({DROPPED_ADVICE})\n")
    if boundary.filled_pixels:
        out.write(f"filled pixels: {boundary.filled_pixels} ({FILLED_NOTE})\n")


def to_jsonable(value: object) -> object:
    """``value`` with numpy scalars and arrays turned into plain Python numbers and lists (integral floats
    stay floats; NaN and infinities are refused by :func:`write_json`)."""
    if isinstance(value, dict):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return to_jsonable(value.tolist())
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def write_json(path: str, data: object) -> None:
    """Write ``data`` (numpy values allowed) as JSON to ``path`` atomically; ``-`` writes to stdout."""
    text = json.dumps(to_jsonable(data), allow_nan=False, separators=(",", ":")) + "\n"
    if path == "-":
        sys.stdout.write(text)
    else:
        write_text_atomic(path, text)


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


def _unit_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(value) and 0.0 <= value <= 1.0):
        raise argparse.ArgumentTypeError(f"must lie in [0, 1], not {text}")
    return value


def _non_negative_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, not {text}")
    return value


def _positive_int(text: str) -> int:
    try:
        value = int(text.replace("_", "").replace(",", ""))
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, not {text}")
    return value
