"""Helpers of the editor tests: the test figures and the mapping between image and viewport points."""

from __future__ import annotations

import numpy as np
import shapely
from PySide6.QtCore import QPoint, QPointF, Qt

# A T on a 260 x 160 canvas: a horizontal bar (rows 100..120, columns 30..230) and a stem going up from it
# (columns 160..180, rows 40..100). Pixel centres at integers, black figure on white.
T_SIZE = (260, 160)
STEM_COLOUR = (230, 200, 40)  # the colour T's stem (strongly unlike the background)
BAR_COLOUR = (60, 70, 110)  # the colour T's bar (a little unlike it)
BACKGROUND = (20, 30, 60)
JOINT = (170.0, 70.0)  # on the T's stem
TIP = (170.0, 46.0)  # on the stem, beyond the joint


def t_mask() -> np.ndarray:
    mask = np.zeros((T_SIZE[1], T_SIZE[0]), dtype=bool)
    mask[100:121, 30:231] = True
    mask[40:100, 160:181] = True
    return mask


def same_figure(a, b, tol: float = 1e-6) -> bool:
    """Two figures cover the same region (symmetric difference of negligible area)."""
    return shapely.symmetric_difference(a, b).area <= tol * max(a.area, 1.0)


def wait_idle(qtbot, window, timeout: int = 30_000) -> None:
    """Wait until the window's jobs (opening, rotating, rendering, exporting) have finished."""
    qtbot.waitUntil(lambda: window.idle, timeout=timeout)


def view_point(canvas, x: float, y: float) -> QPoint:
    """The viewport pixel showing the image point (x, y)."""
    return canvas.mapFromScene(QPointF(x, y))


def scene_point(canvas, p: QPoint) -> tuple[float, float]:
    """The image point the canvas sees under viewport pixel ``p`` (what a click there means)."""
    s = canvas.mapToScene(p)
    return s.x(), s.y()


def left() -> Qt.MouseButton:
    return Qt.MouseButton.LeftButton


def open_and_wait(qtbot, window, path):
    """Open ``path`` in the window and wait for the document."""
    window.open_path(path)
    wait_idle(qtbot, window)
    assert window.model.document is not None
    return window.model.document


def drag(qtbot, canvas, start: QPoint, end: QPoint, steps: int = 6, finish: bool = True) -> None:
    """Press at ``start``, move in ``steps`` to ``end``, release there (unless ``finish`` is False)."""
    vp = canvas.viewport()
    qtbot.mousePress(vp, left(), pos=start)
    for k in range(1, steps + 1):
        qtbot.mouseMove(vp, start + (end - start) * (k / steps))
    if finish:
        qtbot.mouseRelease(vp, left(), pos=end)
