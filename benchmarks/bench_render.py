"""Rendering and writing at photo size (issue 10): the command line on a 13-megapixel and a 64-megapixel
silhouette, a render with no rotation at 4000 x 4000, the colour render of one bend of the 2-megapixel horse, and
the PNG compression level. Each figure stands beside Pillow's own decode + encode of the same PNG, measured in the
same run.

The command-line runs are fresh processes (wall time includes starting Python and the imports; peak memory is
the process's ``VmHWM``, so C++ memory counts too).

Targets: 13 MP ``medialedit deform`` <= 1.5 s wall and peak <= 4 x the image's RGBA size + 250 MB; no-rotation
render at 4000 x 4000 <= 0.3 s; 8000 x 8000 deform <= 8 s and peak <= 2.5 GB; colour render of one bend of the
2 MP horse <= 40 ms.
"""

from __future__ import annotations

import io
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from PIL import Image

from benchmarks.harness import Context, horse_mask, median_ms, table, verdict

DEFORM_13_TARGET_S = 1.5
DEFORM_64_TARGET_S = 8.0
PEAK_64_TARGET_MB = 2500.0
NO_ROTATION_TARGET_S = 0.3
COLOUR_RENDER_TARGET_MS = 40.0
# the horse's foreleg joint and a point down the leg at 1x (examples/README.md)
JOINT, TARGET, ANGLE = (268.0, 164.0), (269.0, 250.0), 30.0

_CLI = r"""
import json, sys, time
t0 = time.perf_counter()
from medialedit.cli import main
status = main(sys.argv[1:])
wall = time.perf_counter() - t0
with open("/proc/self/status") as f:
    hwm = next(int(line.split()[1]) for line in f if line.startswith("VmHWM:"))
print(json.dumps({"status": status, "in_process_s": wall, "peak_mb": hwm / 1024.0}))
"""


def _silhouette(shape: tuple[int, int], path: Path) -> tuple[float, float, float, float]:
    """The horse (black on white, L) resized by nearest neighbour to ``shape`` (h, w); the foreleg joint and
    target scaled to it."""
    mask = horse_mask(1)
    h, w = shape
    rows = (np.arange(h) * mask.shape[0] // h).astype(np.intp)
    cols = (np.arange(w) * mask.shape[1] // w).astype(np.intp)
    img = np.where(mask[rows][:, cols], 0, 255).astype(np.uint8)
    Image.fromarray(img).save(path, compress_level=3)
    sx, sy = w / mask.shape[1], h / mask.shape[0]
    return JOINT[0] * sx, JOINT[1] * sy, TARGET[0] * sx, TARGET[1] * sy


def _pil_roundtrip_s(path: Path, out: Path) -> float:
    """Pillow alone: decode the PNG and encode it again at our compression level, in seconds."""
    from medialedit.core.output.export import PNG_COMPRESS_LEVEL

    t0 = time.perf_counter()
    with Image.open(path) as im:
        im.load()
        im.save(out, compress_level=PNG_COMPRESS_LEVEL)
    return time.perf_counter() - t0


def _deform_cli(path: Path, rotation: tuple[float, ...], out: Path) -> dict[str, float]:
    arg = ",".join(f"{v:.1f}" for v in rotation) + f",{ANGLE:g}"
    t0 = time.perf_counter()
    res = subprocess.run(
        [sys.executable, "-c", _CLI, "deform", str(path), "--rotate", arg, "-o", str(out)],
        capture_output=True, text=True, check=True, timeout=900,
    )
    wall = time.perf_counter() - t0
    info = json.loads(res.stdout.strip().splitlines()[-1])
    info["wall_s"] = wall
    return info


def _photo_size_rows(folder: Path, quick: bool) -> tuple[list[list[object]], list[str]]:
    rows, notes = [], []
    sizes = [("13 MP", (3280, 4000))] + ([] if quick else [("64 MP", (8000, 8000))])
    for label, shape in sizes:
        src = folder / f"horse-{label.split()[0]}.png"
        rotation = _silhouette(shape, src)
        run = _deform_cli(src, rotation, folder / f"out-{label.split()[0]}.png")
        pil = _pil_roundtrip_s(src, folder / "pil.png")
        rgba_mb = shape[0] * shape[1] * 4 / 2**20
        rows.append([label, run["wall_s"], run["in_process_s"], pil, run["peak_mb"], rgba_mb])
        if label == "13 MP":
            peak_target = 4 * rgba_mb + 250
            notes.append(f"- 13 MP deform: {run['wall_s']:.2f} s wall, target <= {DEFORM_13_TARGET_S:g} s: "
                         f"{verdict(run['wall_s'], DEFORM_13_TARGET_S)}; peak {run['peak_mb']:.0f} MB, target "
                         f"<= {peak_target:.0f} MB: {verdict(run['peak_mb'], peak_target)}")
        else:
            notes.append(f"- 64 MP deform: {run['wall_s']:.2f} s wall, target <= {DEFORM_64_TARGET_S:g} s: "
                         f"{verdict(run['wall_s'], DEFORM_64_TARGET_S)}; peak {run['peak_mb']:.0f} MB, target "
                         f"<= {PEAK_64_TARGET_MB:.0f} MB: {verdict(run['peak_mb'], PEAK_64_TARGET_MB)}")
    return rows, notes


def _no_rotation(folder: Path, repeats: int) -> tuple[float, float, float]:
    """(render s, export s, Pillow decode + encode s) of a 4000 x 4000 silhouette with no rotation."""
    from medialedit.core.edit.document import EditDocument
    from medialedit.core.output.export import export_png
    from medialedit.core.output.render import render_native

    src = folder / "horse-16.png"
    _silhouette((4000, 4000), src)
    doc = EditDocument.from_image(src)
    t_render = median_ms(lambda: render_native(doc), repeats) / 1000.0
    t_export = median_ms(lambda: export_png(doc, folder / "none.png"), max(1, repeats // 2)) / 1000.0
    return t_render, t_export, _pil_roundtrip_s(src, folder / "pil.png")


def _median_cpu_ms(fn, repeats: int) -> float:
    """Median CPU time of this thread in ``fn()`` over ``repeats`` runs after one, in milliseconds: what the
    render costs whatever else the shared machine runs (the wall time also counts the waits for a core)."""
    fn()
    times = []
    for _ in range(max(1, repeats)):
        t0 = time.thread_time()
        fn()
        times.append((time.thread_time() - t0) * 1000.0)
    return float(np.median(times))


def _colour_render(folder: Path, repeats: int) -> dict[str, float]:
    """Times (ms) of one bend of the textured 2 MP horse: ``render`` (render_native of the bent document, its
    motion cached; ``render_cpu`` the same in CPU time), ``fresh`` (the render right after a new bend: undo,
    apply, render), ``patch`` and ``box`` (what the editor calls: render_patch and changed_box), ``export``
    (with encoding) and ``pil`` (Pillow's decode + encode of the same picture)."""
    from benchmarks.bench_deform import _scaled, _textured_source
    from medialedit.core.edit.document import EditDocument, Rotation
    from medialedit.core.medial import build_skeleton
    from medialedit.core.output.export import export_png
    from medialedit.core.output.render import changed_box, render_native, render_patch
    from medialedit.core.raster.boundary import trace_boundary

    mask = horse_mask(4)
    figure = trace_boundary(mask).figure
    h, w = mask.shape
    source = _textured_source(mask)
    doc = EditDocument(figure, build_skeleton(figure), size=(w, h), source=source, mask=mask)
    (x, y), (tx, ty) = _scaled(JOINT, 4), _scaled(TARGET, 4)
    doc.apply(Rotation(x, y, tx, ty, ANGLE))
    render_native(doc)  # the one-time look at the source (its kind, its border), cached on the document
    times = {"render": median_ms(lambda: render_native(doc), max(repeats, 5))}
    times["render_cpu"] = _median_cpu_ms(lambda: render_native(doc), max(repeats, 5))
    fresh = []
    for k in range(max(repeats, 5)):  # a new bend each time: its motion and region computed anew
        doc.undo()
        doc.apply(Rotation(x, y, tx, ty, ANGLE + 0.5 * (k + 1)))
        t0 = time.perf_counter()
        render_native(doc)
        fresh.append(1000.0 * (time.perf_counter() - t0))
    times["fresh"] = float(np.median(fresh))
    times["patch"] = median_ms(lambda: render_patch(doc), max(repeats, 5))
    times["box"] = median_ms(lambda: changed_box(doc), max(repeats, 5))
    times["export"] = median_ms(lambda: export_png(doc, folder / "colour.png"), repeats)
    png = folder / "colour-src.png"
    Image.fromarray(source.rgba[..., :3]).save(png)
    times["pil"] = 1000.0 * _pil_roundtrip_s(png, folder / "pil.png")
    return times


def _compression(folder: Path) -> list[list[object]]:
    """Encode time and size of the 13 MP output and of a 2 MP colour picture at zlib levels 1, 3 and 6, and with
    Pillow's ``optimize`` (which forces level 9)."""
    rows = []
    pictures = [("13 MP silhouette", folder / "out-13.png"), ("2 MP colour", folder / "colour-src.png")]
    for label, path in pictures:
        if not path.is_file():
            continue
        with Image.open(path) as im:
            im.load()
            for level, optimize in ((1, False), (3, False), (6, False), (9, True)):
                buf = io.BytesIO()
                t0 = time.perf_counter()
                im.save(buf, format="PNG", compress_level=level, optimize=optimize)
                name = f"{level} + optimize" if optimize else level
                rows.append([label, name, (time.perf_counter() - t0) * 1000.0, len(buf.getvalue()) / 1e6])
    return rows


def run(ctx: Context) -> list[str]:
    from medialedit.core.output.export import PNG_COMPRESS_LEVEL

    repeats = max(1, min(ctx.repeats, 5))
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        rows, notes = _photo_size_rows(folder, ctx.quick)
        t_none, t_none_export, t_none_pil = _no_rotation(folder, repeats)
        colour = _colour_render(folder, repeats)
        compression = _compression(folder)
    return [
        "## Rendering and writing at photo size",
        "",
        "`medialedit deform` on the horse silhouette resized to the size given, one "
        f"{ANGLE:g}-degree bend of the foreleg, in a fresh process: wall time (with Python's start and the "
        "imports), the time inside `main`, Pillow alone decoding and re-encoding the same PNG, and the peak "
        "resident memory.",
        "",
        *table(["image", "wall s", "in main s", "Pillow decode+encode s", "peak MB", "RGBA size MB"], rows),
        "",
        *notes,
        f"- no-rotation render at 4000 x 4000: {t_none:.3f} s (export with encoding {t_none_export:.2f} s; "
        f"Pillow decode+encode {t_none_pil:.2f} s), target <= {NO_ROTATION_TARGET_S:g} s: "
        f"{verdict(t_none, NO_ROTATION_TARGET_S)}",
        f"- colour render of one bend of the 2 MP horse: {colour['render']:.1f} ms (export with encoding "
        f"{colour['export']:.0f} ms; Pillow decode+encode {colour['pil']:.0f} ms), target <= "
        f"{COLOUR_RENDER_TARGET_MS:g} ms: {verdict(colour['render'], COLOUR_RENDER_TARGET_MS)} (CPU time "
        f"{colour['render_cpu']:.1f} ms); the first render "
        f"after a new bend {colour['fresh']:.1f} ms; the editor's `render_patch` "
        f"{colour['patch']:.1f} ms and `changed_box` {colour['box']:.2f} ms",
        "",
        f"PNG compression (written at zlib level {PNG_COMPRESS_LEVEL}):",
        "",
        *table(["picture", "level", "encode ms", "size MB"], compression),
    ]
