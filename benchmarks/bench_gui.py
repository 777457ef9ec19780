"""The editor's drag frame: time from a mouse move event to the repainted preview, with the real widgets.

Offscreen Qt, a 1280 x 800 window on the horse (the default example at 1x, upscaled copies at 2x and 4x). One
click picks the shoulder joint, a press on the foreleg starts the drag; each frame is one mouse move event
(the canvas asks the core for ``Cut.figure_at``) followed by a synchronous repaint of the viewport. Also: a
hover frame (the cursor moving over the figure, no button) and the release (apply + rebuild + render, off the
UI thread, until the window is idle again).
"""

from __future__ import annotations

import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from benchmarks.harness import Context, table, verdict

TARGET_MS = 16.0
JOINT = (268.0, 164.0)
LIMB = (269.0, 250.0)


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
    ctx.shared["gui_drag_ms"] = base["drag"]
    return lines


if __name__ == "__main__":
    print("\n".join(run(Context(quick=True, scales=(1, 2)))))
