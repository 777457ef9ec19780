"""More of the real window: binarization of colour images, the texture moving in the drag preview, refusals
(a joint on a loop, a drag without a joint), panning with space, and ``run_editor``."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from PySide6.QtCore import QPoint, QSettings, Qt, QTimer
from PySide6.QtWidgets import QApplication

from medialedit.core.edit import EditDocument
from medialedit.core.raster import MaskOptions
from medialedit.core.shape import rotate_points
from tests.gui._gui import (
    BACKGROUND,
    JOINT,
    STEM_COLOUR,
    TIP,
    drag,
    left,
    open_and_wait,
    same_figure,
    view_point,
    wait_idle,
)


def rebuild(qtbot, window, threshold, invert):
    panel = window.panel
    panel.auto_threshold.setChecked(threshold is None)
    if threshold is not None:
        panel.threshold.setValue(threshold)
    panel.invert.setChecked(invert)
    qtbot.mouseClick(panel.binarize_button, left())
    wait_idle(qtbot, window)
    return window.model.document


def test_binarization_options_rebuild_the_figure_as_the_core_does(qtbot, window, colour_png, messages):
    first = open_and_wait(qtbot, window, colour_png)
    assert window.panel.mask_box.isEnabled()
    loose = rebuild(qtbot, window, 0.05, False)  # stem and bar
    tight = rebuild(qtbot, window, 0.3, False)  # the stem only
    for doc, t in ((loose, 0.05), (tight, 0.3)):
        assert doc.mask_options == MaskOptions(threshold=t, invert=False)
        assert same_figure(doc.figure, EditDocument.from_image(colour_png, MaskOptions(threshold=t)).figure)
    assert tight.figure.area < 0.5 * loose.figure.area
    inverted = rebuild(qtbot, window, 0.3, True)
    oracle = EditDocument.from_image(colour_png, MaskOptions(threshold=0.3, invert=True))
    assert same_figure(inverted.figure, oracle.figure) and inverted.figure.area > tight.figure.area
    assert messages == []
    # each rebuild is an undo entry; undo goes back through them to the first document
    for expected in (tight, loose, first):
        window.act_undo.trigger()
        wait_idle(qtbot, window)
        assert window.model.document is expected


def test_colour_texture_moves_in_the_drag_preview(qtbot, window, colour_png):
    open_and_wait(qtbot, window, colour_png)
    rebuild(qtbot, window, 0.05, False)
    canvas = window.canvas
    qtbot.mouseClick(canvas.viewport(), left(), pos=view_point(canvas, *JOINT))
    start, end = view_point(canvas, *TIP), view_point(canvas, 215.0, 70.0)
    drag(qtbot, canvas, start, end, finish=False)
    preview = window.model.preview
    assert preview is not None and -100 < preview.angle < -60
    probe = np.array([[164.0, 52.0]])  # inside the stem near its tip, off its skeleton line, before the turn
    turned = rotate_points(probe, preview.cut.centre, preview.angle)[0]
    assert not preview.cut.moving.buffer(2).contains(shapely.Point(*turned))  # it has left the old place
    shot = canvas.viewport().grab().toImage()

    def colour_at(x, y):
        c = shot.pixelColor(view_point(canvas, x, y))
        return np.array([c.red(), c.green(), c.blue()])

    assert np.abs(colour_at(*turned) - STEM_COLOUR).max() < 40  # the stem's texture is drawn turned
    assert np.abs(colour_at(*probe[0]) - BACKGROUND).max() < 40  # its old place shows the background
    qtbot.keyClick(canvas, Qt.Key.Key_Escape)
    qtbot.mouseRelease(canvas.viewport(), left(), pos=end)
    wait_idle(qtbot, window)
    assert window.model.document.operations == ()


def test_joint_on_a_loop_and_drag_without_joint_are_refused(qtbot, window, ring_png, messages):
    """Issue "the editor in real use", item 4: no modal box for natural moves. A drag before any joint is picked
    picks the joint nearest to the press; a joint on a loop is shown as not bendable while hovering (cursor,
    status text, from the core's pick) and a drag there says so in the status bar."""
    doc = open_and_wait(qtbot, window, ring_png)
    canvas = window.canvas
    vp = canvas.viewport()
    before = doc.figure
    bar = window.statusBar()
    qtbot.mouseMove(vp, view_point(canvas, 60, 14))  # on the ring: its joints lie on the loop
    hover = window.model.hover
    assert hover is not None and hover.joint is not None and "loop" in hover.refusal
    assert vp.cursor().shape() == Qt.CursorShape.ForbiddenCursor
    assert bar.currentMessage().startswith("Not bendable") and "loop" in bar.currentMessage()
    drag(qtbot, canvas, view_point(canvas, 60, 15), view_point(canvas, 90, 20))  # nothing selected yet
    wait_idle(qtbot, window)
    assert window.model.selection is not None  # the joint nearest to the press was picked
    assert "loop" in bar.currentMessage() and window.model.preview is None
    qtbot.mouseClick(vp, left(), pos=view_point(canvas, 60, 22.5))
    assert window.model.selection is not None
    drag(qtbot, canvas, view_point(canvas, 60, 14), view_point(canvas, 90, 20))
    wait_idle(qtbot, window)
    assert "loop" in bar.currentMessage()
    assert window.model.document is doc and doc.operations == () and same_figure(doc.figure, before)
    # a click on nothing clears the selection and says so in the status bar
    qtbot.mouseClick(vp, left(), pos=view_point(canvas, 2, 2))
    assert window.model.selection is None and "nothing under the cursor" in window.statusBar().currentMessage()
    assert messages == []  # not one box


def test_drag_before_picking_turns_the_joint_nearest_to_the_press(qtbot, window, t_png, messages):
    doc = open_and_wait(qtbot, window, t_png)
    canvas = window.canvas
    assert window.model.selection is None
    drag(qtbot, canvas, view_point(canvas, *TIP), view_point(canvas, 215.0, 70.0))
    wait_idle(qtbot, window)
    assert messages == [] and len(window.model.document.operations) == 1 and doc.operations == ()


def test_space_and_drag_pans_without_editing(qtbot, window, t_png):
    doc = open_and_wait(qtbot, window, t_png)
    canvas = window.canvas
    canvas.zoom(3.0)
    vp = canvas.viewport()
    h, v = canvas.horizontalScrollBar().value(), canvas.verticalScrollBar().value()
    qtbot.keyPress(canvas, Qt.Key.Key_Space)
    p = view_point(canvas, *JOINT)
    qtbot.mousePress(vp, left(), pos=p)
    qtbot.mouseMove(vp, p + QPoint(60, 30))
    qtbot.mouseRelease(vp, left(), pos=p + QPoint(60, 30))
    qtbot.keyRelease(canvas, Qt.Key.Key_Space)
    assert (canvas.horizontalScrollBar().value(), canvas.verticalScrollBar().value()) == (h - 60, v - 30)
    assert window.model.selection is None and window.model.preview is None and doc.operations == ()


def test_run_editor_opens_the_default_example(qtbot, tmp_path, monkeypatch):
    """``run_editor(None)`` shows a window on the default example and returns the event loop's status. The loop
    is replaced by one that runs until the window is idle (quitting the test's application would break it)."""
    from medialedit.gui import app as app_module
    from medialedit.gui.window import MainWindow

    for fmt in (QSettings.Format.NativeFormat, QSettings.Format.IniFormat):
        QSettings.setPath(fmt, QSettings.Scope.UserScope, str(tmp_path))
    seen = {}

    def loop(app):
        windows = [w for w in QApplication.topLevelWidgets() if isinstance(w, MainWindow) and w.isVisible()]
        assert len(windows) == 1
        w = windows[0]
        qtbot.addWidget(w)
        qtbot.waitUntil(lambda: w.idle and w.model.document is not None, timeout=30_000)
        seen.update(path=w.files.current_path, title=w.windowTitle(), image=w.model.doc.image is not None)
        w.close()
        return 7

    monkeypatch.setattr(QApplication, "exec", loop)
    assert app_module.run_editor(None) == 7
    assert seen["path"] == app_module.default_example() and seen["image"]
    assert "horse" in seen["title"]


@pytest.mark.parametrize("missing_example", [True])
def test_default_example_falls_back_to_skimage(tmp_path, monkeypatch, missing_example):
    from PIL import Image
    from skimage import data

    from medialedit.gui import app as app_module

    monkeypatch.setattr(app_module, "REPO_EXAMPLES", tmp_path / "nowhere")
    monkeypatch.setattr(app_module.tempfile, "gettempdir", lambda: str(tmp_path))
    path = app_module.default_example()
    pixels = np.asarray(Image.open(path))
    assert pixels.shape == data.horse().shape
    assert np.array_equal(pixels == 0, ~data.horse())  # the horse black on white


def test_slow_work_runs_off_the_ui_thread(qtbot, window, t_png, monkeypatch):
    """While a slow open runs, the UI thread keeps handling events, the busy indicator shows and edits wait."""
    import threading
    import time

    real = EditDocument.from_image
    threads = []

    def slow(path, mask_options=None, **options):
        threads.append(threading.current_thread())
        time.sleep(0.6)
        return real(path, mask_options, **options)

    monkeypatch.setattr(EditDocument, "from_image", staticmethod(slow))
    t0 = time.perf_counter()
    window.open_path(t_png)
    assert time.perf_counter() - t0 < 0.3  # returned at once
    assert window.busy and window.busy_bar.isVisible() and not window.act_undo.isEnabled()
    ticks = []
    timer = QTimer()
    timer.timeout.connect(lambda: ticks.append(time.perf_counter()))
    timer.start(20)
    wait_idle(qtbot, window)
    timer.stop()
    assert len(ticks) >= 10  # the event loop ran all along
    assert threads and threads[0] is not threading.main_thread()
    assert window.model.document is not None and not window.busy_bar.isVisible()
