"""The real editor window driven with mouse and key events (pytest-qt, offscreen).

Oracle: the core called directly on the same input (EditDocument.apply of the same rotation, the core's
exports, figure_from_points); analytic angles from the mouse positions.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
import shapely
from PySide6.QtCore import QEvent, QMimeData, QPoint, QPointF, Qt, QUrl
from PySide6.QtGui import QDropEvent, QMouseEvent, QWheelEvent
from PySide6.QtWidgets import QApplication, QFileDialog

from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.output import export_png, export_svg
from medialedit.core.shape import figure_from_points
from medialedit.gui.state import Mode
from tests.gui._gui import JOINT, TIP, drag, left, open_and_wait, same_figure, scene_point, view_point, wait_idle

AWAY = (205.0, 58.0)  # where the drag ends


def screen_angle(centre, p) -> float:
    return math.degrees(math.atan2(-(p[1] - centre[1]), p[0] - centre[0]))


def expected_angle(centre, start, end) -> float:
    a = screen_angle(centre, end) - screen_angle(centre, start)
    return (a + 180.0) % 360.0 - 180.0


def send_move(widget, pos: QPoint, modifiers=Qt.KeyboardModifier.NoModifier) -> None:
    """A mouse move with the left button held and keyboard modifiers (QTest's move takes none)."""
    ev = QMouseEvent(
        QEvent.Type.MouseMove,
        QPointF(pos),
        QPointF(widget.mapToGlobal(pos)),
        Qt.MouseButton.NoButton,
        Qt.MouseButton.LeftButton,
        modifiers,
    )
    QApplication.sendEvent(widget, ev)


def pick_and_drag(qtbot, window):
    """Click the joint, drag the stem's tip to AWAY; returns the Rotation that the mouse meant."""
    canvas = window.canvas
    click = view_point(canvas, *JOINT)
    qtbot.mouseClick(canvas.viewport(), left(), pos=click)
    assert window.model.selection is not None
    start, end = view_point(canvas, *TIP), view_point(canvas, *AWAY)
    cxy, s0, s1 = scene_point(canvas, click), scene_point(canvas, start), scene_point(canvas, end)
    drag(qtbot, canvas, start, end)
    wait_idle(qtbot, window)
    assert scene_point(canvas, click) == cxy  # the view did not move while the job ran
    centre = window.model.document.steps[-1].cut.centre
    return Rotation(*cxy, *s0, expected_angle(centre, s0, s1))


def test_open_pick_drag_rotate_undo_redo(qtbot, window, t_png, messages):
    doc = open_and_wait(qtbot, window, t_png)
    initial = doc.figure
    assert window.model.doc.image is not None and window.model.doc.image.shape == (160, 260, 4)
    rotation = pick_and_drag(qtbot, window)
    assert messages == []
    assert len(window.model.document.operations) == 1
    got = window.model.document.operations[0]
    assert (got.x, got.y, got.tx, got.ty) == pytest.approx((rotation.x, rotation.y, rotation.tx, rotation.ty))
    assert got.angle == pytest.approx(rotation.angle, abs=1e-9)
    assert -80 < got.angle < -40  # the stem leans to the right: clockwise on screen
    # the core on the same input gives the same figure
    oracle = EditDocument.from_image(t_png)
    oracle.apply(rotation)
    assert same_figure(window.model.document.figure, oracle.figure)
    assert not same_figure(window.model.document.figure, initial)
    entry = re.fullmatch(r"Rotate (-?\d+(?:\.\d)?) deg at \(170, 70\)", window.undo_stack.undoText())
    assert entry and float(entry.group(1)) == pytest.approx(got.angle, abs=0.05)
    # undo and redo, through the shortcuts
    qtbot.keyClick(window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    wait_idle(qtbot, window)
    assert window.model.document.operations == () and same_figure(window.model.document.figure, initial)
    qtbot.keyClick(window, Qt.Key.Key_Y, Qt.KeyboardModifier.ControlModifier)
    wait_idle(qtbot, window)
    assert len(window.model.document.operations) == 1 and same_figure(window.model.document.figure, oracle.figure)
    window.act_undo.trigger()
    window.act_redo.trigger()
    wait_idle(qtbot, window)
    assert len(window.model.document.operations) == 1
    qtbot.keyClick(window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert window.model.document.operations == ()
    qtbot.keyClick(window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier)
    wait_idle(qtbot, window)
    assert len(window.model.document.operations) == 1 and same_figure(window.model.document.figure, oracle.figure)


def test_hover_highlights_joint_and_fragment(qtbot, window, t_png):
    doc = open_and_wait(qtbot, window, t_png)
    canvas = window.canvas
    p = view_point(canvas, JOINT[0] + 1, JOINT[1])
    qtbot.mouseMove(canvas.viewport(), p)
    hover = window.model.hover
    assert hover is not None and hover.joint_point is not None
    x, y = scene_point(canvas, p)
    near = doc.skeleton.nearest_point(x, y)
    assert math.hypot(hover.joint_point.x - near.x, hover.joint_point.y - near.y) < 4.0 + 1e-9
    assert "x " in window.coord_label.text()
    qtbot.mouseClick(canvas.viewport(), left(), pos=view_point(canvas, *JOINT))
    qtbot.mouseMove(canvas.viewport(), view_point(canvas, *TIP))
    cut = window.model.hover.cut
    assert cut is not None and cut.moving.buffer(1e-6).covers(
        shapely.Point(*scene_point(canvas, view_point(canvas, *TIP)))
    )


def test_escape_cancels_and_shift_snaps(qtbot, window, t_png):
    open_and_wait(qtbot, window, t_png)
    canvas = window.canvas
    vp = canvas.viewport()
    qtbot.mouseClick(vp, left(), pos=view_point(canvas, *JOINT))
    start, end = view_point(canvas, *TIP), view_point(canvas, *AWAY)
    drag(qtbot, canvas, start, end, finish=False)
    assert window.model.preview is not None and window.model.preview.angle != 0.0
    assert f"Turning {window.model.preview.angle:.1f} deg" in window.statusBar().currentMessage()
    qtbot.keyClick(canvas, Qt.Key.Key_Escape)
    assert window.model.preview is None
    qtbot.mouseRelease(vp, left(), pos=end)
    wait_idle(qtbot, window)
    assert window.model.document.operations == ()
    # Shift: the angle snaps to 15 degrees
    qtbot.mousePress(vp, left(), pos=start)
    send_move(vp, start + QPoint(10, 0))
    send_move(vp, end, Qt.KeyboardModifier.ShiftModifier)
    angle = window.model.preview.angle
    assert angle % 15.0 == pytest.approx(0.0) and angle != 0.0
    # releasing Shift follows the mouse exactly again; pressing it snaps at once
    qtbot.keyRelease(canvas, Qt.Key.Key_Shift)
    free = window.model.preview.angle
    assert free % 15.0 != pytest.approx(0.0) and abs(free - angle) <= 7.5
    qtbot.keyPress(canvas, Qt.Key.Key_Shift, Qt.KeyboardModifier.ShiftModifier)
    assert window.model.preview.angle == angle
    qtbot.mouseRelease(vp, left(), Qt.KeyboardModifier.ShiftModifier, end)
    wait_idle(qtbot, window)
    assert window.model.document.operations[-1].angle % 15.0 == pytest.approx(0.0)


def test_numeric_angle_apply(qtbot, window, t_png, messages):
    open_and_wait(qtbot, window, t_png)
    canvas = window.canvas
    qtbot.mouseClick(window.panel.apply_button, left())  # disabled without a selection: nothing happens
    window.edits.apply_angle(30.0)
    assert messages and "no joint selected" in messages[-1][1]
    click = view_point(canvas, *JOINT)
    qtbot.mouseClick(canvas.viewport(), left(), pos=click)
    sel = window.model.selection
    window.panel.angle.setValue(30.0)
    qtbot.mouseClick(window.panel.apply_button, left())
    wait_idle(qtbot, window)
    assert len(window.model.document.operations) == 1 and window.model.document.operations[0].angle == 30.0
    oracle = EditDocument.from_image(t_png)
    from medialedit.core.deform import Joint, rotate_fragment

    expected = rotate_fragment(oracle.skeleton, Joint(sel.point, sel.side), 30.0)
    assert same_figure(window.model.document.figure, expected)


def test_draw_polygon_with_keys_and_double_click(qtbot, window, t_png, messages):
    open_and_wait(qtbot, window, t_png)
    canvas = window.canvas
    vp = canvas.viewport()
    window.act_draw.trigger()
    assert window.model.mode is Mode.DRAW
    corners = [(40, 30), (120, 30), (150, 90), (120, 140), (40, 140)]
    clicks = [view_point(canvas, *c) for c in corners]
    for p in clicks:
        qtbot.mouseClick(vp, left(), pos=p)
    qtbot.mouseClick(vp, left(), pos=view_point(canvas, 10, 10))
    qtbot.keyClick(canvas, Qt.Key.Key_Backspace)  # removes the stray last vertex
    assert len(window.model.draft.points) == len(corners)
    points = np.array([scene_point(canvas, p) for p in clicks])
    qtbot.keyClick(canvas, Qt.Key.Key_Return)
    wait_idle(qtbot, window)
    assert messages == []
    assert same_figure(window.model.document.figure, figure_from_points(points))
    assert window.model.document.drawn is not None
    assert window.model.mode is Mode.ROTATE
    assert window.model.document.skeleton is not None and len(window.model.document.skeleton.nodes) > 0
    # undo brings the image's document back
    window.act_undo.trigger()
    wait_idle(qtbot, window)
    assert window.model.document.source is not None
    # a double click closes; Escape discards
    window.act_draw.trigger()
    tri = [view_point(canvas, *c) for c in [(30, 30), (200, 40), (100, 150)]]
    for p in tri[:-1]:
        qtbot.mouseClick(vp, left(), pos=p)
    expected = figure_from_points(np.array([scene_point(canvas, p) for p in tri]))
    qtbot.mouseDClick(vp, left(), pos=tri[-1])
    wait_idle(qtbot, window)
    assert same_figure(window.model.document.figure, expected)
    window.act_draw.trigger()
    qtbot.mouseClick(vp, left(), pos=tri[0])
    qtbot.keyClick(canvas, Qt.Key.Key_Escape)
    assert window.model.draft.points == []


def test_self_intersecting_polygon_repaired_and_degenerate_refused(qtbot, window, messages):
    window.resize(800, 600)
    canvas = window.canvas
    vp = canvas.viewport()
    window.act_draw.trigger()
    bowtie = [view_point(canvas, *c) for c in [(0, 0), (120, 100), (120, 0), (0, 100)]]
    for p in bowtie:
        qtbot.mouseClick(vp, left(), pos=p)
    expected = figure_from_points(np.array([scene_point(canvas, p) for p in bowtie]))
    qtbot.keyClick(canvas, Qt.Key.Key_Enter)
    wait_idle(qtbot, window)
    assert messages == [] and same_figure(window.model.document.figure, expected)
    assert window.model.document.figure.is_valid
    before = window.model.document
    window.act_draw.trigger()
    line = [view_point(canvas, *c) for c in [(10, 10), (50, 50), (90, 90)]]
    for p in line:
        qtbot.mouseClick(vp, left(), pos=p)
    qtbot.keyClick(canvas, Qt.Key.Key_Return)
    wait_idle(qtbot, window)
    assert len(messages) == 1 and messages[0][0] == "warning"
    assert window.model.document is before
    qtbot.keyClick(canvas, Qt.Key.Key_Return)  # two vertices or fewer: a message, no crash
    assert len(messages) == 2


def test_exports_match_the_core(qtbot, window, t_png, tmp_path, monkeypatch):
    open_and_wait(qtbot, window, t_png)
    pick_and_drag(qtbot, window)
    doc = window.model.document
    targets = iter([str(tmp_path / "gui.png"), str(tmp_path / "gui.svg")])
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (next(targets), "")))
    qtbot.keyClick(window, Qt.Key.Key_E, Qt.KeyboardModifier.ControlModifier)
    wait_idle(qtbot, window)
    window.act_svg.trigger()
    wait_idle(qtbot, window)
    export_png(doc, tmp_path / "core.png")
    export_svg(
        doc,
        tmp_path / "core.svg",
        full=window.model.view.layers["full"],
        circles=window.model.view.layers["circles"],
        prune_eps=window.model.view.prune_eps,
    )
    assert (tmp_path / "gui.png").read_bytes() == (tmp_path / "core.png").read_bytes()
    assert (tmp_path / "gui.svg").read_text() == (tmp_path / "core.svg").read_text()


def test_session_save_and_reopen(qtbot, window, t_png, tmp_path, monkeypatch):
    open_and_wait(qtbot, window, t_png)
    pick_and_drag(qtbot, window)
    doc = window.model.document
    session = str(tmp_path / "edit.json")
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (session, "")))
    qtbot.keyClick(window, Qt.Key.Key_S, Qt.KeyboardModifier.ControlModifier)
    wait_idle(qtbot, window)
    assert json.loads(open(session).read())
    assert window.undo_stack.isClean()
    monkeypatch.setattr(QFileDialog, "getOpenFileName", staticmethod(lambda *a, **k: (session, "")))
    window.act_open.trigger()
    wait_idle(qtbot, window)
    again = window.model.document
    assert again is not doc and again.operations == doc.operations
    assert same_figure(again.figure, doc.figure)
    assert window.undo_stack.count() == 1  # the session's rotation can be undone
    window.act_undo.trigger()
    wait_idle(qtbot, window)
    undone = window.model.document
    assert undone.operations == () and same_figure(undone.figure, again.initial_figure)


def test_bad_files_give_a_message_and_keep_the_document(qtbot, window, t_png, tmp_path, messages):
    doc = open_and_wait(qtbot, window, t_png)
    bad = tmp_path / "broken.png"
    bad.write_bytes(b"this is not an image")
    broken_session = tmp_path / "broken.json"
    broken_session.write_text("{ not json")
    for path in (str(bad), str(tmp_path / "missing.png"), str(broken_session)):
        window.open_path(path)
        wait_idle(qtbot, window)
        assert window.model.document is doc
    assert len(messages) == 3 and all(kind == "warning" and "\n" not in text for kind, text in messages)
    assert window.files.current_path == t_png


def test_recent_files_settings_and_drop(qtbot, window, t_png, tmp_path):
    drop_target = tmp_path / "dropped.png"
    drop_target.write_bytes(open(t_png, "rb").read())
    mime = QMimeData()
    mime.setUrls([QUrl.fromLocalFile(str(drop_target))])
    event = QDropEvent(
        QPointF(50, 50), Qt.DropAction.CopyAction, mime, Qt.MouseButton.NoButton, Qt.KeyboardModifier.NoModifier
    )
    window.dropEvent(event)
    qtbot.waitUntil(lambda: window.files.current_path == str(drop_target), timeout=30_000)
    wait_idle(qtbot, window)
    open_and_wait(qtbot, window, t_png)
    import os

    assert window.files.recent_files()[:2] == [os.path.abspath(t_png), os.path.abspath(drop_target)]
    window.files.fill_recent()
    titles = [a.text() for a in window.recent_menu.actions()]
    assert titles[:2] == [os.path.abspath(t_png), os.path.abspath(drop_target)]
    window.model.view.set_layer("circles", True)
    window.model.view.set_layer("outline", False)
    window.panel.eps_slider.setValue(42)
    window.close()
    assert window.settings.value("window/geometry") is not None
    # a new window with the same settings comes back with the same layers and pruning threshold
    from medialedit.gui.window import MainWindow

    again = MainWindow(window.settings)
    qtbot.addWidget(again)
    assert again.model.view.layers == window.model.view.layers and again.model.view.prune_eps == pytest.approx(4.2)
    assert again.panel.layer_boxes["circles"].isChecked() and not again.layer_actions["outline"].isChecked()
    assert again.files.recent_files()[0] == os.path.abspath(t_png)


def test_zoom_pan_fit_and_layers(qtbot, window, t_png):
    open_and_wait(qtbot, window, t_png)
    canvas = window.canvas
    vp = canvas.viewport()
    qtbot.keyClick(window, Qt.Key.Key_0, Qt.KeyboardModifier.ControlModifier)
    s0 = canvas.scale_factor()
    rect = canvas.mapFromScene(canvas.sceneRect()).boundingRect()
    image = canvas.mapFromScene(QPointF(-0.5, -0.5)), canvas.mapFromScene(QPointF(259.5, 159.5))
    assert vp.rect().contains(image[0]) and vp.rect().contains(image[1]) and rect.isValid()
    # wheel zoom keeps the image point under the cursor in place
    where = view_point(canvas, 100, 80)
    before = scene_point(canvas, where)
    wheel = QWheelEvent(
        QPointF(where),
        QPointF(vp.mapToGlobal(where)),
        QPoint(0, 0),
        QPoint(0, 120),
        Qt.MouseButton.NoButton,
        Qt.KeyboardModifier.NoModifier,
        Qt.ScrollPhase.NoScrollPhase,
        False,
    )
    QApplication.sendEvent(vp, wheel)
    assert canvas.scale_factor() == pytest.approx(s0 * 1.25)
    after = scene_point(canvas, where)
    assert math.hypot(after[0] - before[0], after[1] - before[1]) < 2.0 / canvas.scale_factor()
    # middle-button pan moves the view
    qtbot.mousePress(vp, Qt.MouseButton.MiddleButton, pos=where)
    qtbot.mouseMove(vp, where + QPoint(40, 25))
    qtbot.mouseRelease(vp, Qt.MouseButton.MiddleButton, pos=where + QPoint(40, 25))
    moved = scene_point(canvas, where)
    assert math.hypot(moved[0] - after[0], moved[1] - after[1]) > 10.0 / canvas.scale_factor()
    # layers: menu actions and panel boxes drive the same switches
    window.layer_actions["outline"].trigger()
    assert not canvas.outline_item.isVisible() and not window.panel.layer_boxes["outline"].isChecked()
    window.panel.layer_boxes["circles"].setChecked(True)
    assert canvas.circles_item.isVisible() and window.layer_actions["circles"].isChecked()
    # the pruning slider updates the shown skeleton live
    from medialedit.core.medial import prune

    window.panel.eps_slider.setValue(80)
    doc = window.model.document
    assert window.model.view.prune_eps == pytest.approx(8.0)
    assert np.array_equal(window.model.view.shown_edges, prune(doc.skeleton, 8.0))
    n_kept = sum(len(lines) for _, lines in canvas.pruned_item.kept)
    offsets = np.asarray(doc.skeleton.edge_offsets)
    shown = np.flatnonzero(window.model.view.shown_edges)
    assert n_kept == int(sum(offsets[e + 1] - offsets[e] - 1 for e in shown))


def test_default_example_opens(qtbot, window):
    from medialedit.gui.app import default_example

    path = default_example()
    doc = open_and_wait(qtbot, window, path)
    info = window.model.doc.figure_info()
    assert info["components"] >= 1 and info["vertices"] == len(doc.skeleton.nodes)
    assert window.panel.info_labels["vertices"].text() == str(len(doc.skeleton.nodes))
    assert window.panel.info_labels["rebuild"].text().endswith("ms")
