"""The editor's bend along a limb (Alt+drag) and reach with two joints (Reach mode), on real widgets (issue 14).

Oracles: the core's own :class:`Bend` and :class:`Reach` applied to a snapshot of the document the editor showed
(the editor only sends clicks), the analytic mouse angle about the joint, the target point itself for a reach
(a corner vertex of the bar is the limb's end and moves rigidly), and document identity for Escape and undo.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QToolBar

from medialedit.core.deform.reach import turned_end
from medialedit.core.edit import Bend, Reach, begin_reach
from medialedit.gui.chaining import BEND_GAIN
from medialedit.gui.state import Mode
from tests.gui._gui import left, open_and_wait, same_figure, view_point, wait_idle

ALT = Qt.KeyboardModifier.AltModifier
SHIFT = Qt.KeyboardModifier.ShiftModifier
NONE = Qt.KeyboardModifier.NoModifier
# a bar 40 px wide (rows 80..119) and 380 px long (columns 20..399) on 420 x 200
JOINT = (150.0, 100.0)
END = (300.0, 100.0)


@pytest.fixture
def bar_png(tmp_path):
    mask = np.zeros((200, 420), dtype=bool)
    mask[80:120, 20:400] = True
    path = tmp_path / "bar.png"
    Image.fromarray(np.where(mask, 0, 255).astype(np.uint8), mode="L").save(path)
    return str(path)


@pytest.fixture
def bar(qtbot, window, bar_png):
    doc = open_and_wait(qtbot, window, bar_png)
    window.canvas.fit()
    return doc


def _at(window, x: float, y: float):
    return view_point(window.canvas, x, y)


def _seen(window, x: float, y: float) -> tuple[float, float]:
    """The image point the canvas sees under the viewport pixel showing (x, y)."""
    s = window.canvas.mapToScene(_at(window, x, y))
    return s.x(), s.y()


def _around(centre, point, degrees):
    """``point`` turned about ``centre`` by ``degrees``, counter-clockwise on screen (y down)."""
    a = math.radians(degrees)
    dx, dy = point[0] - centre[0], point[1] - centre[1]
    return centre[0] + dx * math.cos(a) + dy * math.sin(a), centre[1] - dx * math.sin(a) + dy * math.cos(a)


def _mouse_angle(centre, a, b) -> float:
    """The turn from direction centre->a to centre->b, counter-clockwise on screen."""
    t = math.atan2(-(b[1] - centre[1]), b[0] - centre[0]) - math.atan2(-(a[1] - centre[1]), a[0] - centre[0])
    return math.degrees(math.atan2(math.sin(t), math.cos(t)))


def _alt_drag(qtbot, window, start, turn, steps=8, release=True, modifiers=ALT):
    """Alt+press at ``start``, then move about the selected joint by ``turn`` degrees; returns the last point."""
    vp = window.canvas.viewport()
    centre = window.model.selection.centre
    qtbot.mousePress(vp, left(), ALT, _at(window, *start))
    p = start
    for k in range(1, steps + 1):
        p = _around(centre, start, turn * k / steps)
        qtbot.mouseMove(vp, _at(window, *p))
    if release:
        qtbot.mouseRelease(vp, left(), modifiers, _at(window, *p))
    return p


def _select(qtbot, window, point=JOINT):
    qtbot.mouseClick(window.canvas.viewport(), left(), NONE, _at(window, *point))
    assert window.model.selection is not None
    return window.model.selection


def test_alt_drag_bends_the_bar_as_the_core_does_and_undo_restores(qtbot, window, bar, messages):
    sel = _select(qtbot, window)
    before = window.model.document
    last = _alt_drag(qtbot, window, END, 45.0, release=False)
    preview = window.model.chain.preview
    assert preview is not None and preview.kind == "bend"
    # the angle follows the mouse about the joint (times the gain: the grabbed end stays on the mouse's ray)
    mouse = _mouse_angle(sel.centre, _seen(window, *END), _seen(window, *last))
    assert preview.angle == pytest.approx(BEND_GAIN * mouse, abs=1e-6)
    assert 80.0 < preview.angle < 100.0
    assert window.statusBar().currentMessage().startswith("Bending")
    shown = preview.figure
    qtbot.mouseRelease(window.canvas.viewport(), left(), ALT, _at(window, *last))
    wait_idle(qtbot, window)
    doc = window.model.document
    assert doc is not before and len(doc.operations) == 1 and not messages
    op = doc.operations[0]
    assert isinstance(op, Bend) and op.angle == pytest.approx(preview.angle)
    assert (op.x, op.y) == sel.click and op.snap == sel.snap
    # the core's own bend of the same document, from the same clicks, gives the same figure
    core = before.snapshot()
    assert core.apply(Bend(op.x, op.y, op.ex, op.ey, op.angle, k=op.k, snap=op.snap))
    assert same_figure(doc.figure, core.figure)
    # the end point is the skeleton point nearest the press
    near = before.skeleton.nearest_point(*_seen(window, *END))
    assert (op.ex, op.ey) == pytest.approx((near.x, near.y))
    # the preview showed (nearly) what was applied: the outline drawn during the drag
    assert shapely.intersection(shown, doc.figure).area / shapely.union(shown, doc.figure).area > 0.98
    # the bar really bent: its far end turned by the angle (its tip now lies up and to the left of the joint)
    assert doc.figure.bounds[1] < 80.0 - 100.0
    assert window.undo_stack.count() == 1 and window.undo_stack.undoText().startswith("Bend")
    window.edits.undo()
    wait_idle(qtbot, window)
    assert window.model.document is before and before.operations == ()
    assert window.model.doc.image_document is before
    window.edits.redo()
    wait_idle(qtbot, window)
    assert window.model.document is doc


def test_escape_cancels_a_bend_and_leaves_the_document(qtbot, window, bar, messages):
    _select(qtbot, window)
    before = window.model.document
    last = _alt_drag(qtbot, window, END, 30.0, release=False)
    assert window.model.chain.preview is not None
    qtbot.keyClick(window.canvas, Qt.Key.Key_Escape)
    assert window.model.chain.preview is None
    qtbot.mouseRelease(window.canvas.viewport(), left(), ALT, _at(window, *last))
    wait_idle(qtbot, window)
    assert window.model.document is before and before.operations == ()
    assert window.undo_stack.count() == 0 and not messages
    assert not window.statusBar().currentMessage().startswith("Bending")


def test_shift_snaps_the_bend_to_15_degrees(qtbot, window, bar, messages):
    _select(qtbot, window)
    _alt_drag(qtbot, window, END, 26.0, modifiers=ALT | SHIFT, release=False)
    vp = window.canvas.viewport()
    p = window.model.chain.preview
    qtbot.keyPress(window.canvas, Qt.Key.Key_Shift)
    snapped = window.model.chain.preview.angle
    assert snapped % 15.0 == pytest.approx(0.0, abs=1e-9) and abs(snapped - p.angle) <= 7.5
    qtbot.keyClick(window.canvas, Qt.Key.Key_Escape)
    qtbot.mouseRelease(vp, left(), ALT, _at(window, *END))
    wait_idle(qtbot, window)
    assert window.model.document.operations == ()


def test_refusals_are_status_bar_text_not_boxes(qtbot, window, ring_png, messages):
    open_and_wait(qtbot, window, ring_png)
    window.canvas.fit()
    _select(qtbot, window, (60.0, 22.5))
    before = window.model.document
    said: list[str] = []
    window.statusBar().messageChanged.connect(said.append)
    _alt_drag(qtbot, window, (97.5, 60.0), 20.0)
    wait_idle(qtbot, window)
    assert window.model.document is before and window.model.chain.preview is None
    assert any(text.startswith("Cannot bend") and "loop" in text for text in said), said
    assert not messages


def test_alt_press_without_a_joint_says_what_to_do(qtbot, window, bar, messages):
    vp = window.canvas.viewport()
    qtbot.mousePress(vp, left(), ALT, _at(window, *END))
    for k in range(1, 5):
        qtbot.mouseMove(vp, _at(window, END[0], END[1] - 10 * k))
    qtbot.mouseRelease(vp, left(), ALT, _at(window, END[0], END[1] - 40))
    assert "no joint selected" in window.statusBar().currentMessage()
    assert window.model.document.operations == () and not messages


def test_reach_mode_lands_the_limb_end_on_the_target(qtbot, window, bar, messages):
    act = window.act_reach
    assert act.toolTip().endswith("(E)") and act in window.findChild(QToolBar, "main-toolbar").actions()
    act.trigger()
    assert window.model.mode is Mode.REACH
    assert window.statusBar().currentMessage().startswith("Reach: click the first joint")
    vp = window.canvas.viewport()
    before = window.model.document
    qtbot.mouseClick(vp, left(), NONE, _at(window, 120.0, 100.0))
    assert window.model.chain.stage == "second"
    assert "second joint" in window.statusBar().currentMessage()
    qtbot.mouseClick(vp, left(), NONE, _at(window, 250.0, 100.0))
    assert window.model.chain.stage == "target"
    target = (300.0, 20.0)
    for k in range(1, 6):
        qtbot.mouseMove(vp, _at(window, 250.0 + (target[0] - 250.0) * k / 5, 100.0 + (target[1] - 100.0) * k / 5))
    p = window.model.chain.preview
    assert p is not None and p.kind == "reach" and window.statusBar().currentMessage().startswith("Reaching")
    qtbot.mouseClick(vp, left(), NONE, _at(window, *target))
    wait_idle(qtbot, window)
    doc = window.model.document
    assert doc is not before and len(doc.operations) == 1 and not messages
    op = doc.operations[0]
    assert isinstance(op, Reach)
    tx, ty = _seen(window, *target)
    assert (op.tx, op.ty) == pytest.approx((tx, ty))
    # the limb's end (a corner of the bar, a vertex of its outline) is within 1 px of the target
    corners = np.asarray(doc.figure.exterior.coords)
    assert np.min(np.hypot(corners[:, 0] - tx, corners[:, 1] - ty)) <= 1.0
    cut = begin_reach(before, op.x1, op.y1, op.x2, op.y2, op.snap)
    assert np.hypot(*(np.subtract(turned_end(cut, cut.solve(tx, ty).angles), (tx, ty)))) <= 1.0
    core = before.snapshot()
    assert core.apply(Reach(op.x1, op.y1, op.x2, op.y2, op.tx, op.ty, snap=op.snap))
    assert same_figure(doc.figure, core.figure)
    assert window.model.chain.stage == "first"  # ready for the next reach
    window.edits.undo()
    wait_idle(qtbot, window)
    assert window.model.document is before


def test_reach_escape_starts_again_and_changes_nothing(qtbot, window, bar, messages):
    window.set_mode(Mode.REACH)
    vp = window.canvas.viewport()
    before = window.model.document
    qtbot.mouseClick(vp, left(), NONE, _at(window, 120.0, 100.0))
    qtbot.mouseClick(vp, left(), NONE, _at(window, 250.0, 100.0))
    qtbot.mouseMove(vp, _at(window, 300.0, 40.0))
    assert window.model.chain.preview is not None
    qtbot.keyClick(window.canvas, Qt.Key.Key_Escape)
    assert window.model.chain.stage == "first" and window.model.chain.preview is None
    assert window.statusBar().currentMessage().startswith("Reach: click the first joint")
    # a second joint that is the first one itself is refused in the status bar
    qtbot.mouseClick(vp, left(), NONE, _at(window, 120.0, 100.0))
    qtbot.mouseClick(vp, left(), NONE, _at(window, 120.0, 100.0))
    assert window.model.chain.stage == "second" and window.statusBar().currentMessage().startswith("Cannot reach")
    assert window.model.document is before and window.undo_stack.count() == 0 and not messages


def test_panel_apply_bend_and_reach_match_the_core(qtbot, window, bar, messages):
    sel = _select(qtbot, window)
    box = window.panel.chain_box
    before = window.model.document
    box.second_x.setValue(320.0)
    box.second_y.setValue(100.0)
    box.bend_angle.setValue(-60.0)
    box.links.setValue(12)
    box.apply_bend.click()
    wait_idle(qtbot, window)
    doc = window.model.document
    assert len(doc.operations) == 1 and not messages
    end = before.skeleton.nearest_point(320.0, 100.0)
    core = before.snapshot()
    assert core.apply(Bend(*sel.click, end.x, end.y, -60.0, k=12, snap=sel.snap))
    assert same_figure(doc.figure, core.figure) and doc.operations[0].k == 12
    # a reach from the panel, on the straight bar again: the selected joint, the typed second joint and target
    window.edits.undo()
    wait_idle(qtbot, window)
    doc = window.model.document
    assert doc is before
    sel = _select(qtbot, window)
    box.second_x.setValue(250.0)
    box.second_y.setValue(100.0)
    box.target_x.setValue(200.0)
    box.target_y.setValue(180.0)
    box.apply_reach.click()
    wait_idle(qtbot, window)
    after = window.model.document
    assert len(after.operations) == 1 and isinstance(after.operations[0], Reach) and not messages, \
        window.statusBar().currentMessage()
    elbow = doc.skeleton.nearest_point(250.0, 100.0)
    core = doc.snapshot()
    assert core.apply(Reach(*sel.click, elbow.x, elbow.y, 200.0, 180.0, snap=sel.snap))
    assert same_figure(after.figure, core.figure)


def test_panel_refusal_is_a_remark(qtbot, window, bar, messages):
    _select(qtbot, window)
    box = window.panel.chain_box
    box.second_x.setValue(300.0)
    box.second_y.setValue(190.0)  # far from the skeleton
    box.apply_bend.click()
    wait_idle(qtbot, window)
    assert window.statusBar().currentMessage().startswith("Cannot bend: no skeleton near the end point")
    assert window.model.document.operations == () and not messages


def test_preview_draws_the_cores_figure_and_the_moved_picture(qtbot, window, bar, messages):
    """A frame of the bend preview shows the picture's pieces moved: the bar's far part has left its old place
    (background there) and dark pixels appear where the core's preview figure now lies."""
    _select(qtbot, window)
    _alt_drag(qtbot, window, END, 45.0, release=False)
    p = window.model.chain.preview
    canvas = window.canvas
    canvas.viewport().repaint()
    image = canvas.viewport().grab().toImage()

    def grey(x, y):
        return image.pixelColor(_at(window, x, y)).lightness()

    assert grey(380.0, 100.0) > 200  # the old far end: background now
    moved = shapely.difference(p.figure, shapely.box(19.5, 79.5, 399.5, 119.5)).buffer(-3.0)
    far = moved.representative_point()
    assert moved.area > 1000.0 and grey(far.x, far.y) < 80  # the bar's picture where the preview figure went
    qtbot.keyClick(canvas, Qt.Key.Key_Escape)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(st.floats(-1e5, 1e5), st.floats(-1e5, 1e5)), min_size=1, max_size=60))
def test_ring_polygon_writes_the_points_as_given(points):
    """The one-copy path of ``ring_polygon`` gives the polygon that point-by-point construction gives: the ring
    and its first point again at the end."""
    from PySide6.QtCore import QPointF
    from PySide6.QtGui import QPolygonF

    from medialedit.gui import drawing

    ring = np.array(points, dtype=float)
    expected = QPolygonF([QPointF(x, y) for x, y in [*points, points[0]]])
    assert drawing.ring_polygon(ring) == expected
    assert drawing.ring_polygon(np.zeros((0, 2))).size() == 0
