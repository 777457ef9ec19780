"""Shared pieces of the benchmarks: the horse at several scales, median timing, the machine's description.

Each module ``benchmarks/bench_*.py`` defines ``run(ctx: Context) -> list[str]``: markdown lines of one section
of ``benchmarks/RESULTS.md``. Times are medians of ``ctx.repeats`` runs, in milliseconds.
"""

from __future__ import annotations

import os
import platform
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache

import numpy as np

SCALES = (1, 2, 4, 8)


@cache
def horse_mask(scale: int = 1) -> np.ndarray:
    """``skimage.data.horse()`` as a figure mask (True = horse), nearest-neighbour upscaled by ``scale``."""
    from skimage import data

    mask = ~data.horse().astype(bool)
    if scale > 1:
        mask = np.repeat(np.repeat(mask, scale, axis=0), scale, axis=1)
    return mask


def median_ms(fn: Callable[[], object], repeats: int, warmup: int = 1) -> float:
    """Median wall time of ``fn()`` over ``repeats`` runs after ``warmup`` runs, in milliseconds."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1000.0)
    return float(np.median(times))


def machine_description() -> str:
    """One line about the machine the figures were measured on."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return (
        f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, numpy {np.__version__}, "
        f"{platform.system()} {platform.release()}"
    )


@dataclass
class Context:
    """What every benchmark section gets: how many repeats, which scales, and a place to share results."""

    repeats: int = 5
    scales: tuple[int, ...] = SCALES
    quick: bool = False
    shared: dict = field(default_factory=dict)

    def mask(self, scale: int) -> np.ndarray:
        return horse_mask(scale)


def verdict(value: float, target: float, *, at_most: bool = True) -> str:
    """'met' or 'NOT met' for a figure against its target."""
    ok = value <= target if at_most else value >= target
    return "met" if ok else "NOT met"


def table(header: list[str], rows: list[list[object]]) -> list[str]:
    """A markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for row in rows:
        lines.append("| " + " | ".join(_fmt(v) for v in row) + " |")
    return lines


def _fmt(v: object) -> str:
    if isinstance(v, float):
        return f"{v:.3g}" if abs(v) < 100 else f"{v:.0f}"
    return str(v)
