"""Skeleton stage: image to exact skeleton (boundary + Voronoi + graph) on the horse at several scales.

Measured side by side in one run: each stage, ``skimage.morphology.medial_axis`` on the same mask, and the bare
``pyvoronoi`` run on the same segments (adding them, ``Construct()``, and reading its vertices, edges and cells
back as Python objects: the floor the Voronoi stage stands on).

Targets (issue 3): image to skeleton >= 10x faster than ``medial_axis`` at 2 MP (the horse at 4x) and >= 30x at
8 MP (8x); the Voronoi-and-graph stage within 3x of the bare run; total time from 1x to 8x growing no more than
12-fold.
"""

from __future__ import annotations

import time

import numpy as np
import pyvoronoi

from benchmarks.harness import Context, median_ms, table, verdict
from medialedit.core.medial import build_skeleton, prepare_input, voronoi_diagram
from medialedit.core.raster import trace_boundary

SPEEDUP_TARGETS = {4: 10.0, 8: 30.0}
BARE_TARGET = 3.0
GROWTH_TARGET = 12.0


def _bare(a: np.ndarray, b: np.ndarray) -> None:
    pv = pyvoronoi.Pyvoronoi(1)
    for s in np.hstack([a, b]).reshape(-1, 2, 2).tolist():
        pv.AddSegment(s)
    pv.Construct()
    pv.GetVertices()
    pv.GetEdges()
    pv.GetCells()


def _interleaved(fns: dict, repeats: int) -> dict[str, float]:
    """Median ms of each function, run in turn within every repeat (after one warm-up round), so that the
    ratios between them see the same machine load."""
    for fn in fns.values():
        fn()
    times: dict[str, list[float]] = {k: [] for k in fns}
    for _ in range(max(1, repeats)):
        for k, fn in fns.items():
            t0 = time.perf_counter()
            fn()
            times[k].append((time.perf_counter() - t0) * 1000.0)
    return {k: float(np.median(v)) for k, v in times.items()}


def _repeats(ctx: Context, scale: int) -> tuple[int, int]:
    """(repeats, warm-up runs) for scikit-image, which takes seconds at the large scales."""
    if scale >= 8:
        return 1, 0
    if scale >= 4:
        return max(1, min(ctx.repeats, 2)), 0
    return ctx.repeats, 1


def run(ctx: Context) -> list[str]:
    from skimage.morphology import medial_axis, skeletonize

    rows = []
    total: dict[int, float] = {}
    speedup: dict[int, float] = {}
    bare_ratio: dict[int, float] = {}
    floor: dict[int, float] = {}
    for scale in ctx.scales:
        mask = ctx.mask(scale)
        figure = trace_boundary(mask).figure
        inp = prepare_input(figure)
        a, b = inp.segments()
        sk = build_skeleton(figure)
        graph_times: list[float] = []
        t = _interleaved(
            {
                "boundary": lambda m=mask: trace_boundary(m),
                "voronoi": lambda f=figure: voronoi_diagram(f),
                "build": lambda f=figure, g=graph_times: g.append(build_skeleton(f).timings["graph"] * 1000.0),
                "bare": lambda a=a, b=b: _bare(a, b),
                "total": lambda m=mask: build_skeleton(trace_boundary(m).figure),
            },
            ctx.repeats,
        )
        t_boundary, t_voronoi, t_build = t["boundary"], t["voronoi"], t["build"]
        t_bare, t_total = t["bare"], t["total"]
        t_graph = float(np.median(graph_times))
        reps, warm = _repeats(ctx, scale)
        t_medial = median_ms(lambda m=mask: medial_axis(m), reps, warm)
        t_skeletonize = median_ms(lambda m=mask: skeletonize(m), reps, warm)
        total[scale] = t_total
        floor[scale] = t_medial / (t_boundary + t_bare)
        speedup[scale] = t_medial / t_total
        bare_ratio[scale] = t_build / t_bare
        rows.append([
            f"{scale}x", f"{mask.size / 1e6:.2f}", inp.n, sk.n_nodes, sk.n_edges, len(sk.points),
            t_boundary, t_voronoi, t_graph, t_total, t_bare, t_medial, t_skeletonize,
            f"{speedup[scale]:.1f}", f"{t_skeletonize / t_total:.1f}", f"{bare_ratio[scale]:.2f}",
        ])
    lines = [
        "## Skeleton: image to exact skeleton (horse)",
        "",
        "`trace_boundary` + `build_skeleton` on the mask (nearest-neighbour upscaling); the Voronoi stage "
        "(input preparation, exact segment checks, Boost, read-back, classification, diagram checks) and the "
        "graph stage (chains, parabola sampling, radii), all run in turn within each repeat; "
        "`medial_axis` and `skeletonize` on the same mask; the bare pyvoronoi run "
        "on the same segments (AddSegment, Construct, GetVertices/GetEdges/GetCells).",
        "",
    ]
    lines += table(
        ["scale", "MP", "segments", "nodes", "edges", "samples", "boundary ms", "voronoi ms", "graph ms",
         "total ms", "bare pyvoronoi ms", "medial_axis ms", "skeletonize ms", "medial_axis / total",
         "skeletonize / total", "(voronoi+graph) / bare"],
        rows,
    )
    lines.append("")
    for scale, target in SPEEDUP_TARGETS.items():
        if scale in speedup:
            lines.append(
                f"Target: >= {target:g}x faster than medial_axis at {scale}x: {speedup[scale]:.1f}x, "
                f"**{verdict(speedup[scale], target, at_most=False)}**."
            )
            lines.append(
                f"  (the floor at {scale}x, boundary stage + bare pyvoronoi run alone: "
                f"{floor[scale]:.1f}x faster than medial_axis.)"
            )
        else:
            lines.append(f"Target at {scale}x ({target:g}x faster than medial_axis) not run (quick mode).")
    worst = max(bare_ratio.values())
    lines.append(
        f"Target: Voronoi + graph within {BARE_TARGET:g}x of the bare pyvoronoi run: worst {worst:.2f}x, "
        f"**{verdict(worst, BARE_TARGET)}**."
    )
    scales = sorted(total)
    if 1 in total and 8 in total:
        g = total[8] / total[1]
        lines.append(
            f"Target: total time from 1x to 8x grows <= {GROWTH_TARGET:g}-fold: {g:.1f}-fold, "
            f"**{verdict(g, GROWTH_TARGET)}**."
        )
    elif len(scales) >= 2:
        lines.append(f"Growth 1x->8x not measured (quick mode): {scales[-1]}x / {scales[0]}x = "
                     f"{total[scales[-1]] / total[scales[0]]:.1f}-fold.")
    return lines
