"""Peak memory at 8x: the whole chain (mask -> boundary -> skeleton -> one rotation) against medial_axis.

Each measurement runs in a fresh process and reads its peak resident set size (``VmHWM``), so C++ memory
(Boost's diagram, GEOS) counts too. The baseline is the same process with the imports done and the mask made.
"""

from __future__ import annotations

import json
import subprocess
import sys

from benchmarks.harness import table

_PROGRAM = r"""
import json, sys
from benchmarks.harness import horse_mask
from medialedit.core.raster.boundary import trace_boundary
from medialedit.core.medial import build_skeleton
from medialedit.core.deform import resolve_joint, rotate_fragment
import skimage.morphology
scale, what = int(sys.argv[1]), sys.argv[2]
mask = horse_mask(scale)
if what == "ours":
    skeleton = build_skeleton(trace_boundary(mask).figure)
    # the forelegs' joint of the horse, scaled
    joint = resolve_joint(skeleton, 268 * scale, 164 * scale, 269 * scale, 250 * scale)
    build_skeleton(rotate_fragment(skeleton, joint, 30.0))
elif what == "medial_axis":
    skimage.morphology.medial_axis(mask, return_distance=True)
elif what == "skeletonize":
    skimage.morphology.skeletonize(mask)
# VmHWM, not ru_maxrss: Linux carries ru_maxrss over from the parent across exec, VmHWM starts afresh
with open("/proc/self/status") as f:
    hwm = next(int(line.split()[1]) for line in f if line.startswith("VmHWM:"))
print(json.dumps(hwm / 1024.0))
"""


def _peak_mb(scale: int, what: str) -> float:
    out = subprocess.run(
        [sys.executable, "-c", _PROGRAM, str(scale), what], capture_output=True, text=True, check=True, timeout=600
    )
    return float(json.loads(out.stdout.strip().splitlines()[-1]))


def run(ctx) -> list[str]:
    scale = max(ctx.scales)
    base = _peak_mb(scale, "baseline")
    rows = []
    for what in ("ours", "medial_axis", "skeletonize"):
        peak = _peak_mb(scale, what)
        rows.append([what, peak, peak - base])
    ours_extra = rows[0][2]
    lines = [
        f"## Peak memory at {scale}x ({ctx.mask(scale).size / 1e6:.1f} MP)",
        "",
        f"Peak resident memory of a fresh process; baseline (imports and the mask only): {base:.0f} MB.",
        "`ours` = boundary + skeleton + one rotation with its new skeleton.",
        "",
        *table(["run", "peak MB", "above baseline MB"], rows),
        "",
        f"Ours needs {ours_extra:.0f} MB above the baseline, medial_axis {rows[1][2]:.0f} MB.",
    ]
    return lines
