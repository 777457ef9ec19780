"""The editor soak of issue 6: a scripted session of 100 drags on the real window, with undo and redo by their
shortcuts in between, on the default example (the horse), then a few on the colour lizard.

Real mouse events on the canvas viewport (a click picks the joint, a press on the limb and moves along an arc
turn it, the release applies), a synchronous repaint after every move. Fails on any exception: in a Qt slot or
virtual method (pytest-qt's capture, checked at every checkpoint), one that the canvas would swallow (the
model's entry points are wrapped to record them), or an error box. Every 10 drags it counts what lives long:
the scene's graphics items, the window's QObject children, the Python wrappers of QObjects, graphics items,
pixmaps and undo commands, the jobs kept alive, the model's cached cuts, the overlay's cached paths; they must
stay bounded (the counts that may grow, the undo entries and the document's steps, must match the script's own
bookkeeping exactly).

Oracle: the script's own model of the undo stack (push drops the redo entries, undo and redo move the index);
the core replaying the applied rotations (EditDocument.apply) gives the figure the window shows; undoing all
gives the first figure back exactly.
"""

from __future__ import annotations

import collections
import gc
import math
import time
import weakref

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QObject, Qt
from PySide6.QtGui import QPixmap, QUndoCommand
from PySide6.QtWidgets import QApplication, QFileDialog, QGraphicsItem
from shiboken6 import isValid

from medialedit.core.deform import Cut
from medialedit.core.deform.pick import MAX_SHARED_CUTS as MAX_CUTS
from medialedit.core.edit import EditDocument
from medialedit.core.shape import rotate_points
from medialedit.gui import jobs as jobs_module
from medialedit.gui.app import REPO_EXAMPLES, default_example
from medialedit.gui.dragging import Dragging
from medialedit.gui.picking import Picking
from tests.gui._gui import left, open_and_wait, same_figure, view_point, wait_idle

DRAGS = 100
CHECK_EVERY = 10
FRAMES = 4  # mouse moves per drag after the one that starts it
# (joint, a point on the limb that turns, angle): the horse's foreleg and head (examples/README.md) and a hind leg
HORSE = [
    ((268.0, 164.0), (269.0, 250.0), 25.0),
    ((288.0, 84.0), (335.0, 45.0), -25.0),
    ((103.0, 205.0), (120.0, 270.0), 20.0),
]
LIZARD = [((374.0, 148.0), (396.0, 108.0), 30.0), ((170.0, 210.0), (99.0, 213.0), 20.0)]
CTRL = Qt.KeyboardModifier.ControlModifier
SHIFT = Qt.KeyboardModifier.ShiftModifier
UNDO_REDO = {  # what follows drag i, by i % 4: the net gain is two applied rotations every four drags
    0: [],
    1: ["undo"],
    2: ["undo", "redo"],
    3: ["undo", "undo", "redo"],
}


class Script:
    """The undo stack as the script expects it: entries and the index of the next one."""

    def __init__(self) -> None:
        self.entries = 0
        self.index = 0

    def push(self) -> None:
        self.entries = self.index + 1
        self.index += 1

    def undo(self) -> None:
        self.index = max(0, self.index - 1)

    def redo(self) -> None:
        self.index = min(self.entries, self.index + 1)


@pytest.fixture
def swallowed(monkeypatch):
    """Exceptions raised by the model's entry points that the canvas calls (it turns them into messages or
    ignores a frame); recorded here so that the soak sees them."""
    seen: list[tuple[str, BaseException]] = []
    entry_points = [(Picking, "hover_at"), (Picking, "click_at")]
    entry_points += [(Dragging, name) for name in ("begin", "to", "finish", "cancel")]
    for part, name in entry_points:
        real = getattr(part, name)

        def wrapped(self, *args, _real=real, _name=f"{part.__name__}.{name}", **kwargs):
            try:
                return _real(self, *args, **kwargs)
            except BaseException as err:
                seen.append((_name, err))
                raise

        monkeypatch.setattr(part, name, wrapped)
    return seen


def _live(kind) -> int:
    """Python objects of ``kind`` alive (wrappers whose C++ object Qt has deleted, which ``findChildren`` can
    leave behind until the collector runs, do not count)."""
    return sum(1 for o in gc.get_objects() if isinstance(o, kind) and (not isinstance(o, QObject) or isValid(o)))


def _children(window) -> collections.Counter:
    return collections.Counter(type(o).__name__ for o in window.findChildren(QObject))


def census(window) -> dict[str, int]:
    """What a leak would make grow with the number of drags."""
    gc.collect()
    return {
        "undo entries": window.undo_stack.count(),
        "scene items": len(window.canvas.scene().items()),
        "window QObject children": sum(_children(window).values()),
        "live QObjects": _live(QObject),
        "live graphics items": _live(QGraphicsItem),
        "live pixmaps": _live(QPixmap),
        "live undo commands": _live(QUndoCommand),
        "live jobs": _live(jobs_module.Job),
        "live cuts": _live(Cut),
        "retired jobs": len(window.jobs._retired),
        "running jobs": len(window.jobs._running),
        "cached cuts": len(window.model.picking.cuts()),
        "cached paths": len(window.canvas.overlay._paths),
    }


def _net_angle(doc, joint) -> float:
    """The sum of the applied rotations' angles at ``joint`` (clicks within 2 px of it)."""
    return sum(op.angle for op in doc.operations if math.hypot(op.x - joint[0], op.y - joint[1]) < 2.0)


def one_drag(qtbot, window, joint, limb0, angle) -> None:
    """Click ``joint``; press on the limb where it is now (``limb0`` turned by the rotations applied there so
    far), move along the arc about the joint by ``angle`` (back by it when the limb is turned already), release."""
    canvas, vp = window.canvas, window.canvas.viewport()
    doc = window.model.document
    net = _net_angle(doc, joint)
    turn = -angle if abs(net) > 0.5 * abs(angle) else angle
    limb = rotate_points(np.array([limb0]), joint, net)[0]
    qtbot.mouseClick(vp, left(), pos=view_point(canvas, *joint))
    sel = window.model.selection
    assert sel is not None, f"no joint picked at {joint}"
    c = (sel.point.x, sel.point.y)
    qtbot.mousePress(vp, left(), pos=view_point(canvas, *limb))
    for k in range(0, FRAMES + 1):
        p = rotate_points(np.array([limb]), c, turn * k / FRAMES)[0] if k else limb + (3.0, 3.0)
        qtbot.mouseMove(vp, view_point(canvas, *p))
        vp.repaint()
    assert window.model.preview is not None, f"no drag started at {joint}"
    qtbot.mouseRelease(vp, left(), pos=view_point(canvas, *p))
    wait_idle(qtbot, window)


def run_session(qtbot, window, script, drags, joints, exceptions, swallowed, messages) -> list[dict[str, int]]:
    """``drags`` drags over ``joints`` in turn with the undo/redo pattern; a census every CHECK_EVERY drags."""
    samples = []
    for i in range(drags):
        joint, limb, angle = joints[i % len(joints)]
        before = len(window.model.document.operations)
        one_drag(qtbot, window, joint, limb, angle)
        applied = len(window.model.document.operations)
        assert applied == before + 1, f"drag {i} at {joint} was not applied: {messages}"
        script.push()
        for action in UNDO_REDO[i % 4]:
            if action == "undo":
                qtbot.keyClick(window, Qt.Key.Key_Z, CTRL)
                script.undo()
            else:  # the two redo shortcuts in turn
                qtbot.keyClick(window, *((Qt.Key.Key_Y, CTRL) if i % 8 < 4 else (Qt.Key.Key_Z, CTRL | SHIFT)))
                script.redo()
            wait_idle(qtbot, window)
        assert window.undo_stack.count() == script.entries and window.undo_stack.index() == script.index
        assert len(window.model.document.operations) == script.index
        if (i + 1) % CHECK_EVERY == 0:
            assert not exceptions, f"exceptions in Qt after drag {i}: {exceptions}"
            assert not swallowed, f"exceptions the canvas swallowed after drag {i}: {swallowed}"
            assert messages == [], f"error boxes after drag {i}: {messages}"
            samples.append(census(window))
    return samples


def assert_bounded(samples: list[dict[str, int]], script: Script) -> None:
    """No count grows with the drags: the items constant (the children within two), the caches within their
    bounds, the live wrappers no more after the 100th drag than once the list of finished jobs is full, the undo
    commands and cuts only as many as the undo entries need."""
    first = samples[0]
    # what other objects of the test session (earlier tests' windows, waiting for the collector) hold is
    # constant: the Python counts are judged against the first census
    extra_jobs = first["live jobs"] - first["retired jobs"]
    extra_cuts = first["live cuts"] - first["undo entries"] - first["cached cuts"]
    extra_commands = first["live undo commands"] - first["undo entries"]
    for s in samples:
        assert s["scene items"] == first["scene items"], samples
        # (one or two of Qt's own timers come and go)
        assert abs(s["window QObject children"] - first["window QObject children"]) <= 2, samples
        assert s["running jobs"] == 0 and s["retired jobs"] <= jobs_module.RETIRED, samples
        assert s["live jobs"] - s["retired jobs"] <= extra_jobs, samples
        assert s["cached cuts"] <= MAX_CUTS + 1 and s["cached paths"] <= 33, samples
        assert s["live pixmaps"] <= first["live pixmaps"] + 2, samples
        assert s["live graphics items"] <= first["live graphics items"], samples
        # undo commands and cuts held by the history grow with it, and only with it (a cut per step, the cached
        # ones, the document's preview cut)
        assert s["live undo commands"] - s["undo entries"] <= extra_commands, samples
        assert s["live cuts"] - s["undo entries"] - s["cached cuts"] <= extra_cuts, samples
    # from the census where the list of finished jobs is full (undo and redo start no job when the picture to
    # show is kept, so that takes some drags)
    full = [i for i, s in enumerate(samples) if s["retired jobs"] >= jobs_module.RETIRED]
    late = samples[full[0] if full else 3 :]
    assert len(late) >= 2, samples
    for kind in ("live QObjects", "live graphics items", "live pixmaps"):
        assert max(s[kind] for s in late) <= late[0][kind] + 2, (kind, samples)
    assert samples[-1]["undo entries"] == script.entries


def test_soak_100_drags_with_undo_redo(qtbot, window, messages, swallowed, monkeypatch, capsys):
    QApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete.value)  # earlier tests' widgets go first
    gc.collect()
    t0 = time.perf_counter()
    path = default_example()
    doc = open_and_wait(qtbot, window, path)
    script = Script()
    with qtbot.captureExceptions() as exceptions:
        samples = run_session(qtbot, window, script, DRAGS, HORSE, exceptions, swallowed, messages)
    assert_bounded(samples, script)
    assert script.index == DRAGS // 2  # the pattern leaves one rotation in two applied
    # the core replaying the applied rotations makes the figure the window shows
    oracle = EditDocument.from_image(path)
    for rotation in window.model.document.operations:
        oracle.apply(rotation)
    assert same_figure(window.model.document.figure, oracle.figure)
    horse_s = time.perf_counter() - t0
    gone = [weakref.ref(doc), weakref.ref(window.model.document)]  # the one opened, the one shown last
    del doc, oracle

    # the colour lizard, opened with Ctrl+O: the unsaved rotations are asked about (answered Discard)
    lizard = str(REPO_EXAMPLES / "lizard.png")
    monkeypatch.setattr(QFileDialog, "getOpenFileName", staticmethod(lambda *a, **k: (lizard, "")))
    qtbot.keyClick(window, Qt.Key.Key_O, CTRL)
    wait_idle(qtbot, window)
    assert len(messages) == 1 and messages[0][0] == "question"
    messages.clear()
    colour = window.model.document
    assert colour.source.is_colour
    gc.collect()
    assert [ref() for ref in gone] == [None, None]  # nothing keeps the horse's documents (cuts, figures) alive
    script = Script()
    with qtbot.captureExceptions() as exceptions:
        more = run_session(qtbot, window, script, 2 * CHECK_EVERY, LIZARD, exceptions, swallowed, messages)
    assert_bounded(samples[:1] + more, script)
    # undo everything: the first figure comes back exactly
    with qtbot.captureExceptions() as exceptions:
        while window.undo_stack.canUndo():
            qtbot.keyClick(window, Qt.Key.Key_Z, CTRL)
            wait_idle(qtbot, window)
    assert not exceptions and not swallowed and messages == []
    assert window.model.document is colour
    assert colour.operations == () and colour.figure.equals_exact(colour.initial_figure, 0.0)
    with capsys.disabled():
        print(
            f"\nsoak: {DRAGS} horse drags in {horse_s:.1f} s, {2 * CHECK_EVERY} lizard drags, total "
            f"{time.perf_counter() - t0:.1f} s; census after every {CHECK_EVERY} horse drags: "
            + "; ".join(f"{k} {[s[k] for s in samples]}" for k in samples[0])
        )
