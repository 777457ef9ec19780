"""``python -m benchmarks [--quick] [--repeats N] [--only NAME] [--out PATH]``: write benchmarks/RESULTS.md.

Runs every ``benchmarks/bench_*.py`` section in one process, so that our times and scikit-image's are measured
side by side on the same machine at the same moment.
"""

from __future__ import annotations

import argparse
import datetime
import importlib
import pkgutil
import re
import sys
from pathlib import Path

from benchmarks.harness import Context, machine_description
from medialedit.core.files import write_text_atomic

ORDER = ["bench_boundary", "bench_skeleton", "bench_deform", "bench_gui", "bench_memory"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__)
    parser.add_argument("--quick", action="store_true", help="scales 1x and 2x only, 3 repeats")
    parser.add_argument("--repeats", type=int, default=None, help="runs per median (default 5, quick 3)")
    parser.add_argument("--only", action="append", default=[], help="run only these sections (e.g. boundary)")
    parser.add_argument("--out", default=str(Path(__file__).with_name("RESULTS.md")))
    args = parser.parse_args(argv)
    ctx = Context(
        repeats=args.repeats or (3 if args.quick else 5),
        scales=(1, 2) if args.quick else (1, 2, 4, 8),
        quick=args.quick,
    )
    package = importlib.import_module("benchmarks")
    found = {m.name for m in pkgutil.iter_modules(package.__path__) if m.name.startswith("bench_")}
    # the stages in the order data flows through them, then anything else
    names = [n for n in ORDER if n in found] + sorted(found - set(ORDER))
    lines = [
        "# Benchmark results",
        "",
        f"Written by `python -m benchmarks{' --quick' if args.quick else ''}` on "
        f"{datetime.date.today().isoformat()}.",
        f"Machine: {machine_description()}.",
        f"Times are medians of {ctx.repeats} runs, in milliseconds; ratios are measured side by side in one run.",
        "",
    ]
    for name in names:
        short = name.removeprefix("bench_")
        if args.only and short not in args.only:
            continue
        print(f"running {short} ...", file=sys.stderr, flush=True)
        module = importlib.import_module(f"benchmarks.{name}")
        lines += module.run(ctx)
        lines.append("")
    lines[6:6] = _targets_at_a_glance(lines)
    write_text_atomic(args.out, "\n".join(lines))
    print("\n".join(lines))
    return 0


def _targets_at_a_glance(lines: list[str]) -> list[str]:
    """The sections' target lines (those saying met or NOT met), gathered at the top of the report."""
    picked = [ln.strip().lstrip("- ").strip() for ln in lines if "target" in ln.lower() and re.search(r"\bmet\b", ln)]
    if not picked:
        return []
    return ["## Targets at a glance", "", *[f"- {ln}" for ln in picked], ""]


if __name__ == "__main__":
    raise SystemExit(main())
