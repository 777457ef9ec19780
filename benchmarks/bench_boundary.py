"""Boundary stage: image to minimal-perimeter polygon on the horse at several scales, side by side with
scikit-image's ``medial_axis`` and ``skeletonize`` on the same masks.

Target (issue 2): the boundary stage takes under a tenth of ``medial_axis``'s time at 2 megapixels (the horse
at 4x), and its cost grows with the boundary length (x scale), not with the area (x scale^2).
"""

from __future__ import annotations

import numpy as np

from benchmarks.harness import Context, median_ms, table, verdict
from medialedit.core.raster import SourceImage, figure_mask, trace_boundary

TARGET_RATIO = 0.1
TARGET_SCALE = 4


def _repeats(ctx: Context, scale: int, slow: bool) -> tuple[int, int]:
    """(repeats, warm-up runs): scikit-image at the large scales takes seconds, so fewer runs there."""
    if slow and scale >= 8:
        return 1, 0
    if slow and scale >= 4:
        return max(1, min(ctx.repeats, 2)), 0
    return ctx.repeats, 1


def run(ctx: Context) -> list[str]:
    from skimage.morphology import medial_axis, skeletonize

    rows = []
    ours: dict[int, float] = {}
    lengths: dict[int, float] = {}
    ratios: dict[int, float] = {}
    for scale in ctx.scales:
        mask = ctx.mask(scale)
        image = SourceImage.from_array(~mask)  # black horse on white, as a file would give it
        reps, warm = _repeats(ctx, scale, slow=False)
        t_boundary = median_ms(lambda m=mask: trace_boundary(m), reps, warm)
        t_image = median_ms(lambda im=image: trace_boundary(figure_mask(im)), reps, warm)
        reps, warm = _repeats(ctx, scale, slow=True)
        t_medial = median_ms(lambda m=mask: medial_axis(m), reps, warm)
        t_skel = median_ms(lambda m=mask: skeletonize(m), reps, warm)
        b = trace_boundary(mask)
        ours[scale] = t_boundary
        lengths[scale] = float(b.figure.length)
        ratios[scale] = t_boundary / t_medial
        rows.append(
            [
                f"{scale}x",
                f"{mask.shape[1]} x {mask.shape[0]}",
                f"{mask.size / 1e6:.2f}",
                f"{b.figure.length:.0f}",
                b.vertex_count,
                t_boundary,
                t_image,
                t_medial,
                t_skel,
                f"{t_boundary / t_medial:.3f}",
                f"{t_boundary / t_skel:.3f}",
            ]
        )
    lines = [
        "## Boundary: image to minimal-perimeter polygon (horse)",
        "",
        "`trace_boundary` on the mask, and `figure_mask` + `trace_boundary` from the decoded image, against "
        "`skimage.morphology.medial_axis` and `skeletonize` on the same mask (nearest-neighbour upscaling).",
        "",
    ]
    lines += table(
        ["scale", "size", "MP", "perimeter px", "vertices", "boundary ms", "image->polygon ms",
         "medial_axis ms", "skeletonize ms", "boundary / medial_axis", "boundary / skeletonize"],
        rows,
    )
    lines.append("")
    if TARGET_SCALE in ratios:
        r = ratios[TARGET_SCALE]
        lines.append(
            f"Target: boundary < {TARGET_RATIO} x medial_axis at {TARGET_SCALE}x (2.1 MP): "
            f"ratio {r:.3f}, **{verdict(r, TARGET_RATIO)}**."
        )
    else:
        lines.append(f"Target scale {TARGET_SCALE}x not run (quick mode); ratios above.")
    scales = sorted(ours)
    if len(scales) >= 2:
        s = np.log(np.array(scales, dtype=float))
        slope = float(np.polyfit(s, np.log([ours[k] for k in scales]), 1)[0])
        base = scales[0]
        growth = ", ".join(
            f"{k}x: time x{ours[k] / ours[base]:.1f}, perimeter x{lengths[k] / lengths[base]:.1f}, "
            f"area x{(k / base) ** 2:.0f}"
            for k in scales[1:]
        )
        lines.append(
            f"Growth from {base}x: {growth}. Log-log slope of time against scale: {slope:.2f} "
            f"(1 = grows with the boundary length, 2 = with the area): "
            f"**{'boundary-like' if slope < 1.5 else 'area-like'}**."
        )
    return lines
