"""The viewer model without any widget: selection, hover, drag preview, rotations, pruning, drawing.

Oracles: the core's own functions called directly (snap_joint, choose_side, cut_fragment, rotate_fragment,
prune), analytic rotations of points (core.geometry.rotate_points) and shapely areas.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st
from PySide6.QtGui import QUndoStack
from shapely.geometry import Polygon

from medialedit.core.deform import Joint, choose_side, rotate_fragment, snap_joint
from medialedit.core.deform.thinning import thinned
from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.errors import DeformationError, MedialEditError
from medialedit.core.medial import build_skeleton, prune
from medialedit.core.shape import rotate_points, wrap_angle
from medialedit.gui.commands import SwapCommand
from medialedit.gui.dragging import mouse_angle, snap_angle
from medialedit.gui.edits import apply_rotation
from medialedit.gui.model import ViewerModel
from medialedit.gui.state import LAYERS, Mode
from tests.gui._gui import same_figure

# A T: a horizontal bar (y 100..120) with a stem going up (x 160..180, y 40..100).
T_SHAPE = np.array([[30, 100], [160, 100], [160, 40], [180, 40], [180, 100], [230, 100], [230, 120], [30, 120]], float)
STEM = (170.0, 70.0)  # a point on the stem's skeleton, inside an edge
STEM_TIP = (170.0, 48.0)  # a point of the stem's fragment, above the joint


@pytest.fixture
def model() -> ViewerModel:
    m = ViewerModel()
    m.doc.show(EditDocument.from_polygon(T_SHAPE, size=(260, 160)))
    return m


def apply(model: ViewerModel, rotation: Rotation) -> None:
    """What the window's job and undo entry do: apply on a snapshot, then show the result."""
    built = apply_rotation(model.document, rotation, with_image=False)
    model.doc.show(built.document, rebuild_ms=built.ms)


def record(signal) -> list:
    calls: list = []
    signal.connect(lambda *a: calls.append(a))
    return calls


# ------------------------------------------------------------------------------------------- angles
@given(
    st.floats(-50, 50),
    st.floats(-50, 50),
    st.floats(0, 2 * math.pi),
    st.floats(0, 2 * math.pi),
    st.floats(1, 100),
)
def test_drag_angle_turns_the_press_point_onto_the_mouse_ray(cx, cy, a0, a1, radius):
    """The angle made from two mouse positions, applied with the core's rotation, brings the press point onto the
    ray from the centre through the current mouse position."""
    start = (cx + radius * math.cos(a0), cy + radius * math.sin(a0))
    now = (cx + 2 * radius * math.cos(a1), cy + 2 * radius * math.sin(a1))
    angle = wrap_angle(mouse_angle((cx, cy), now) - mouse_angle((cx, cy), start))
    turned = rotate_points(np.array([start]), (cx, cy), angle)[0]
    direction = np.array(now) - (cx, cy)
    expected = np.array([cx, cy]) + radius * direction / np.linalg.norm(direction)
    assert np.allclose(turned, expected, atol=1e-6 * radius)
    assert -180.0 < angle <= 180.0


def test_screen_angles_and_snapping():
    # y grows downwards: a point straight above the centre is at +90 degrees on screen
    assert mouse_angle((0, 0), (0, -5)) == pytest.approx(90.0)
    assert mouse_angle((0, 0), (-3, 0)) == pytest.approx(180.0)
    assert wrap_angle(270.0) == pytest.approx(-90.0)
    assert wrap_angle(-180.0) == pytest.approx(180.0)
    assert snap_angle(22.4) == 15.0 and snap_angle(22.6) == 30.0 and snap_angle(-8.0) == -15.0


# ----------------------------------------------------------------------------------- selection, hover
def test_select_is_the_cores_snapped_joint_and_its_sides(model):
    calls = record(model.events.selection_changed)
    sel = model.picking.select(*STEM)
    sk = model.document.skeleton
    expected = snap_joint(sk, *STEM)
    assert (sel.point.x, sel.point.y, sel.point.r) == (expected.x, expected.y, expected.r)
    assert [(s.edge, s.towards) for s in sel.sides] == [(s.edge, s.towards) for s in sk.sides(expected)]
    assert calls
    # the first side offered is the stem's tip (the smaller fragment): choose_side of a stem point agrees
    tip_side = choose_side(sk, expected, *STEM_TIP)
    assert (sel.side.edge, sel.side.towards) == (tip_side.edge, tip_side.towards)


def test_side_target_maps_back_to_each_side(model):
    model.picking.select(*STEM)
    sk = model.document.skeleton
    for i, side in enumerate(model.selection.sides):
        model.picking.set_side(i)
        tx, ty = model.selection.target
        back = choose_side(sk, model.selection.point, tx, ty)
        assert (back.edge, back.towards) == (side.edge, side.towards)


def test_click_selects_near_the_skeleton_chooses_side_inside_and_clears_outside(model):
    model.picking.click_at(*STEM, tolerance=3.0)
    assert model.selection is not None
    first = model.selection.side_index
    # a click inside the bar, far from the skeleton at this tolerance: the side whose fragment holds it
    model.picking.click_at(60.0, 103.0, tolerance=1.0)
    sk = model.document.skeleton
    side = choose_side(sk, model.selection.point, 60.0, 103.0)
    assert (model.selection.side.edge, model.selection.side.towards) == (side.edge, side.towards)
    assert model.selection.side_index != first
    model.picking.click_at(5.0, 5.0, tolerance=3.0)  # empty canvas
    assert model.selection is None


def test_hover_near_skeleton_shows_joint_and_fragment(model):
    h = model.picking.hover_at(STEM[0] + 1.0, STEM[1], tolerance=3.0)
    expected = snap_joint(model.document.skeleton, STEM[0] + 1.0, STEM[1])
    assert h.joint_point is not None and (h.joint_point.x, h.joint_point.y) == (expected.x, expected.y)
    assert h.cut is None  # nothing selected yet: no fragment to show
    assert h.radius == pytest.approx(model.document.skeleton.nearest_point(STEM[0] + 1.0, STEM[1]).r)
    model.picking.select(*STEM)
    h = model.picking.hover_at(*STEM_TIP, tolerance=1.0)
    cut = model.document.begin_preview(*STEM, *STEM_TIP)
    assert h.cut is not None and same_figure(h.cut.moving, cut.moving)
    # the moving fragment holds the hovered point, the rest does not
    assert h.cut.moving.buffer(1e-6).covers(shapely.Point(*STEM_TIP))
    h = model.picking.hover_at(5.0, 5.0, tolerance=3.0)
    assert h.joint_point is None and h.radius is None


# ------------------------------------------------------------------------------------------- drag
def test_drag_preview_follows_core_and_release_applies_the_same_rotation(model):
    model.picking.select(*STEM)
    calls = record(model.events.preview_changed)
    model.drag.begin(*STEM_TIP)
    cx, cy = model.preview.cut.centre
    target = (cx + 30.0, cy - 10.0)
    angle = model.drag.to(*target)
    expected_angle = math.degrees(math.atan2(-(target[1] - cy), target[0] - cx)) - math.degrees(
        math.atan2(-(STEM_TIP[1] - cy), STEM_TIP[0] - cx)
    )
    assert angle == pytest.approx(wrap_angle(expected_angle))
    cut = model.document.begin_preview(*STEM, *STEM_TIP)
    assert same_figure(model.preview.figure, cut.figure_at(angle))
    assert len(calls) >= 2
    rotation = model.drag.finish()
    assert model.preview.released and model.preview.angle == angle  # shown until the result is
    assert model.drag.to(*STEM_TIP) == angle and model.drag.finish() is None
    assert rotation == Rotation(*STEM, *STEM_TIP, angle)
    before = model.document.figure
    apply(model, rotation)
    assert model.preview is None
    # the core, called directly, gives the same new figure
    sk = build_skeleton(before)
    point = snap_joint(sk, *STEM)
    expected = thinned(rotate_fragment(sk, Joint(point, choose_side(sk, point, *STEM_TIP)), angle))  # as apply
    assert same_figure(model.document.figure, expected)
    assert not same_figure(model.document.figure, before)
    assert model.document.operations == (rotation,)
    assert model.doc.rebuild_ms is not None and model.doc.rebuild_ms >= 0


def test_shift_snaps_and_escape_cancels(model):
    model.picking.select(*STEM)
    model.drag.begin(*STEM_TIP)
    cx, cy = model.preview.cut.centre
    angle = model.drag.to(cx + 20.0, cy - 13.0, snap=True)
    assert angle % 15.0 == pytest.approx(0.0) and angle != 0.0
    assert same_figure(model.preview.figure, model.preview.cut.figure_at(angle))
    model.drag.cancel()
    assert model.preview is None and model.drag.finish() is None
    assert model.document.operations == ()


def test_numeric_rotation_of_selected_side(model):
    model.picking.select(*STEM)
    rotation = model.picking.rotation(30.0)
    sk = model.document.skeleton
    joint = Joint(model.selection.point, model.selection.side)
    expected = thinned(rotate_fragment(sk, joint, 30.0))  # the document's union is thinned
    before = model.document
    built = apply_rotation(before, rotation, with_image=False)
    stack = QUndoStack()
    stack.push(SwapCommand(model, before, built.document, "rotate"))  # the push shows the result
    assert model.document is built.document and same_figure(model.document.figure, expected)
    assert before.operations == () and same_figure(before.figure, sk.figure)  # the shown one never changes
    stack.undo()
    assert model.document is before and same_figure(model.document.figure, sk.figure)
    stack.redo()
    assert same_figure(model.document.figure, expected) and model.document.operations == (rotation,)


def test_drag_without_selection_and_loop_joint_are_refused():
    m = ViewerModel()
    with pytest.raises(MedialEditError):
        m.drag.begin(1.0, 1.0)
    ring = Polygon([(10, 10), (90, 10), (90, 90), (10, 90)], [[(30, 30), (30, 70), (70, 70), (70, 30)]])
    ring = shapely.orient_polygons(ring)
    sk = build_skeleton(ring)
    m.doc.show(EditDocument(ring, sk, size=(100, 100)))
    m.picking.select(50.0, 20.0)  # on the loop around the hole
    with pytest.raises(DeformationError):
        m.drag.begin(50.0, 12.0)
    assert m.preview is None and m.document.operations == ()
    with pytest.raises(DeformationError):
        m.picking.rotation(float("nan"))  # a bad angle is refused by the core's Rotation
    with pytest.raises(DeformationError):
        apply(m, m.picking.rotation(20.0))
    assert m.document.operations == () and same_figure(m.document.figure, ring)


# -------------------------------------------------------------------------------- layers, pruning
def test_layers_and_prune_threshold(model):
    assert set(model.view.layers) == set(LAYERS)
    calls = record(model.events.layers_changed)
    model.view.set_layer("circles", True)
    assert model.view.layers["circles"] and calls
    with pytest.raises(KeyError):
        model.view.set_layer("nonsense", True)
    pruned = record(model.events.prune_changed)
    for eps in (0.0, 3.0, 12.0):
        model.view.set_prune_eps(eps)
        assert np.array_equal(model.view.shown_edges, prune(model.document.skeleton, eps))
    assert len(pruned) == 3
    info = model.doc.figure_info()
    assert info["components"] == 1 and info["holes"] == 0
    assert info["vertices"] == len(model.document.skeleton.nodes)
    # the T's outline: 8 corners (shapely's count of its exterior ring, less the closing point)
    assert info["outline vertices"] == len(model.document.figure.exterior.coords) - 1 == 8


# ------------------------------------------------------------------------------------------ drawing
def test_draw_polygon_points_and_mode():
    m = ViewerModel()
    m.set_mode(Mode.DRAW)
    for p in [(10, 10), (60, 12), (99, 99), (55, 70)]:
        m.draft.add(*p)
    m.draft.pop()
    m.draft.move(30, 40)
    assert m.draft.cursor == (30.0, 40.0)
    pts = m.draft.take()
    assert pts.tolist() == [[10, 10], [60, 12], [99, 99]]
    assert m.draft.points == [] and m.draft.cursor is None
    m.draft.add(1, 1)
    m.set_mode(Mode.ROTATE)  # leaving draw mode discards a half-drawn polygon
    assert m.draft.points == []


def test_a_spur_named_by_the_core_gives_way_to_a_shown_side():
    """Pressing near the outline at a joint can make the core's choose_side name a pruned-away spur (a sliver);
    the model turns a side that the pruned skeleton shows instead."""
    ring = shapely.orient_polygons(
        shapely.Point(60, 60).buffer(50, 64).difference(shapely.Point(60, 60).buffer(25, 64))
    )
    from medialedit.core.shape import normalize_figure

    ring = normalize_figure(ring)
    sk = build_skeleton(ring)
    m = ViewerModel()
    m.doc.show(EditDocument(ring, sk, size=(120, 120)))
    shown = prune(sk, m.view.prune_eps)
    for node in np.flatnonzero(np.asarray(sk.node_degree) >= 3):
        x, y = sk.nodes[node]
        sel = m.picking.select(float(x), float(y))
        if sel.point.node is None:
            continue
        spurs = [s for s in sel.sides if not shown[s.edge]]
        if not spurs:
            continue
        tip = sk.nodes[spurs[0].towards]  # the corner end of the spur: choose_side names the spur there
        named = choose_side(sk, sel.point, *tip)
        assert not shown[named.edge]
        press = m.selection.towards(*tip)
        side, target = press.side, press.target
        assert shown[side.edge]
        back = choose_side(sk, sel.point, *target)
        assert (back.edge, back.towards) == (side.edge, side.towards)
        with pytest.raises(DeformationError):  # the shown sides run round the hole: refused, not a sliver
            m.drag.begin(*tip)
        return
    pytest.fail("no vertex with a pruned spur on the ring")
