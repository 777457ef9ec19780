"""Deformation stage: one rotation at the horse's foreleg joint, at 1x and 4x (and the other scales asked for).

Measured: the preview frame (``Cut.figure_at``: rotate + union with rest and disk, what a drag redraws), the cut
made when a drag starts (joint resolution + ``cut_fragment``), one full rotation with re-skeletonization
(cut + normalized union + ``build_skeleton``, what ``EditDocument.apply`` does), and the colour rendering of one
frame (every pixel mapped back through the rotation and sampled once, on a textured horse).

Targets (issue 4) at 1x: preview <= 5 ms, full rotation <= 60 ms; the 4x figures are stated.
"""

from __future__ import annotations

import numpy as np

from benchmarks.harness import Context, median_ms, table, verdict
from medialedit.core.deform import cut_fragment, resolve_joint
from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.medial import build_skeleton
from medialedit.core.output import render, render_preview
from medialedit.core.raster import SourceImage, trace_boundary

PREVIEW_TARGET_MS = 5.0
FULL_TARGET_MS = 60.0
# the foreleg joint and a point down the leg at 1x (examples/README.md), pixel centres scale as s x + (s-1)/2
JOINT = (268.0, 164.0)
TARGET = (269.0, 250.0)
ANGLE = 30.0


def _scaled(p: tuple[float, float], s: int) -> tuple[float, float]:
    return (s * p[0] + (s - 1) / 2.0, s * p[1] + (s - 1) / 2.0)


def _textured_source(mask: np.ndarray) -> SourceImage:
    """The horse mask as a colour image: a smooth two-colour texture on a sand background."""
    h, w = mask.shape
    yy, xx = np.mgrid[0:h, 0:w].astype(float)
    s = max(h, w) / 400.0
    rgba = np.empty((h, w, 4), np.uint8)
    rgba[..., 3] = 255
    rgba[..., :3] = (226, 214, 186)
    tex = 120 + 80 * np.sin(xx / (6 * s)) * np.cos(yy / (7 * s))
    rgba[mask, 0] = tex[mask].astype(np.uint8)
    rgba[mask, 1] = (200 - tex[mask] / 2).astype(np.uint8)
    rgba[mask, 2] = 40
    return SourceImage(rgba=rgba, values=rgba[..., :3] / 255.0, path=None, mode="RGB", has_alpha=False)


def _measure(ctx: Context, scale: int) -> dict[str, float]:
    mask = ctx.mask(scale)
    figure = trace_boundary(mask).figure
    sk = build_skeleton(figure)
    (x, y), (tx, ty) = _scaled(JOINT, scale), _scaled(TARGET, scale)
    joint = resolve_joint(sk, x, y, tx, ty)
    cut = cut_fragment(sk, joint)
    repeats = ctx.repeats if scale <= 2 else max(1, min(ctx.repeats, 3))

    angles = iter(np.linspace(-60.0, 60.0, 997).tolist() * 1000)
    t_preview = median_ms(lambda: cut.figure_at(next(angles)), max(20, 10 * repeats), warmup=3)
    t_cut = median_ms(lambda: cut_fragment(sk, resolve_joint(sk, x, y, tx, ty)), repeats)

    def full() -> None:
        c = cut_fragment(sk, resolve_joint(sk, x, y, tx, ty))
        build_skeleton(c.result(ANGLE))

    t_full = median_ms(full, repeats)

    h, w = mask.shape
    doc = EditDocument(figure, sk, size=(w, h), source=_textured_source(mask), mask=mask)
    render(doc)  # fills the background cache (a one-time cost per document)
    preview_cut = doc.begin_preview(x, y, tx, ty)
    t_render_preview = median_ms(lambda: render_preview(doc, preview_cut, -20.0), repeats)
    doc.apply(Rotation(x, y, tx, ty, ANGLE))
    t_render = median_ms(lambda: render(doc), repeats)
    return {
        "pixels": h * w,
        "vertices": len(figure.exterior.coords) - 1 if figure.geom_type == "Polygon" else -1,
        "preview": t_preview,
        "cut": t_cut,
        "full": t_full,
        "render": t_render,
        "render_preview": t_render_preview,
    }


def run(ctx: Context) -> list[str]:
    scales = sorted(set(ctx.scales) | {1, 4}) if not ctx.quick else sorted(set(ctx.scales) | {1})
    scales = [s for s in scales if s <= 4]  # 8x takes long and adds nothing the issue asks for
    results = {s: _measure(ctx, s) for s in scales}
    rows = [
        [f"{s}x", f"{r['pixels'] / 1e6:.2f}", r["vertices"], r["preview"], r["cut"], r["full"], r["render"],
         r["render_preview"]]
        for s, r in results.items()
    ]
    one = results[1]
    lines = [
        "## Deformation (rotation at a joint)",
        "",
        f"The horse's foreleg turned by {ANGLE:g} degrees at its joint ({JOINT[0]:g}, {JOINT[1]:g}) at 1x, "
        "the same joint at the other scales. Preview = `Cut.figure_at` (rotate + union + disk), cut = joint "
        "resolution + `cut_fragment` (once per drag), full = cut + normalized union + `build_skeleton` "
        "(what `EditDocument.apply` does), render = colour rendering of one frame (textured horse, every "
        "pixel mapped back and sampled once), preview render = the picture during a drag (`render_preview`).",
        "",
        *table(["scale", "MP", "outline vertices", "preview ms", "cut ms", "full rotation ms", "render ms",
                "preview render ms"], rows),
        "",
        f"- preview at 1x: {one['preview']:.3g} ms, target <= {PREVIEW_TARGET_MS:g} ms: "
        f"{verdict(one['preview'], PREVIEW_TARGET_MS)}",
        f"- full rotation at 1x: {one['full']:.3g} ms, target <= {FULL_TARGET_MS:g} ms: "
        f"{verdict(one['full'], FULL_TARGET_MS)}",
    ]
    if 4 in results:
        four = results[4]
        lines.append(
            f"- at 4x: preview {four['preview']:.3g} ms, full rotation {four['full']:.3g} ms, "
            f"colour render {four['render']:.3g} ms (no target)"
        )
    return lines
