"""The editor's drag frame: time from a mouse move event to the repainted preview, with the real widgets.

Offscreen Qt, a 1280 x 800 window on the horse (the default example at 1x, upscaled copies at 2x and 4x). One
click picks the shoulder joint, a press on the foreleg starts the drag; each frame is one mouse move event
(the canvas asks the core for ``Cut.figure_at``) followed by a synchronous repaint of the viewport. Also: a
hover frame (the cursor moving over the figure, no button) and the release (apply + rebuild + render, off the
UI thread, until the window is idle again).

At photo size (issue 11): the horse resized to 4000 x 3280 (13 MP) and 8000 x 6125 (49 MP), each in a fresh
process (``python -m benchmarks.bench_gui --photo PATH W H`` prints one JSON line): open until the first complete
frame, a 30-degree bend from release until picture, outline and skeleton show it, the drag preview's frame rate
and the process's VmRSS / VmHWM. Targets: 13 MP open <= 2 s, bend <= 1 s, preview >= 30 frames/s; 49 MP open
<= 6 s, bend <= 3 s, resident memory <= 2.5 GB.

The bend along a limb (issue 14): the horse at 3x (1.2 MP), the shoulder picked, an Alt+press on the foreleg
at ``BEND_END``; the first move makes the bend's cut (once per drag); each frame is one mouse move about the
joint (the core's ``BendCut.figure_at`` and the pieces' motions) plus a synchronous repaint of the preview (the
picture's pieces moved and the outline). Target: <= 16 ms a frame.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from benchmarks.harness import Context, horse_mask, table, verdict

TARGET_MS = 16.0
JOINT = (268.0, 164.0)
LIMB = (269.0, 250.0)
#: The photo-size rows (issue 11): name, (width, height), targets (open ms, bend ms, preview frames/s, RSS MB).
PHOTO_ROWS = (
    ("13 MP", (4000, 3280), {"open": 2000.0, "bend": 1000.0, "fps": 30.0}),
    ("49 MP", (8000, 6125), {"open": 6000.0, "bend": 3000.0, "rss": 2500.0}),
)
PHOTO_FRAMES = 40
#: The bend row: the end point on the foreleg (at 1x), the scale (1.2 MP) and the frame target.
BEND_END = (269.0, 235.0)
BEND_SCALE = 3


def _image(scale: int, folder: Path, ctx: Context) -> str:
    from PIL import Image

    if scale == 1:
        from medialedit.gui.app import default_example

        return default_example()
    path = folder / f"horse-{scale}x.png"
    Image.fromarray(np.where(ctx.mask(scale), 0, 255).astype(np.uint8), mode="L").save(path)
    return str(path)


def _measure(path: str, frames: int, scale: int) -> dict[str, float]:
    from PySide6.QtCore import QPointF, QSettings, Qt
    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QApplication

    from medialedit.gui.window import MainWindow

    app = QApplication.instance() or QApplication([])
    settings = QSettings(str(Path(tempfile.mkdtemp()) / "s.ini"), QSettings.Format.IniFormat)
    window = MainWindow(settings)
    window.resize(1280, 800)
    window.show()

    def wait() -> float:
        t0 = time.perf_counter()
        while not window.idle:
            app.processEvents()
            time.sleep(0.0005)
        app.processEvents()
        return (time.perf_counter() - t0) * 1000.0

    window.open_path(path)
    open_ms = wait()
    window.canvas.fit()
    app.processEvents()
    canvas, vp = window.canvas, window.canvas.viewport()
    at = lambda x, y: canvas.mapFromScene(QPointF(x * scale, y * scale))  # noqa: E731
    left, none = Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier

    # hover frames: the cursor over the figure before anything is selected
    hover = []
    for k in range(frames):
        t0 = time.perf_counter()
        QTest.mouseMove(vp, at(230 + 40 * math.cos(k / 5), 200 + 30 * math.sin(k / 5)))
        vp.repaint()
        hover.append((time.perf_counter() - t0) * 1000.0)

    QTest.mouseClick(vp, left, none, at(*JOINT))
    sel = window.model.selection
    cx, cy = sel.point.x / scale, sel.point.y / scale
    QTest.mousePress(vp, left, none, at(*LIMB))
    QTest.mouseMove(vp, at(LIMB[0] + 3, LIMB[1]))  # starts the drag (cut made once)
    drag = []
    for k in range(frames):
        a = math.radians(40.0 * math.sin(2 * math.pi * k / frames))
        dx, dy = LIMB[0] - cx, LIMB[1] - cy
        p = at(cx + dx * math.cos(a) + dy * math.sin(a), cy - dx * math.sin(a) + dy * math.cos(a))
        t0 = time.perf_counter()
        QTest.mouseMove(vp, p)
        vp.repaint()
        drag.append((time.perf_counter() - t0) * 1000.0)
    t0 = time.perf_counter()
    QTest.mouseRelease(vp, left, none, p)
    wait()
    release_ms = (time.perf_counter() - t0) * 1000.0
    window.undo_stack.setClean()  # a scripted edit: nothing to save, so closing asks nothing
    window.close()
    window.deleteLater()
    app.processEvents()
    return {
        "open": open_ms,
        "hover": float(np.median(hover)),
        "drag": float(np.median(drag)),
        "drag95": float(np.percentile(drag, 95)),
        "dragmax": float(np.max(drag)),
        "release": release_ms,
    }


def _measure_bend(path: str, frames: int, scale: int) -> dict[str, float]:
    """The Alt+drag bend preview on the real window: the cut (first move), the frames, the release."""
    from PySide6.QtCore import QPointF, QSettings, Qt
    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QApplication

    from medialedit.gui.window import MainWindow

    app = QApplication.instance() or QApplication([])
    window = MainWindow(QSettings(str(Path(tempfile.mkdtemp()) / "s.ini"), QSettings.Format.IniFormat))
    window.resize(1280, 800)
    window.show()

    def wait() -> None:
        while not window.idle:
            app.processEvents()
            time.sleep(0.0005)
        app.processEvents()

    window.open_path(path)
    wait()
    window.canvas.fit()
    app.processEvents()
    canvas, vp = window.canvas, window.canvas.viewport()
    at = lambda x, y: canvas.mapFromScene(QPointF(x * scale, y * scale))  # noqa: E731
    left, alt = Qt.MouseButton.LeftButton, Qt.KeyboardModifier.AltModifier
    QTest.mouseClick(vp, left, Qt.KeyboardModifier.NoModifier, at(*JOINT))
    cx, cy = (v / scale for v in window.model.selection.centre)
    QTest.mousePress(vp, left, alt, at(*BEND_END))
    t0 = time.perf_counter()
    QTest.mouseMove(vp, at(BEND_END[0] + 3, BEND_END[1]))  # starts the bend: its cut, once per drag
    vp.repaint()
    cut_ms = (time.perf_counter() - t0) * 1000.0
    links = window.model.chain.preview.cut.k
    drag = []
    for k in range(frames):
        a = math.radians(30.0 * math.sin(2 * math.pi * (k + 1) / frames))
        dx, dy = BEND_END[0] - cx, BEND_END[1] - cy
        p = at(cx + dx * math.cos(a) + dy * math.sin(a), cy - dx * math.sin(a) + dy * math.cos(a))
        t1 = time.perf_counter()
        QTest.mouseMove(vp, p)
        vp.repaint()
        drag.append((time.perf_counter() - t1) * 1000.0)
    QTest.mouseMove(vp, at(*_turned((cx, cy), BEND_END, 20.0)))
    t1 = time.perf_counter()
    QTest.mouseRelease(vp, left, alt, at(*_turned((cx, cy), BEND_END, 20.0)))
    wait()
    release_ms = (time.perf_counter() - t1) * 1000.0
    applied = len(window.model.document.operations) == 1
    window.undo_stack.setClean()
    window.close()
    window.deleteLater()
    app.processEvents()
    return {"cut": cut_ms, "links": links, "drag": float(np.median(drag)), "drag95": float(np.percentile(drag, 95)),
            "dragmax": float(np.max(drag)), "release": release_ms, "applied": float(applied)}


def _turned(centre: tuple[float, float], point: tuple[float, float], degrees: float) -> tuple[float, float]:
    """``point`` turned about ``centre`` by ``degrees`` counter-clockwise on screen (y down)."""
    a = math.radians(degrees)
    dx, dy = point[0] - centre[0], point[1] - centre[1]
    return centre[0] + dx * math.cos(a) + dy * math.sin(a), centre[1] - dx * math.sin(a) + dy * math.cos(a)


def _photo_png(size: tuple[int, int], folder: Path) -> str:
    """The horse (black on white, L) resized by nearest neighbour to ``size`` (w, h), written once as a PNG."""
    from PIL import Image

    w, h = size
    path = folder / f"horse-{w}x{h}.png"
    if not path.is_file():
        mask = horse_mask(1)
        rows = (np.arange(h) * mask.shape[0] // h).astype(np.intp)
        cols = (np.arange(w) * mask.shape[1] // w).astype(np.intp)
        Image.fromarray(np.where(mask[rows][:, cols], 0, 255).astype(np.uint8), mode="L").save(path, compress_level=1)
    return str(path)


def _memory_mb() -> tuple[float, float]:
    """(VmRSS, VmHWM) of this process in MB."""
    found = {}
    with open("/proc/self/status") as f:
        for line in f:
            key = line.split(":", 1)[0]
            if key in ("VmRSS", "VmHWM"):
                found[key] = int(line.split()[1]) / 1024.0
    return found.get("VmRSS", float("nan")), found.get("VmHWM", float("nan"))


def _measure_photo(path: str, w: int, h: int, frames: int = PHOTO_FRAMES) -> dict[str, float]:
    """One photo-size row, in this (fresh) process: open until the first complete frame, the drag preview's
    frame rate, a bend from release until picture, outline and skeleton show the new document, and memory."""
    from PySide6.QtCore import QPointF, QSettings, Qt
    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QApplication

    from medialedit.gui.window import MainWindow

    app = QApplication.instance() or QApplication([])
    settings = QSettings(str(Path(tempfile.mkdtemp()) / "s.ini"), QSettings.Format.IniFormat)
    settings.setValue("open/max_pixels", w * h)  # opened as it is, not offered reduced
    window = MainWindow(settings)
    window.resize(1280, 800)
    window.show()
    app.processEvents()
    canvas, vp = window.canvas, window.canvas.viewport()

    def wait() -> None:
        while not window.idle:
            app.processEvents()
            time.sleep(0.0005)
        app.processEvents()
        vp.repaint()  # the frame that shows the result

    t0 = time.perf_counter()
    window.open_path(path)
    wait()
    open_ms = (time.perf_counter() - t0) * 1000.0
    mask = horse_mask(1)
    sx, sy = w / mask.shape[1], h / mask.shape[0]
    at = lambda x, y: canvas.mapFromScene(QPointF(x * sx, y * sy))  # noqa: E731
    left, none = Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier
    QTest.mouseClick(vp, left, none, at(*JOINT))
    sel = window.model.selection
    cx, cy = sel.point.x / sx, sel.point.y / sy
    QTest.mousePress(vp, left, none, at(*LIMB))
    QTest.mouseMove(vp, at(LIMB[0] + 3, LIMB[1]))  # starts the drag (cut made once)
    drag = []
    for k in range(frames):
        a = math.radians(-30.0 * (k + 1) / frames)
        dx, dy = LIMB[0] - cx, LIMB[1] - cy
        p = at(cx + dx * math.cos(a) + dy * math.sin(a), cy - dx * math.sin(a) + dy * math.cos(a))
        t1 = time.perf_counter()
        QTest.mouseMove(vp, p)
        vp.repaint()
        drag.append((time.perf_counter() - t1) * 1000.0)
    before = window.model.document
    t1 = time.perf_counter()
    QTest.mouseRelease(vp, left, none, p)
    wait()
    bend_ms = (time.perf_counter() - t1) * 1000.0
    doc = window.model.doc
    applied = doc.document is not before and doc.image_document is doc.document
    rss, hwm = _memory_mb()
    window.undo_stack.setClean()
    window.close()
    return {
        "open": open_ms,
        "drag": float(np.median(drag)),
        "fps": 1000.0 / float(np.median(drag)),
        "bend": bend_ms,
        "applied": float(applied),
        "rss": rss,
        "hwm": hwm,
    }


def _photo_rows(quick: bool) -> tuple[list[list[object]], list[str]]:
    """The photo-size table rows and the verdict lines, each row measured in a fresh process."""
    folder = Path(tempfile.mkdtemp())
    rows, verdicts = [], []
    env = dict(os.environ, QT_QPA_PLATFORM=os.environ.get("QT_QPA_PLATFORM", "offscreen"))
    for name, size, targets in PHOTO_ROWS[:1] if quick else PHOTO_ROWS:
        path = _photo_png(size, folder)
        res = subprocess.run(
            [sys.executable, "-m", "benchmarks.bench_gui", "--photo", path, str(size[0]), str(size[1])],
            capture_output=True, text=True, check=True, timeout=1800, env=env,
        )
        r = json.loads(res.stdout.strip().splitlines()[-1])
        rows.append([name, f"{size[0]} x {size[1]}", r["open"], r["bend"], r["drag"], r["fps"], r["rss"], r["hwm"]])
        checks = [("open", r["open"], targets["open"], True, "ms"), ("bend", r["bend"], targets["bend"], True, "ms")]
        if "fps" in targets:
            checks.append(("drag preview", r["fps"], targets["fps"], False, "frames/s"))
        if "rss" in targets:
            checks.append(("resident memory (VmHWM)", r["hwm"], targets["rss"], True, "MB"))
        for what, value, target, at_most, unit in checks:
            sign = "<=" if at_most else ">="
            verdicts.append(f"- {name} {what}: {value:.0f} {unit}, target {sign} {target:g} {unit}: "
                            f"**{verdict(value, target, at_most=at_most)}**")
        if not r["applied"]:
            verdicts.append(f"- {name}: the bend was NOT applied (the row measures nothing)")
    return rows, verdicts


def run(ctx: Context) -> list[str]:
    """Markdown lines of the GUI section."""
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    frames = 30 if ctx.quick else 90
    scales = [s for s in ctx.scales if s <= 4]
    folder = Path(tempfile.mkdtemp())
    rows, results = [], {}
    for scale in scales:
        r = _measure(_image(scale, folder, ctx), frames, scale)
        results[scale] = r
        rows.append([f"{scale}x", r["open"], r["hover"], r["drag"], r["drag95"], r["dragmax"], r["release"]])
    base = results[scales[0]]
    lines = [
        "## Editor (bench_gui)",
        "",
        "Real widgets, offscreen, 1280 x 800 window, horse; a frame is one mouse move event plus a synchronous "
        f"repaint of the canvas ({frames} frames per row; drag turns the foreleg back and forth by up to 40 deg).",
        "Open and release run off the UI thread; their times are until the window is idle again.",
        "",
        *table(
            ["scale", "open ms", "hover frame ms", "drag frame ms (median)", "drag p95", "drag max", "release ms"],
            rows,
        ),
        "",
        f"Drag frame on the default example: {base['drag']:.2f} ms median, {base['drag95']:.2f} ms p95; "
        f"target <= {TARGET_MS:g} ms: **{verdict(base['drag95'], TARGET_MS)}** (judged on the p95).",
    ]
    bend = _measure_bend(_image(BEND_SCALE, folder, ctx), frames, BEND_SCALE)
    h, w = ctx.mask(BEND_SCALE).shape
    lines += [
        "",
        "### Bend preview (issue 14)",
        "",
        f"Alt+drag along the foreleg on the horse at {BEND_SCALE}x ({w} x {h}, {w * h / 1e6:.2f} MP), "
        f"{bend['links']:.0f} links; the first move makes the cut (once per drag); a frame is one mouse move plus a "
        f"synchronous repaint ({frames} frames, up to 30 deg about the joint); release until the window is idle.",
        "",
        *table(["pixels", "cut ms (first move)", "frame ms (median)", "frame p95", "frame max", "release ms"],
               [[f"{w} x {h}", bend["cut"], bend["drag"], bend["drag95"], bend["dragmax"], bend["release"]]]),
        "",
        f"Bend preview frame at {w * h / 1e6:.1f} MP: {bend['drag']:.2f} ms median, {bend['drag95']:.2f} ms p95; "
        f"target <= {TARGET_MS:g} ms: **{verdict(bend['drag95'], TARGET_MS)}** (judged on the p95)"
        + ("" if bend["applied"] else "; the bend was NOT applied (the row measures nothing)") + ".",
    ]
    photo, verdicts = _photo_rows(ctx.quick)
    lines += [
        "",
        "### At photo size (issue 11)",
        "",
        "The horse resized (nearest neighbour) and written once as a PNG; each row in a fresh process (memory is "
        "that process's). Open: from `open_path` until the first complete frame. Bend: from the release of a "
        "30-degree drag of the foreleg until picture, outline and skeleton show the new document (repainted). "
        f"Drag: one mouse move plus a synchronous repaint ({PHOTO_FRAMES} frames).",
        "",
        *table(["size", "pixels", "open ms", "bend ms", "drag frame ms", "preview frames/s", "VmRSS MB",
                "VmHWM MB"], photo),
        "",
        *verdicts,
    ]
    ctx.shared["gui_drag_ms"] = base["drag"]
    return lines


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "--photo":
        print(json.dumps(_measure_photo(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]))))
    else:
        print("\n".join(run(Context(quick=True, scales=(1, 2)))))
