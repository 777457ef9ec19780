"""The "unsaved changes?" question on Quit/close, Open and New Drawing, with the message box patched.

Oracle: the window's visible state (closed or not, the document shown, the file dialogs called) and the
session file read back by the core (``EditDocument.load_session``).
"""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QFileDialog, QMessageBox

from medialedit.core.edit import EditDocument, Rotation
from medialedit.gui.state import Mode
from tests.gui._gui import JOINT, TIP, open_and_wait, same_figure, wait_idle

B = QMessageBox.StandardButton


@pytest.fixture
def answers(monkeypatch):
    """Queue the answers to the unsaved-changes question; each question asked is recorded as its text. With no
    answer queued the box says Discard (so that the window can close at the end of a test)."""
    queue: list = []
    asked: list[str] = []

    def question(parent, title, text, buttons=None, default=None):
        assert buttons == B.Save | B.Discard | B.Cancel and default == B.Save
        asked.append(text)
        return queue.pop(0) if queue else B.Discard

    monkeypatch.setattr(QMessageBox, "question", staticmethod(question))
    return queue, asked


@pytest.fixture
def dialogs(monkeypatch):
    """File dialogs that record that they were shown and answer what is queued (empty: cancelled)."""
    shown: list[str] = []
    replies: dict[str, list[str]] = {"open": [], "save": []}

    def fake(kind):
        def dialog(*args, **kwargs):
            shown.append(kind)
            return (replies[kind].pop(0) if replies[kind] else "", "")

        return staticmethod(dialog)

    monkeypatch.setattr(QFileDialog, "getOpenFileName", fake("open"))
    monkeypatch.setattr(QFileDialog, "getSaveFileName", fake("save"))
    return shown, replies


def rotated(qtbot, window, path):
    opened = open_and_wait(qtbot, window, path)
    window.edits.apply_rotation(Rotation(*JOINT, *TIP, 30.0))
    wait_idle(qtbot, window)
    doc = window.model.document
    assert opened.operations == () and len(doc.operations) == 1 and window.files.has_unsaved_changes()
    return doc


def test_nothing_is_asked_without_unsaved_rotations(qtbot, window, t_png, answers, dialogs, tmp_path):
    _queue, asked = answers
    shown, replies = dialogs
    open_and_wait(qtbot, window, t_png)
    replies["open"].append(t_png)
    window.act_open.trigger()
    wait_idle(qtbot, window)
    assert shown == ["open"]
    # a rotation undone is no change; one saved in a session is none either
    window.edits.apply_rotation(Rotation(*JOINT, *TIP, 30.0))
    wait_idle(qtbot, window)
    window.act_undo.trigger()
    wait_idle(qtbot, window)
    assert window.model.document.operations == () and not window.files.has_unsaved_changes()
    window.act_redo.trigger()
    replies["save"].append(str(tmp_path / "kept.json"))
    qtbot.keyClick(window, Qt.Key.Key_S, Qt.KeyboardModifier.ControlModifier)
    wait_idle(qtbot, window)
    assert not window.files.has_unsaved_changes()
    window.act_new.trigger()
    assert window.model.document is None and window.model.mode is Mode.DRAW
    assert window.close() and asked == []


def test_close_cancel_discard_and_save(qtbot, window, t_png, answers, dialogs, tmp_path, messages):
    queue, asked = answers
    shown, replies = dialogs
    doc = rotated(qtbot, window, t_png)
    queue.append(B.Cancel)
    assert not window.close() and window.isVisible()
    assert len(asked) == 1 and "1 rotation not saved" in asked[0] and "quitting" in asked[0]
    assert window.model.document is doc and len(doc.operations) == 1
    # Save, but the file dialog is cancelled: nothing written, the window stays
    queue.append(B.Save)
    assert not window.close() and window.isVisible() and shown == ["save"]
    # Save into a folder that does not exist: a message, the window stays
    queue.append(B.Save)
    replies["save"].append(str(tmp_path / "no-such-folder" / "s.json"))
    assert not window.close() and window.isVisible()
    assert len(messages) == 1 and messages[0][0] == "warning"
    # Save into a file: written, and it reads back as the same edit; the window closes
    session = tmp_path / "edit.json"
    queue.append(B.Save)
    replies["save"].append(str(session))
    assert window.close() and not window.isVisible()
    again = EditDocument.load_session(session)
    assert again.operations == doc.operations and same_figure(again.figure, doc.figure)
    assert not window.files.has_unsaved_changes() and len(asked) == 4


def test_close_discard(qtbot, window, t_png, answers):
    queue, asked = answers
    rotated(qtbot, window, t_png)
    queue.append(B.Discard)
    qtbot.keyClick(window, Qt.Key.Key_Q, Qt.KeyboardModifier.ControlModifier)  # Quit
    assert not window.isVisible() and len(asked) == 1


def test_open_asks_first(qtbot, window, t_png, colour_png, answers, dialogs):
    queue, asked = answers
    shown, replies = dialogs
    doc = rotated(qtbot, window, t_png)
    # Cancel: no file dialog at all, the document stays
    queue.append(B.Cancel)
    qtbot.keyClick(window, Qt.Key.Key_O, Qt.KeyboardModifier.ControlModifier)
    assert shown == [] and window.model.document is doc and "opening another file" in asked[-1]
    # a drop or a recent file (open_path) asks too
    queue.append(B.Cancel)
    window.open_path(colour_png)
    wait_idle(qtbot, window)
    assert window.model.document is doc and len(asked) == 2
    # Discard: the dialog shows, the other file opens, asked once more only
    queue.append(B.Discard)
    replies["open"].append(colour_png)
    window.act_open.trigger()
    wait_idle(qtbot, window)
    assert shown == ["open"] and window.files.current_path == colour_png and window.model.document is not doc
    assert len(asked) == 3 and not window.files.has_unsaved_changes()


def test_new_drawing_asks_first(qtbot, window, t_png, answers):
    queue, asked = answers
    doc = rotated(qtbot, window, t_png)
    queue.append(B.Cancel)
    qtbot.keyClick(window, Qt.Key.Key_N, Qt.KeyboardModifier.ControlModifier)
    assert window.model.document is doc and window.model.mode is Mode.ROTATE
    assert "starting a new drawing" in asked[-1]
    queue.append(B.Discard)
    window.act_new.trigger()
    assert window.model.document is None and window.model.mode is Mode.DRAW
    assert window.undo_stack.count() == 0 and window.files.current_path is None and len(asked) == 2
