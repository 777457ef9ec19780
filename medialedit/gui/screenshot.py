"""Screenshots of the real editor window for the README: ``python -m medialedit.gui.screenshot [--out docs]``.

Opens the default example, picks the suggested neck joint with a mouse click, hovers over the head (before:
the fragment that would turn is shaded), drags it down by 45 degrees with mouse events (during), releases
(after: the horse grazing). Runs offscreen unless a display is set.
Writes ``screenshot-before.png``, ``screenshot-drag.png`` and ``screenshot-after.png``.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time
from pathlib import Path

JOINT = (288.0, 84.0)  # the horse's neck (examples/README.md: lower the head to graze)
LIMB = (335.0, 45.0)  # a point on the head
ANGLE = -45.0  # clockwise on screen: the head goes down


def _wait(app, window, timeout: float = 60.0) -> None:
    t0 = time.perf_counter()
    while not window.idle and time.perf_counter() - t0 < timeout:
        app.processEvents()
        time.sleep(0.005)
    app.processEvents()


def _save(widget, path: Path) -> None:
    from PySide6.QtCore import QBuffer, QIODevice

    from medialedit.core.files import write_atomic

    buf = QBuffer()
    buf.open(QIODevice.OpenModeFlag.WriteOnly)
    widget.grab().save(buf, "PNG")
    data = bytes(buf.data())
    write_atomic(path, lambda f: f.write(data))
    print(path)


def _arguments(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="python -m medialedit.gui.screenshot", description=__doc__)
    parser.add_argument("--out", default="docs", help="folder of the PNGs (default docs)")
    parser.add_argument("--image", default=None, help="image to open (default: the bundled example)")
    parser.add_argument(
        "--rotate",
        default=None,
        metavar="X,Y,TX,TY,DEG",
        help="the bend: joint (X, Y), a point (TX, TY) on the limb, angle (default: the horse's head, -45 deg)",
    )
    parser.add_argument("--prefix", default="screenshot", help="file name prefix (default screenshot)")
    return parser.parse_args(argv)


def _pick_and_hover(window, at, joint, limb) -> None:
    """Click the joint; hover over the limb where no other joint is announced (the picture shows the fragment)."""
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest

    vp = window.canvas.viewport()
    QTest.mouseMove(vp, at(*joint))
    QTest.mouseClick(vp, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, at(*joint))
    for dx, dy in [(0, 0), (8, 8), (-8, 8), (8, -8), (-8, -8), (12, 0), (0, 12), (-12, 0), (0, -12)]:
        QTest.mouseMove(vp, at(limb[0] + dx, limb[1] + dy))
        hover = window.model.hover
        if hover is not None and hover.cut is not None and hover.joint_point is None:
            break


def _drag(app, window, at, limb, angle, drag_png: Path) -> tuple[float, float]:
    """Press on the limb and turn it by ``angle`` in 12 moves (saving the middle frame), release with Shift."""
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest

    canvas, vp = window.canvas, window.canvas.viewport()
    sel = window.model.selection
    cx, cy = sel.point.x, sel.point.y
    QTest.mousePress(vp, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, at(*limb))
    steps = 12
    for k in range(1, steps + 1):
        a = math.radians(angle * k / steps)
        dx, dy = limb[0] - cx, limb[1] - cy
        # screen-counter-clockwise turn in y-down numbers
        x, y = cx + dx * math.cos(a) + dy * math.sin(a), cy - dx * math.sin(a) + dy * math.cos(a)
        QTest.mouseMove(vp, at(x, y))
        app.processEvents()
        if k == steps // 2:
            _save(window, drag_png)
    QTest.keyPress(canvas, Qt.Key.Key_Shift, Qt.KeyboardModifier.ShiftModifier)  # snap to a round angle
    QTest.mouseRelease(vp, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.ShiftModifier, at(x, y))
    _wait(app, window)
    return x, y


def main(argv: list[str] | None = None) -> int:
    args = _arguments(argv)
    joint, limb, angle = JOINT, LIMB, ANGLE
    if args.rotate:
        x, y, tx, ty, angle = (float(v) for v in args.rotate.split(","))
        joint, limb = (x, y), (tx, ty)
    if not os.environ.get("DISPLAY"):
        os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

    from PySide6.QtCore import QPointF, QSettings
    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QApplication

    from medialedit.gui.app import default_example
    from medialedit.gui.window import MainWindow

    app = QApplication.instance() or QApplication(sys.argv[:1])
    settings = QSettings(str(Path(tempfile.mkdtemp()) / "s.ini"), QSettings.Format.IniFormat)
    window = MainWindow(settings)
    window.resize(1280, 800)
    window.show()
    app.processEvents()
    window.open_path(args.image or default_example())
    _wait(app, window)
    window.canvas.fit()
    app.processEvents()

    def at(x: float, y: float):
        return window.canvas.mapFromScene(QPointF(x, y))

    _pick_and_hover(window, at, joint, limb)
    window.panel.angle.setValue(angle)  # the panel shows the bend made below
    app.processEvents()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    _save(window, out / f"{args.prefix}-before.png")
    x, y = _drag(app, window, at, limb, angle, out / f"{args.prefix}-drag.png")
    QTest.mouseMove(window.canvas.viewport(), at(x + 40, y))
    app.processEvents()
    _save(window, out / f"{args.prefix}-after.png")
    print(window.undo_stack.undoText(), file=sys.stderr)
    window.undo_stack.setClean()  # a scripted edit: nothing to save, so closing asks nothing
    window.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
