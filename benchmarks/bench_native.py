"""Native core (issue 13): the skeleton at Boost's own speed, the boundary at C speed.

Measured side by side in one run, on the horse at 1x to 8x, the examples, scikit-image's logo and binary blobs
(clean silhouettes) and the thresholded photos (astronaut, coffee, coins, camera, Hubble deep field):

- Boost's construction time, timed inside the extension (``medialedit._native._core.voronoi``'s ``timing``), on
  the same segments as the skeleton;
- the skeleton stage (``build_skeleton``: input preparation and checks, Boost, classification, diagram checks,
  graph, parabola sampling) on the native core, and on the pure path (pyvoronoi and Python) for comparison;
- the boundary (``trace_boundary``) against one numpy pass over the pixels (the two-coloured horizontal edges,
  ``mask[:, 1:] != mask[:, :-1]``), per polygon vertex;
- image to skeleton (boundary + skeleton) against ``skimage.morphology.medial_axis`` on the same mask, and the
  floor (boundary + Boost's construction alone);
- one rotation with its new skeleton on the horse at 4x (2.1 MP), as in the deformation benchmark.

Targets: skeleton <= 1.5 x Boost's construction on every image; boundary <= 1 us per polygon vertex beyond the
numpy pass; image to skeleton >= 2.5 x faster than medial_axis on clean silhouettes of <= 1 MP and >= 15 x at
2 MP; on photo masks the ratio is reported with Boost's floor; one rotation with its new skeleton on the 2 MP
horse <= 20 ms.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from benchmarks.harness import Context, table, verdict
from medialedit import _native
from medialedit.core.deform import cut_fragment, resolve_joint
from medialedit.core.medial import build_skeleton, prepare_input
from medialedit.core.raster import SourceImage, figure_mask, read_image, trace_boundary

SKELETON_TARGET = 1.5
VERTEX_TARGET_US = 1.0
SILHOUETTE_TARGET = 2.5
TWO_MP_TARGET = 15.0
ROTATION_TARGET_MS = 20.0
PHOTOS = ("astronaut", "coffee", "coins", "camera", "hubble_deep_field")
EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _images(ctx: Context) -> list[tuple[str, str, np.ndarray]]:
    """(name, kind, mask): kind 'silhouette' or 'photo'."""
    from skimage import data

    out = [(f"horse {s}x", "silhouette", ctx.mask(s)) for s in ctx.scales]
    out.append(("logo", "silhouette", figure_mask(SourceImage.from_array(data.logo()))))
    out.append(("blobs", "silhouette", data.binary_blobs(length=512, rng=1)))
    if not ctx.quick:
        out += [(f"example {p.stem}", "silhouette", figure_mask(read_image(p))) for p in sorted(EXAMPLES.glob("*.png"))]
    out += [(name, "photo", figure_mask(SourceImage.from_array(getattr(data, name)()))) for name in PHOTOS]
    return out


def _timed(fns: dict[str, Callable[[], object]], repeats: int) -> dict[str, float]:
    """Median ms of each function, run in turn within every repeat after one warm-up round; the median CPU time
    of this thread as ``<name>_cpu`` (on a shared machine the wall time also counts other processes' turns)."""
    for fn in fns.values():
        fn()
    times: dict[str, list[float]] = {k: [] for k in fns}
    cpu: dict[str, list[float]] = {k: [] for k in fns}
    for _ in range(max(1, repeats)):
        for k, fn in fns.items():
            c0, t0 = time.thread_time(), time.perf_counter()
            fn()
            times[k].append((time.perf_counter() - t0) * 1000.0)
            cpu[k].append((time.thread_time() - c0) * 1000.0)
    return {**{k: float(np.median(v)) for k, v in times.items()},
            **{f"{k}_cpu": float(np.median(v)) for k, v in cpu.items()}}


def _pure(fn: Callable[[], object]) -> Callable[[], object]:
    def run() -> object:
        core = _native.core
        _native.core = None
        try:
            return fn()
        finally:
            _native.core = core

    return run


def _measure(core, mask: np.ndarray, repeats: int) -> dict[str, float]:
    from skimage.morphology import medial_axis

    boundary = trace_boundary(mask)
    figure = boundary.figure
    a, b = prepare_input(figure).segments()
    construct: list[float] = []
    t = _timed(
        {
            "pass": lambda: np.count_nonzero(mask[:, 1:] != mask[:, :-1]),
            "boundary": lambda: trace_boundary(mask),
            "boost": lambda: construct.append(core.voronoi(a, b)[4]["construct"] * 1000.0),
            "skeleton": lambda: build_skeleton(figure),
            "pure": _pure(lambda: build_skeleton(figure)),
            "total": lambda: build_skeleton(trace_boundary(mask).figure),
        },
        repeats,
    )
    if mask.size > 4e6:  # seconds each: one run, no warm-up
        t0 = time.perf_counter()
        medial_axis(mask)
        t["medial_axis"] = (time.perf_counter() - t0) * 1000.0
    else:
        t["medial_axis"] = _timed({"m": lambda: medial_axis(mask)}, max(1, min(repeats, 3)))["m"]
    t["construct"] = float(np.median(construct))
    t["vertices"] = boundary.vertex_count
    return t


def _rotation_ms(ctx: Context, repeats: int) -> float:
    from benchmarks.bench_deform import ANGLE, JOINT, TARGET, _scaled

    sk = build_skeleton(trace_boundary(ctx.mask(4)).figure)
    (x, y), (tx, ty) = _scaled(JOINT, 4), _scaled(TARGET, 4)

    def full() -> None:
        build_skeleton(cut_fragment(sk, resolve_joint(sk, x, y, tx, ty)).result(ANGLE))

    return _timed({"full": full}, repeats)["full"]


def run(ctx: Context) -> list[str]:
    core = _native.core
    head = ["## Native core (issue 13)", ""]
    if core is None:
        return [*head, f"Not run: {_native.description()}."]
    rows, results = [], []
    for name, kind, mask in _images(ctx):
        repeats = ctx.repeats if mask.size < 4e6 else max(1, min(ctx.repeats, 3))
        t = _measure(core, mask, repeats)
        t["beyond_us"] = max(0.0, t["boundary"] - t["pass"]) * 1000.0 / t["vertices"]
        t["beyond_us_cpu"] = max(0.0, t["boundary_cpu"] - t["pass_cpu"]) * 1000.0 / t["vertices"]
        results.append((name, kind, mask.size / 1e6, t))
        rows.append([
            name, kind, f"{mask.size / 1e6:.2f}", t["vertices"], t["pass"], t["boundary"], f"{t['beyond_us']:.2f}",
            t["construct"], t["skeleton"], f"{t['skeleton'] / t['construct']:.2f}", t["pure"], t["total"],
            t["medial_axis"], f"{t['medial_axis'] / t['total']:.1f}",
            f"{t['medial_axis'] / (t['boundary'] + t['construct']):.1f}",
        ])
    rotation = _rotation_ms(ctx, ctx.repeats) if 4 in ctx.scales else None
    lines = [
        *head,
        f"Core: {_native.description()}. Boost ms = Boost's construction alone, timed inside the extension on the "
        "skeleton's segments; skeleton = `build_skeleton` (native), pure = the same on pyvoronoi and Python; "
        "pass = one numpy pass over the pixels; us/vertex = (boundary - pass) per polygon vertex; total = image "
        "to skeleton; floor = medial_axis / (boundary + Boost).",
        "",
        *table(
            ["image", "kind", "MP", "vertices", "pass ms", "boundary ms", "us/vertex", "Boost ms", "skeleton ms",
             "skeleton / Boost", "pure skeleton ms", "total ms", "medial_axis ms", "medial_axis / total", "floor"],
            rows,
        ),
        "",
    ]
    return lines + _verdicts(results, rotation)


def _verdicts(results: list[tuple[str, str, float, dict]], rotation: float | None) -> list[str]:
    ratio = {n: t["skeleton"] / t["construct"] for n, _, _, t in results}
    worst = max(ratio, key=ratio.__getitem__)
    over = [n for n, r in ratio.items() if r > SKELETON_TARGET]
    us = {n: t["beyond_us"] for n, _, _, t in results}
    worst_us = max(us, key=us.__getitem__)
    us_cpu = {n: t["beyond_us_cpu"] for n, _, _, t in results}
    worst_cpu = max(us_cpu, key=us_cpu.__getitem__)
    lines = [
        f"- Target: skeleton <= {SKELETON_TARGET:g} x Boost's construction on every image: worst "
        f"{ratio[worst]:.2f} x ({worst}), **{verdict(ratio[worst], SKELETON_TARGET)}**"
        + (f" (over on: {', '.join(over)})" if over else ""),
        f"- Target: boundary <= {VERTEX_TARGET_US:g} us per vertex beyond one numpy pass: worst "
        f"{us[worst_us]:.2f} us ({worst_us}), **{verdict(us[worst_us], VERTEX_TARGET_US)}**; in CPU time (medians "
        f"of this thread's time, which leave out other processes' turns): worst {us_cpu[worst_cpu]:.2f} us "
        f"({worst_cpu}), {verdict(us_cpu[worst_cpu], VERTEX_TARGET_US)}",
    ]
    small = {n: t["medial_axis"] / t["total"] for n, k, mp, t in results if k == "silhouette" and mp <= 1.0}
    if small:
        low = min(small, key=small.__getitem__)
        lines.append(
            f"- Target: image to skeleton >= {SILHOUETTE_TARGET:g} x faster than medial_axis on clean silhouettes "
            f"<= 1 MP: worst {small[low]:.1f} x ({low}), **{verdict(small[low], SILHOUETTE_TARGET, at_most=False)}**"
        )
    two = [t["medial_axis"] / t["total"] for n, _, _, t in results if n == "horse 4x"]
    if two:
        lines.append(
            f"- Target: image to skeleton >= {TWO_MP_TARGET:g} x faster than medial_axis at 2 MP (horse 4x): "
            f"{two[0]:.1f} x, **{verdict(two[0], TWO_MP_TARGET, at_most=False)}**"
        )
    for n, k, _, t in results:
        if k == "photo":
            lines.append(
                f"- photo {n}: medial_axis / total {t['medial_axis'] / t['total']:.1f} x, floor (boundary + Boost) "
                f"{t['medial_axis'] / (t['boundary'] + t['construct']):.1f} x"
            )
    if rotation is not None:
        lines.append(
            f"- Target: one rotation with its new skeleton on the 2 MP horse <= {ROTATION_TARGET_MS:g} ms: "
            f"{rotation:.1f} ms, **{verdict(rotation, ROTATION_TARGET_MS)}**"
        )
    return lines
