"""The joint the editor shows is the joint the drag turns about, also next to the disk of an earlier rotation.

After a rotation at the horse's shoulder the disk laid back there has clusters of spoke vertices; a click at
the old joint snaps (``snap_joint``) to one of them, while the core's ``resolve_joint``, which
``EditDocument.apply`` and ``begin_preview`` use, gives way to another. Those spokes are hidden by pruning, so
the pick moves the click onto the shown skeleton (the selection's click and snap radius 0). Oracle:
``resolve_joint`` called directly on the selection's click, snap radius and the target, and the joint of the
step the document records.
"""

from __future__ import annotations

import numpy as np
import pytest

from medialedit.core.deform import Joint, resolve_joint, snap_joint
from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.shape import rotate_points
from medialedit.gui.edits import apply_rotation
from medialedit.gui.model import ViewerModel
from tests.gui._gui import left, open_and_wait, view_point, wait_idle

SHOULDER = (268.0, 164.0)  # examples/README.md: the horse's foreleg at the shoulder
LEG = (269.0, 250.0)
FIRST = Rotation(*SHOULDER, *LEG, 30.0)


def _key(joint: Joint) -> tuple:
    p, s = joint.point, joint.side
    return (p.x, p.y, p.node, p.edge, s.edge, s.towards)


def _diverging_click(skeleton, target) -> tuple[float, float]:
    """A click within 3 px of the old joint where snap_joint and resolve_joint name different points."""
    for dx in np.arange(-3.0, 3.01, 1.0):
        for dy in np.arange(-3.0, 3.01, 1.0):
            x, y = SHOULDER[0] + dx, SHOULDER[1] + dy
            snapped = snap_joint(skeleton, x, y)
            resolved = resolve_joint(skeleton, x, y, *target).point
            if (snapped.x, snapped.y) != (resolved.x, resolved.y) and snapped.r > 1.0:
                return float(x), float(y)
    pytest.fail("no click near the old joint where snap_joint and resolve_joint differ")


@pytest.fixture
def bent_horse():
    from medialedit.gui.app import default_example

    doc = EditDocument.from_image(default_example())
    doc.apply(FIRST)
    leg = tuple(rotate_points(np.array([LEG]), doc.steps[-1].cut.centre, FIRST.angle)[0])  # the turned leg
    return doc, leg


def test_model_selects_hovers_and_drags_the_cores_resolved_joint(bent_horse):
    doc, leg = bent_horse
    sk = doc.skeleton
    click = _diverging_click(sk, leg)
    at_click = resolve_joint(sk, *click, *leg)
    snapped = snap_joint(sk, *click)
    assert (at_click.point.x, at_click.point.y) != (snapped.x, snapped.y)
    m = ViewerModel()
    m.doc.show(doc)
    sel = m.picking.select(*click)
    core = resolve_joint(sk, *sel.click, *leg, snap=sel.snap)  # what a press on the leg turns about
    # the selection is what its own rotation resolves to, for every side offered
    for i in range(len(sel.sides)):
        m.picking.set_side(i)
        s = m.selection
        r = m.picking.rotation(10.0)
        assert _key(Joint(s.point, s.side)) == _key(resolve_joint(sk, r.x, r.y, r.tx, r.ty, snap=r.snap))
    m.picking.select(*click)
    # hovering at the click announces the joint the click selects; hovering on the leg, the one a press turns
    hover = m.picking.hover_at(*click, tolerance=3.0)
    assert (hover.joint_point.x, hover.joint_point.y) == (m.selection.point.x, m.selection.point.y)
    hover = m.picking.hover_at(*leg, tolerance=1.0)
    assert hover.cut is not None and _key(hover.cut.joint) == _key(core)
    # a press on the turned leg: the selection becomes the joint the preview cuts at; the applied step agrees
    preview = m.drag.begin(*leg)
    assert _key(preview.cut.joint) == _key(core)
    assert _key(Joint(m.selection.point, m.selection.side)) == _key(core)
    cx, cy = preview.cut.centre
    m.drag.to(cx + 40.0, cy + 40.0)
    built = apply_rotation(m.document, m.drag.finish(), with_image=False)
    m.doc.show(built.document)
    doc = m.document
    assert len(doc.operations) == 2 and _key(doc.steps[-1].cut.joint) == _key(core)


def test_window_draws_the_joint_the_drag_turns_about(qtbot, window, messages):
    from medialedit.gui.app import default_example

    open_and_wait(qtbot, window, default_example())
    window.edits.apply_rotation(FIRST)
    wait_idle(qtbot, window)
    doc = window.model.document
    assert len(doc.operations) == 1
    leg = tuple(rotate_points(np.array([LEG]), doc.steps[-1].cut.centre, FIRST.angle)[0])
    canvas = window.canvas
    vp = canvas.viewport()

    def seen(x, y):  # the image point under the viewport pixel showing (x, y)
        s = canvas.mapToScene(view_point(canvas, x, y))
        return s.x(), s.y()

    click = _diverging_click(doc.skeleton, seen(*leg))
    qtbot.mouseClick(vp, left(), pos=view_point(canvas, *click))
    assert window.model.selection is not None
    sel = window.model.selection
    core = resolve_joint(doc.skeleton, *sel.click, *seen(*leg), snap=sel.snap)
    # hovering over the leg draws, as the joint, the one a press there turns about
    qtbot.mouseMove(vp, view_point(canvas, *leg))
    assert _key(canvas.overlay.shown_joint()) == _key(core)
    # drag the leg back: the joint drawn and named during the drag is the one the applied step used
    start, end = view_point(canvas, *leg), view_point(canvas, leg[0] - 40, leg[1])
    qtbot.mousePress(vp, left(), pos=start)
    for k in range(1, 5):
        qtbot.mouseMove(vp, start + (end - start) * (k / 4))
    assert window.model.preview is not None
    assert _key(canvas.overlay.shown_joint()) == _key(core)
    assert f"({core.point.x:.1f}, {core.point.y:.1f})" in window.panel.joint_label.text()
    qtbot.mouseRelease(vp, left(), pos=end)
    wait_idle(qtbot, window)
    doc = window.model.document
    assert messages == [] and len(doc.operations) == 2
    assert _key(doc.steps[-1].cut.joint) == _key(core)
