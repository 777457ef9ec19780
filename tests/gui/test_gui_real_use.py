"""The editor in real use (the issue of that name), items 2 to 8, on real widgets (offscreen).

Oracles: the grabbed pixels of the canvas (before and after a zoom in and out: the same picture), the core's
``resolve_joint`` and ``render`` on the document shown, the files written, Pillow reading an image's size, and
the widgets' own state (status bar, labels, tooltips, menus).
"""

from __future__ import annotations

import time

import numpy as np
import pytest
from PIL import Image
from PySide6.QtCore import Qt
from PySide6.QtGui import QImage, QStatusTipEvent
from PySide6.QtWidgets import QApplication, QFileDialog, QMessageBox

from medialedit.core.deform import resolve_joint
from medialedit.core.deform.shown import point_is_shown
from medialedit.core.edit import EditDocument, Rotation
from medialedit.gui import edits as edits_module
from medialedit.gui.app import REPO_EXAMPLES
from medialedit.gui.file_control import UNTITLED_DRAWING
from medialedit.gui.state import Mode
from medialedit.gui.status import HINTS
from medialedit.gui.window import MainWindow
from tests.gui._gui import JOINT, TIP, drag, left, open_and_wait, view_point, wait_idle

B = QMessageBox.StandardButton


def grab(canvas) -> np.ndarray:
    QApplication.processEvents()
    image = canvas.viewport().grab().toImage().convertToFormat(QImage.Format.Format_RGBA8888)
    h, w = image.height(), image.width()
    data = np.frombuffer(bytes(image.constBits()), np.uint8, count=image.sizeInBytes())
    return data.reshape(h, image.bytesPerLine())[:, : 4 * w].reshape(h, w, 4).copy()


def assert_zoom_round_trip_same(qtbot, canvas) -> None:
    """What the canvas shows now is what it shows after a zoom in and out (a stale layer would not be)."""
    before = grab(canvas)
    canvas.zoom(2.0)
    qtbot.wait(20)
    canvas.zoom(0.5)
    after = grab(canvas)
    assert int(np.any(before != after, axis=2).sum()) == 0


def draw(qtbot, window, corners) -> None:
    canvas, vp = window.canvas, window.canvas.viewport()
    window.act_draw.trigger()
    for c in corners:
        qtbot.mouseClick(vp, left(), pos=view_point(canvas, *c))
    qtbot.keyClick(canvas, Qt.Key.Key_Return)
    wait_idle(qtbot, window)


PENTAGON = [(40, 30), (120, 30), (150, 90), (120, 140), (40, 140)]


# ---------------------------------------------------------------- item 2: no stale skeleton on screen
def test_drawing_over_an_image_and_its_undo_redo_show_the_new_skeleton(qtbot, window, t_png):
    open_and_wait(qtbot, window, t_png)
    draw(qtbot, window, PENTAGON)
    assert window.model.document.drawn is not None
    assert_zoom_round_trip_same(qtbot, window.canvas)
    for action in (window.act_undo, window.act_redo):
        action.trigger()
        wait_idle(qtbot, window)
        assert_zoom_round_trip_same(qtbot, window.canvas)


def test_binarize_invert_rebuild_shows_the_new_skeleton(qtbot, window, colour_png):
    open_and_wait(qtbot, window, colour_png)
    panel = window.panel
    panel.auto_threshold.setChecked(False)
    panel.threshold.setValue(0.3)
    qtbot.mouseClick(panel.binarize_button, left())
    wait_idle(qtbot, window)
    assert_zoom_round_trip_same(qtbot, window.canvas)
    panel.invert.setChecked(True)
    qtbot.mouseClick(panel.binarize_button, left())
    wait_idle(qtbot, window)
    assert window.model.document.mask_options.invert
    assert_zoom_round_trip_same(qtbot, window.canvas)


# ---------------------------------------------------------------- item 3: honest times, progress, cancel
def _slow_render(monkeypatch, seconds: float) -> None:
    real = edits_module.make_picture

    def slow(document):
        time.sleep(seconds)
        return real(document)

    monkeypatch.setattr(edits_module, "make_picture", slow)


def test_the_status_bar_reports_the_total_time(qtbot, window, t_png, monkeypatch):
    open_and_wait(qtbot, window, t_png)
    _slow_render(monkeypatch, 0.4)
    window.edits.apply_rotation(Rotation(*JOINT, *TIP, 30.0))
    wait_idle(qtbot, window)
    text = window.statusBar().currentMessage()
    ms = float(text.rsplit("done in ", 1)[1].split(" ms")[0])
    assert ms >= 400.0, text  # the picture's rendering is part of the wait
    assert float(window.panel.info_labels["rebuild"].text().split()[0]) >= 400.0


def test_a_long_rotation_shows_progress_and_cancel_leaves_the_document(qtbot, window, t_png, monkeypatch):
    doc = open_and_wait(qtbot, window, t_png)
    _slow_render(monkeypatch, 1.5)
    window.edits.apply_rotation(Rotation(*JOINT, *TIP, 30.0))
    qtbot.waitUntil(lambda: window.cancel_button.isVisible(), timeout=3000)
    bar = window.busy_bar
    assert bar.isVisible() and bar.maximum() == 1000 and bar.value() > 0  # determinate, past the rebuild
    assert "Bending" in bar.format()
    qtbot.mouseClick(window.cancel_button, left())
    assert not window.busy and window.model.document is doc and window.undo_stack.count() == 0
    assert not window.cancel_button.isVisible()
    time.sleep(1.6)  # the work ends meanwhile: its result is dropped
    QApplication.processEvents()
    assert window.model.document is doc and doc.operations == () and window.undo_stack.count() == 0


def test_cancelling_an_open_keeps_the_document(qtbot, window, t_png, colour_png, monkeypatch):
    doc = open_and_wait(qtbot, window, t_png)
    _slow_render(monkeypatch, 1.2)
    window.open_path(colour_png)
    qtbot.waitUntil(lambda: window.cancel_button.isVisible(), timeout=3000)
    window.cancel_job()
    time.sleep(1.3)
    QApplication.processEvents()
    assert window.model.document is doc and window.files.current_path == t_png


def test_picture_outline_and_skeleton_always_show_one_document(qtbot, window, t_png):
    open_and_wait(qtbot, window, t_png)
    seen = []
    window.signals.document_changed.connect(
        lambda: seen.append(window.model.document is None or window.model.doc.image_document is window.model.document)
    )
    window.edits.apply_rotation(Rotation(*JOINT, *TIP, 30.0))
    wait_idle(qtbot, window)
    window.pictures.clear()  # undo and redo must render first, then show both
    for action in (window.act_undo, window.act_redo, window.act_undo):
        action.trigger()
        wait_idle(qtbot, window)
    draw(qtbot, window, PENTAGON)
    assert len(seen) >= 5 and all(seen), seen


def test_an_image_over_the_pixel_limit_is_offered_reduced(qtbot, window, t_png, monkeypatch, tmp_path):
    asked = []

    def question(parent, title, text, buttons=None, default=None):
        asked.append(text)
        return B.Yes

    monkeypatch.setattr(QMessageBox, "question", staticmethod(question))
    window.files.set_pixel_limit(10_000)  # a preference: the T's 260 x 160 = 41,600 pixels are above it
    assert MainWindow(window.settings).files.pixel_limit == 10_000
    window.open_path(t_png)
    wait_idle(qtbot, window)
    wait_idle(qtbot, window)
    assert len(asked) == 1 and "factor of 3" in asked[0] and "--max-pixels" not in asked[0]
    doc = window.model.document
    assert doc is not None and doc.size == (87, 54)
    small = np.asarray(Image.open(t_png).reduce(3))
    assert doc.mask.shape == small.shape and "reduced 1/3" in window.windowTitle()


# ---------------------------------------------------------------- item 4: no modal boxes, the shown skeleton
def test_on_the_key_what_is_shown_is_what_turns(qtbot, window, messages):
    open_and_wait(qtbot, window, str(REPO_EXAMPLES / "key.png"))
    canvas, m = window.canvas, window.model
    sk = m.document.skeleton
    collar = (194.0, 144.0)  # the full skeleton snaps to a hidden spur here; the pruned one shows the collar
    assert not point_is_shown(sk, resolve_joint(sk, *collar, 300.0, 150.0).point, m.view.shown_edges)
    qtbot.mouseClick(canvas.viewport(), left(), pos=view_point(canvas, *collar))
    sel = m.selection
    assert sel is not None and point_is_shown(sk, sel.point, m.view.shown_edges) and sel.bendable
    start, end = view_point(canvas, 300, 150), view_point(canvas, 300, 190)
    drag(qtbot, canvas, start, end, finish=False)
    shown = canvas.overlay.shown_joint()
    preview = m.preview
    assert preview is not None and preview.cut.joint.point == shown.point
    qtbot.mouseRelease(canvas.viewport(), left(), pos=end)
    wait_idle(qtbot, window)
    step = m.document.steps[-1]
    assert step.cut.joint.point == shown.point and step.cut.joint.side == shown.side
    assert step.rotation.snap == 0.0 and messages == []
    assert step.cut.moving.area < 0.6 * window.model.document.figure.area  # not the whole key


def test_on_the_key_the_bow_is_not_bendable_and_the_full_skeleton_picks_hidden_branches(qtbot, window, messages):
    doc = open_and_wait(qtbot, window, str(REPO_EXAMPLES / "key.png"))
    canvas, m = window.canvas, window.model
    bow = (45.0, 150.0)
    qtbot.mouseMove(canvas.viewport(), view_point(canvas, *bow))
    assert m.hover.joint is not None and "loop" in m.hover.refusal
    drag(qtbot, canvas, view_point(canvas, *bow), view_point(canvas, 110, 190))
    wait_idle(qtbot, window)
    assert m.document is doc and doc.operations == () and messages == []  # the whole key did not turn
    assert "loop" in window.statusBar().currentMessage()
    window.layer_actions["full"].trigger()  # the full skeleton shows: its hidden branches can be picked
    qtbot.mouseClick(canvas.viewport(), left(), pos=view_point(canvas, *bow))
    sel = m.selection
    sx, sy = canvas.mapToScene(view_point(canvas, *bow)).toTuple()
    assert sel.snap == 4.0 and sel.point == resolve_joint(doc.skeleton, sx, sy, *sel.target).point
    assert not point_is_shown(doc.skeleton, sel.point, m.view.shown_edges)


# ---------------------------------------------------------------- item 5: documents and names
def test_a_drawing_is_its_own_document_on_a_fitted_sheet(qtbot, window, t_png):
    open_and_wait(qtbot, window, t_png)
    draw(qtbot, window, PENTAGON)
    assert window.files.current_path is None and UNTITLED_DRAWING in window.windowTitle()
    window.act_undo.trigger()
    wait_idle(qtbot, window)
    assert window.files.current_path == t_png and "tee.png" in window.windowTitle()
    window.act_new.trigger()
    assert window.model.doc.blank_size == window.canvas.sheet_size()
    assert window.canvas.paper_item.rect().width() == window.model.doc.blank_size[0]
    assert all(label.text() == "-" for label in window.panel.info_labels.values())
    w, h = window.model.doc.blank_size
    draw(qtbot, window, [(0.2 * w, 0.2 * h), (0.6 * w, 0.25 * h), (0.4 * w, 0.7 * h)])
    assert window.model.document.size == (w, h)
    scale = window.canvas.scale_factor()
    window.canvas.fit()
    assert window.canvas.scale_factor() == pytest.approx(scale)  # fitted once the polygon was closed


def test_save_in_place_save_as_names_and_extensions(qtbot, window, t_png, tmp_path, monkeypatch):
    defaults, replies = [], []

    def save_dialog(parent, title, default, kinds):
        defaults.append(default)
        return (replies.pop(0), "") if replies else ("", "")

    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(save_dialog))
    open_and_wait(qtbot, window, t_png)
    window.edits.apply_rotation(Rotation(*JOINT, *TIP, 30.0))
    wait_idle(qtbot, window)
    replies.append(str(tmp_path / "tee-session"))  # no extension: .json is added
    qtbot.keyClick(window, Qt.Key.Key_S, Qt.KeyboardModifier.ControlModifier)
    wait_idle(qtbot, window)
    session = tmp_path / "tee-session.json"
    assert session.is_file() and len(defaults) == 1 and defaults[0].endswith("tee-session.json")
    window.edits.apply_rotation(Rotation(*JOINT, *TIP, -10.0))
    wait_idle(qtbot, window)
    qtbot.keyClick(window, Qt.Key.Key_S, Qt.KeyboardModifier.ControlModifier)  # in place: no dialog
    wait_idle(qtbot, window)
    assert len(defaults) == 1 and len(EditDocument.load_session(session).operations) == 2
    window.act_save_as.trigger()  # Save As asks, with a name that does not double the suffix
    assert len(defaults) == 2 and defaults[1].endswith("tee-session.json")
    assert "session-session" not in defaults[1]
    replies.append(str(tmp_path / "picture"))
    window.act_png.trigger()
    wait_idle(qtbot, window)
    assert (tmp_path / "picture.png").is_file() and defaults[2].endswith("tee-bent.png")


# ---------------------------------------------------------------- item 6: high DPI
def test_the_window_fits_the_screen_and_pens_follow_the_pixel_ratio(window):
    area = window.screen().availableGeometry()
    w, h = window.default_size()
    assert w <= area.width() and h <= area.height()
    from medialedit.gui.layers import cosmetic

    assert cosmetic(Qt.GlobalColor.red, 1.5, ratio=2.0).widthF() == 3.0


# ---------------------------------------------------------------- item 7: the status bar
def test_status_bar_hints_are_current(qtbot, window, t_png):
    bar = window.statusBar()
    assert bar.currentMessage() == HINTS["start"]  # a first step at start-up
    open_and_wait(qtbot, window, t_png)
    canvas = window.canvas
    qtbot.mouseClick(canvas.viewport(), left(), pos=view_point(canvas, *JOINT))
    drag(qtbot, canvas, view_point(canvas, *TIP), view_point(canvas, 200, 60), finish=False)
    assert bar.currentMessage().startswith("Turning")
    qtbot.keyClick(canvas, Qt.Key.Key_Escape)
    qtbot.mouseRelease(canvas.viewport(), left(), pos=view_point(canvas, 200, 60))
    assert not bar.currentMessage().startswith("Turning")  # no stale text after Escape
    window.set_mode(Mode.DRAW)
    assert bar.currentMessage() == HINTS["draw"]
    QApplication.sendEvent(window, QStatusTipEvent("Open an image or a saved session (Ctrl+O)"))
    QApplication.sendEvent(window, QStatusTipEvent(""))  # the mouse left a toolbar button
    qtbot.waitUntil(lambda: bar.currentMessage() == HINTS["draw"], timeout=2000)
    window.set_mode(Mode.ROTATE)
    qtbot.mouseMove(canvas.viewport(), view_point(canvas, *JOINT))
    assert window.panel.info_labels["radius"].text() != "-"
    window.act_new.trigger()
    assert window.panel.info_labels["radius"].text() == "-" and window.panel.info_labels["rebuild"].text() == "-"


# ---------------------------------------------------------------- item 8: conventions
def test_tooltips_zoom_and_layer_shortcuts(qtbot, window, t_png):
    assert "Ctrl+O" in window.act_open.toolTip() and "Ctrl+Z" in window.act_undo.toolTip()
    open_and_wait(qtbot, window, t_png)
    qtbot.keyClick(window, Qt.Key.Key_1, Qt.KeyboardModifier.ControlModifier)
    assert window.canvas.scale_factor() == pytest.approx(1.0) and window.zoom_label.text() == "100 %"
    view_menu = next(a.menu() for a in window.menuBar().actions() if a.text() == "&View")
    for i, (name, act) in enumerate(window.layer_actions.items()):
        assert act.shortcut().toString() == f"Alt+{i + 1}" and act in view_menu.actions()
        before = window.model.view.layers[name]
        qtbot.keyClick(window, getattr(Qt.Key, f"Key_{i + 1}"), Qt.KeyboardModifier.AltModifier)
        assert window.model.view.layers[name] is not before


def test_the_joint_stays_selected_after_a_bend(qtbot, window, t_png):
    open_and_wait(qtbot, window, t_png)
    canvas = window.canvas
    qtbot.mouseClick(canvas.viewport(), left(), pos=view_point(canvas, *JOINT))
    centre = window.model.selection.centre
    drag(qtbot, canvas, view_point(canvas, *TIP), view_point(canvas, 200, 60))
    wait_idle(qtbot, window)
    sel = window.model.selection
    assert len(window.model.document.operations) == 1 and sel is not None
    assert sel.skeleton is window.model.document.skeleton and np.hypot(*np.subtract(sel.centre, centre)) < 2.0


def test_messages_speak_of_the_file_and_photos_get_the_pick_hint(qtbot, window, tmp_path, messages):
    bad = tmp_path / "notes.png"
    bad.write_bytes(b"not a picture")
    window.open_path(str(bad))
    wait_idle(qtbot, window)
    assert len(messages) == 1 and "notes.png" in messages[0][1] and "Pillow" not in messages[0][1]
    dots = np.full((120, 160), 255, np.uint8)
    for k in range(30):  # thirty separate specks of 3 x 3: a photo's clutter
        r, c = 10 + 12 * (k // 10) * 3, 8 + 15 * (k % 10)
        dots[r : r + 3, c : c + 3] = 0
    dots[80:110, 20:140] = 0
    path = tmp_path / "clutter.png"
    Image.fromarray(dots, mode="L").save(path)
    open_and_wait(qtbot, window, str(path))
    text = window.statusBar().currentMessage()
    assert "separate objects" in text and "--object" not in text
    canvas = window.canvas
    qtbot.mouseClick(canvas.viewport(), left(), pos=view_point(canvas, 80, 95))  # on the big object
    window.panel.only_picked.setChecked(True)
    qtbot.mouseClick(window.panel.binarize_button, left())
    wait_idle(qtbot, window)
    doc = window.model.document
    assert doc.mask_options.pick is not None and window.panel.info_labels["components"].text() == "1"
    assert doc.mask.sum() == 30 * 120 and messages[1:] == []
