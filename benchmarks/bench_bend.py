"""Bending along a limb (issue 14): a bend with k = 16 beside one rotation, and the bend's preview frame.

Measured on the horse's foreleg, from the joint (268, 164) down to (269, 235) at 1x (scaled to each size), 30
degrees: one rotation = joint resolution + ``cut_fragment`` + ``Cut.result`` + ``build_skeleton`` (what
``EditDocument.apply`` does for a rotation); one bend = ``cut_bend`` (the stretch, 17 joints and every cut in one
pass) + ``BendCut.result`` (one union) + ``build_skeleton`` once; the bend's preview = ``BendCut.figure_at``
(what a drag redraws); the colour render of the bent document (every pixel mapped back through the 17 joints).

Targets (issue 14): a bend with k = 16 on the 2 MP horse (4x) at most 3 x one rotation; the preview at most
16 ms at 1 MP (3x).
"""

from __future__ import annotations

import numpy as np

from benchmarks.bench_deform import _scaled, _textured_source
from benchmarks.harness import Context, median_ms, table, verdict
from medialedit.core.deform import cut_bend, cut_fragment, resolve_joint
from medialedit.core.edit import Bend, EditDocument
from medialedit.core.medial import build_skeleton
from medialedit.core.output import render
from medialedit.core.raster import trace_boundary

RATIO_TARGET = 3.0
PREVIEW_TARGET_MS = 16.0
JOINT = (268.0, 164.0)
END = (269.0, 235.0)
ANGLE = 30.0
LINKS = 16


def _measure(ctx: Context, scale: int) -> dict[str, float]:
    mask = ctx.mask(scale)
    figure = trace_boundary(mask).figure
    sk = build_skeleton(figure)
    (x, y), (ex, ey) = _scaled(JOINT, scale), _scaled(END, scale)
    repeats = ctx.repeats if scale <= 2 else max(1, min(ctx.repeats, 3))

    def rotation() -> None:
        cut = cut_fragment(sk, resolve_joint(sk, x, y, ex, ey))
        build_skeleton(cut.result(ANGLE))

    def bend() -> None:
        build_skeleton(cut_bend(sk, x, y, ex, ey, LINKS).result(ANGLE))

    t_rotation = median_ms(rotation, repeats)
    t_bend = median_ms(bend, repeats)
    bent = cut_bend(sk, x, y, ex, ey, LINKS)
    t_cut = median_ms(lambda: cut_bend(sk, x, y, ex, ey, LINKS), repeats)
    angles = iter(np.linspace(-60.0, 60.0, 997).tolist() * 1000)
    t_preview = median_ms(lambda: bent.figure_at(next(angles)), max(20, 10 * repeats), warmup=3)
    h, w = mask.shape
    doc = EditDocument(figure, sk, size=(w, h), source=_textured_source(mask), mask=mask)
    render(doc)  # the background cache, once per document
    doc.apply(Bend(x, y, ex, ey, ANGLE, k=LINKS))
    t_render = median_ms(lambda: (doc.render_cache.pop("motions", None), render(doc)), max(1, repeats))
    return {
        "pixels": h * w, "rotation": t_rotation, "bend": t_bend, "cut": t_cut, "preview": t_preview,
        "render": t_render, "length": bent.stretch.length,
    }


def run(ctx: Context) -> list[str]:
    scales = [1, 3, 4] if not ctx.quick else [1, 3]
    results = {s: _measure(ctx, s) for s in scales}
    rows = [
        [f"{s}x", f"{r['pixels'] / 1e6:.2f}", f"{r['length']:.0f}", r["rotation"], r["bend"],
         f"{r['bend'] / r['rotation']:.2f}", r["cut"], r["preview"], r["render"]]
        for s, r in results.items()
    ]
    big = results[max(results)]
    one_mp = results[3]
    ratio = big["bend"] / big["rotation"]
    return [
        "## Bend along a limb (k = 16)",
        "",
        f"The horse's foreleg bent by {ANGLE:g} degrees from ({JOINT[0]:g}, {JOINT[1]:g}) to ({END[0]:g}, "
        f"{END[1]:g}) at 1x ({LINKS} links, {LINKS + 1} joints), scaled at the other sizes. Rotation = one "
        "rotation at the same joint with re-skeletonization; bend = `cut_bend` + `BendCut.result` + one "
        "`build_skeleton`; bend cut = `cut_bend` alone (once per drag); preview = `BendCut.figure_at`; render = "
        "the colour picture of the bent document (motions rebuilt each time).",
        "",
        *table(["scale", "MP", "stretch px", "rotation ms", "bend ms", "bend / rotation", "bend cut ms",
                "preview ms", "render ms"], rows),
        "",
        f"- bend / rotation at {max(results)}x ({big['pixels'] / 1e6:.1f} MP): {ratio:.2f}, target <= "
        f"{RATIO_TARGET:g}: {verdict(ratio, RATIO_TARGET)}",
        f"- bend preview at 3x ({one_mp['pixels'] / 1e6:.1f} MP): {one_mp['preview']:.3g} ms, target <= "
        f"{PREVIEW_TARGET_MS:g} ms: {verdict(one_mp['preview'], PREVIEW_TARGET_MS)}",
    ]
