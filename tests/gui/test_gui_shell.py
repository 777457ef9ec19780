"""The editor as a thin shell over a plain-Python view model.

- the model's modules import no Qt at all (checked in a fresh interpreter);
- its events reach the widgets through the Qt adapter;
- a mouse move makes exactly one core call, ``hover`` (counted by wrapping the core's functions);
- jobs work on snapshots: the document shown is never changed;
- what the window shows follows the model: the hole count of a figure with holes (oracle: scipy's labelling of
  the background), the image layer's pixels after undo (oracle: the core's render of the document shown).
"""

from __future__ import annotations

import importlib
import math
import subprocess
import sys

import numpy as np
import pytest
from PySide6.QtGui import QImage
from PySide6.QtWidgets import QApplication
from scipy import ndimage

from medialedit.core.deform import Selection
from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.medial import Skeleton
from medialedit.core.output import render
from medialedit.gui import canvas as canvas_module
from medialedit.gui import layers as layers_module
from medialedit.gui import picking as picking_module
from medialedit.gui import state as state_module
from medialedit.gui.app import REPO_EXAMPLES, default_example
from medialedit.gui.edits import apply_rotation, session_history
from medialedit.gui.model import ViewerModel
from medialedit.gui.signals import ModelSignals
from tests.gui._gui import JOINT, TIP, left, open_and_wait, view_point, wait_idle

pick_module = importlib.import_module("medialedit.core.deform.pick")  # the module (the package exports the function)
hover_module = importlib.import_module("medialedit.core.deform.hover")
SHOULDER = (268.0, 164.0)  # the horse's foreleg at the shoulder (examples/README.md)


def test_the_model_imports_no_qt():
    code = (
        "import sys\n"
        "import medialedit.gui.model, medialedit.gui.picking, medialedit.gui.dragging, medialedit.gui.draft\n"
        "import medialedit.gui.state, medialedit.gui.events, medialedit.gui.edits\n"
        "m = medialedit.gui.model.ViewerModel()\n"
        "print(sorted(k for k in sys.modules if k.split('.')[0] in ('PySide6', 'shiboken6')))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_model_events_become_qt_signals(qtbot):
    model = ViewerModel()
    signals = ModelSignals(model)
    got: list[str] = []
    signals.layers_changed.connect(lambda: got.append("layers"))
    signals.mode_changed.connect(lambda: got.append("mode"))
    model.view.set_layer("circles", True)
    model.view.set_layer("circles", True)  # no change: no event
    from medialedit.gui.state import Mode

    model.set_mode(Mode.DRAW)
    assert got == ["layers", "mode"]


class Counter:
    """Calls into the core while the editor handles a mouse move: ``core`` counts the outermost ones (a core
    function called by the editor, not by another core function), and pick, resolve_joint and
    Skeleton.nearest_point are counted at any depth (for the record). Everything is wrapped in place."""

    OUTER = ("hover", "pick", "towards", "with_side", "cut_fragment", "figure_covers", "nearest_point", "walk",
             "sides", "resolve_joint", "fragment_segments", "prune")

    def __init__(self, monkeypatch) -> None:
        self.calls = {"core": 0, "pick": 0, "resolve_joint": 0, "nearest_point": 0}
        self.depth = 0

        def counted(name, fn):
            def wrapper(*args, **kwargs):
                if self.depth == 0:
                    self.calls["core"] += 1
                if name in self.calls and name != "core":
                    self.calls[name] += 1
                self.depth += 1
                try:
                    return fn(*args, **kwargs)
                finally:
                    self.depth -= 1

            return wrapper

        modules = [picking_module, pick_module, hover_module, layers_module, state_module, canvas_module]
        for module in modules:
            for name in self.OUTER:
                if callable(getattr(module, name, None)):
                    monkeypatch.setattr(module, name, counted(name, getattr(module, name)))
        for cls, names in ((Skeleton, ("nearest_point", "walk", "sides")), (Selection, ("towards", "with_side"))):
            for name in names:
                monkeypatch.setattr(cls, name, counted(name, getattr(cls, name)))

    def take(self) -> dict[str, int]:
        out = dict(self.calls)
        for k in self.calls:
            self.calls[k] = 0
        return out


def _moves(qtbot, window, points, counter) -> list[tuple[tuple[float, float], dict[str, int]]]:
    """Move the mouse through ``points``; each record counts the core calls of one move, its handling by every
    widget and the repaint of the canvas it causes."""
    canvas, vp = window.canvas, window.canvas.viewport()
    out = []
    for x, y in points:
        p = view_point(canvas, x, y)
        s = canvas.mapToScene(p)
        QApplication.processEvents()
        counter.take()
        qtbot.mouseMove(vp, p)
        QApplication.processEvents()
        vp.repaint()
        out.append(((s.x(), s.y()), counter.take()))
    return out


def test_one_core_call_per_mouse_move(qtbot, window, monkeypatch, capsys):
    doc = open_and_wait(qtbot, window, default_example())
    sk, canvas = doc.skeleton, window.canvas
    tol = canvas.tolerance()
    # the benchmark's hover path, then a path over the foreleg and the belly
    ring = [(230 + 40 * math.cos(k / 5), 200 + 30 * math.sin(k / 5)) for k in range(30)]
    leg = [(262 + 6 * math.cos(k / 3), 175 + 3.5 * k) for k in range(30)]
    outside = [(5.0 + 3 * k, 5.0) for k in range(10)]
    counter = Counter(monkeypatch)
    free = _moves(qtbot, window, ring + leg + outside, counter)
    qtbot.mouseClick(canvas.viewport(), left(), pos=view_point(canvas, *SHOULDER))
    assert window.model.selection is not None
    selected = _moves(qtbot, window, ring + leg + outside, counter)
    near = [(xy, c) for xy, c in selected if _distance(sk, xy) <= tol]
    far = [(xy, c) for xy, c in selected if _distance(sk, xy) > tol]
    assert near and far
    for xy, c in free + selected:  # exactly one core call, whatever is selected and wherever the cursor is
        assert c["core"] == 1, (xy, c)
    assert window.model.hover is not None

    def mean(records, key):
        return sum(c[key] for _, c in records) / max(len(records), 1)

    with capsys.disabled():
        for title, records in (("nothing selected", free), ("joint selected", selected), ("  of which near", near)):
            print(
                f"\nper move on the horse, {title} ({len(records)} moves): core calls {mean(records, 'core'):.2f}, "
                f"pick {mean(records, 'pick'):.2f}, resolve_joint {mean(records, 'resolve_joint'):.2f}, "
                f"nearest_point {mean(records, 'nearest_point'):.2f}"
            )


def _distance(sk: Skeleton, xy) -> float:
    return float(Skeleton.nearest_point(sk, *xy).distance)


def test_jobs_apply_on_snapshots_the_shown_document_never_changes(qtbot, window, t_png):
    doc = open_and_wait(qtbot, window, t_png)
    figure, skeleton, picture = doc.figure, doc.skeleton, render(doc)
    window.edits.apply_rotation(Rotation(*JOINT, *TIP, 30.0))
    wait_idle(qtbot, window)
    shown = window.model.document
    assert shown is not doc and len(shown.operations) == 1
    assert doc.operations == () and doc.figure is figure and doc.skeleton is skeleton
    assert np.array_equal(render(doc), picture)  # a render of the old one still gives the old picture
    # the session's history: one document per rotation before it, oldest first, each left as it was
    built = apply_rotation(shown, Rotation(*JOINT, *TIP, -15.0), with_image=False)
    history = session_history(built.document)
    assert [len(d.operations) for d in history] == [0, 1]
    assert history[0].figure.equals(doc.figure) and history[1].figure.equals(shown.figure)
    assert len(built.document.operations) == 2 and len(shown.operations) == 1


def _pixmap_rgba(item) -> np.ndarray:
    """The pixels the canvas's image layer shows, (H, W, 4) uint8."""
    image = item.pixmap().toImage().convertToFormat(QImage.Format.Format_RGBA8888)
    h, w = image.height(), image.width()
    data = np.frombuffer(bytes(image.constBits()), np.uint8, count=image.sizeInBytes())
    return data.reshape(h, image.bytesPerLine())[:, : 4 * w].reshape(h, w, 4)


def test_undo_and_redo_refresh_the_image_layer(qtbot, window, t_png):
    doc = open_and_wait(qtbot, window, t_png)
    item = window.canvas.image_item
    first = render(doc)
    assert np.array_equal(_pixmap_rgba(item), first)
    window.edits.apply_rotation(Rotation(*JOINT, *TIP, 40.0))
    wait_idle(qtbot, window)
    bent = render(window.model.document)
    assert not np.array_equal(bent, first)
    assert np.array_equal(_pixmap_rgba(item), bent)
    window.act_undo.trigger()
    wait_idle(qtbot, window)
    assert window.model.document is doc
    assert np.array_equal(_pixmap_rgba(item), first)  # the pixels on screen, not only the model
    window.act_redo.trigger()
    wait_idle(qtbot, window)
    assert np.array_equal(_pixmap_rgba(item), bent)


@pytest.mark.parametrize("name", ["scissors.png", "key.png"])
def test_hole_count_of_a_figure_with_holes(qtbot, window, name):
    doc = open_and_wait(qtbot, window, str(REPO_EXAMPLES / name))
    labels, n = ndimage.label(~doc.mask)  # background components; the holes are those off the border
    border = set(np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]])).tolist())
    holes = len(set(range(1, n + 1)) - border)
    assert holes >= 1
    assert window.panel.info_labels["holes"].text() == str(holes)
    assert window.model.doc.figure_info()["holes"] == holes


def test_session_rotations_undo_one_by_one(qtbot, window, t_png, tmp_path):
    doc = EditDocument.from_image(t_png)
    doc.apply(Rotation(*JOINT, *TIP, 30.0))
    doc.apply(Rotation(*JOINT, *TIP, -10.0))
    session = tmp_path / "two.json"
    doc.save_session(session)
    loaded = open_and_wait(qtbot, window, str(session))
    assert window.undo_stack.count() == 2 and window.undo_stack.isClean()
    for expected in (1, 0):
        window.act_undo.trigger()
        wait_idle(qtbot, window)
        assert len(window.model.document.operations) == expected
    assert window.model.document.figure.equals(loaded.initial_figure)
    assert np.array_equal(_pixmap_rgba(window.canvas.image_item), render(window.model.document))


def test_a_picture_that_fails_is_one_message(qtbot, window, t_png, messages, monkeypatch):
    """The picture of a document shown by undo is rendered off the UI thread; should that fail, the user gets one
    message and the document stays shown (no retry loop: showing it again must not render again)."""
    from medialedit.core.errors import MedialEditError
    from medialedit.gui import edit_control

    open_and_wait(qtbot, window, t_png)
    window.edits.apply_rotation(Rotation(*JOINT, *TIP, 30.0))
    wait_idle(qtbot, window)

    def broken(document):
        raise MedialEditError("no picture today")

    monkeypatch.setattr(edit_control, "render_picture", broken)
    window.pictures.clear()  # as for pictures beyond the budget: undo renders the one to show
    window.act_undo.trigger()
    wait_idle(qtbot, window, timeout=5_000)
    assert [text for _kind, text in messages] == ["no picture today"]
    assert window.model.document.operations == ()
