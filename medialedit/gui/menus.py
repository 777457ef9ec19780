"""The window's actions: menus, toolbar and keyboard shortcuts, wired to the window's controllers.

Every tooltip names the action's shortcut (e.g. "Open an image or a saved session (Ctrl+O)").
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QActionGroup, QKeySequence
from PySide6.QtWidgets import QStyle

from medialedit.gui.state import LAYER_TITLES, LAYERS, Mode

if TYPE_CHECKING:
    from medialedit.gui.window import MainWindow


def _action(w: MainWindow, text: str, slot: Callable[[], object], shortcuts=(), tip: str = "") -> QAction:
    action = QAction(text, w)
    if shortcuts:
        action.setShortcuts([QKeySequence(s) for s in shortcuts])
    if tip:
        action.setStatusTip(tip)
    set_tooltip(action, tip)
    action.triggered.connect(lambda _checked=False: slot())
    w.addAction(action)
    return action


def set_tooltip(action: QAction, tip: str = "") -> None:
    """The action's tooltip: ``tip`` (or its text) and its first shortcut, as the user types it."""
    text = tip or action.text().replace("&", "").removesuffix("...")
    keys = action.shortcut().toString(QKeySequence.SequenceFormat.NativeText)
    action.setToolTip(f"{text} ({keys})" if keys else text)


def make_actions(w: MainWindow) -> None:
    """Create the window's actions (``w.act_*``, ``w.layer_actions``), its menus and its toolbar."""
    files, edits, canvas = w.files, w.edits, w.canvas
    w.act_new = _action(w, "&New Drawing", files.new_drawing, ["Ctrl+N"], "Draw a polygon on a blank sheet")
    w.act_open = _action(w, "&Open...", files.open_dialog, ["Ctrl+O"], "Open an image or a saved session")
    w.act_save = _action(w, "&Save Session", files.save, ["Ctrl+S"], "Save the edit as a session (in place once saved)")
    w.act_save_as = _action(
        w, "Save Session &As...", files.save_session_as_dialog, ["Ctrl+Shift+S"], "Save the edit as a new session"
    )
    w.act_png = _action(w, "Export &PNG...", files.export_png_dialog, ["Ctrl+E"], "Save the bent image as PNG")
    w.act_svg = _action(
        w, "Export S&VG...", files.export_svg_dialog, ["Ctrl+Shift+E"], "Save figure and skeleton as SVG"
    )
    w.act_limit = _action(w, "Pixel &Limit...", files.pixel_limit_dialog, [], "The largest image opened as it is")
    w.act_quit = _action(w, "&Quit", w.close, ["Ctrl+Q"])
    w.act_undo = _action(w, "&Undo", edits.undo, ["Ctrl+Z"])
    w.act_redo = _action(w, "&Redo", edits.redo, ["Ctrl+Shift+Z", "Ctrl+Y"])
    w.act_apply = _action(w, "&Apply Angle", lambda: edits.apply_angle(w.panel.angle.value()), ["Ctrl+Return"])
    w.act_fit = _action(w, "&Fit to Window", canvas.fit, ["Ctrl+0"])
    w.act_actual = _action(w, "&Actual Size (100 %)", canvas.actual_size, ["Ctrl+1"])
    w.act_zoom_in = _action(w, "Zoom &In", lambda: canvas.zoom(1.25), ["Ctrl++", "Ctrl+="])
    w.act_zoom_out = _action(w, "Zoom &Out", lambda: canvas.zoom(0.8), ["Ctrl+-"])
    w.act_rotate = _action(w, "&Rotate Mode", lambda: w.set_mode(Mode.ROTATE), ["R"], "Click a joint, drag to bend")
    w.act_draw = _action(w, "&Draw Mode", lambda: w.set_mode(Mode.DRAW), ["D"], "Click vertices, Enter closes")
    w.act_reach = _action(w, "R&each Mode", lambda: w.set_mode(Mode.REACH), ["E"],
                          "Click two joints of a limb, then move its end to a target")
    group = QActionGroup(w)
    for act in (w.act_rotate, w.act_reach, w.act_draw):
        act.setCheckable(True)
        group.addAction(act)
    w.act_rotate.setChecked(True)
    w.layer_actions = {}
    view = w.model.view
    for i, name in enumerate(LAYERS):
        act = QAction(LAYER_TITLES[name], w)
        act.setCheckable(True)
        act.setChecked(view.layers[name])
        act.setShortcut(QKeySequence(f"Alt+{i + 1}"))
        set_tooltip(act, f"Show or hide the layer: {LAYER_TITLES[name]}")
        act.toggled.connect(lambda on, n=name: view.set_layer(n, on))
        w.addAction(act)
        w.layer_actions[name] = act
    _make_menus(w)
    _make_toolbar(w)


def _make_menus(w: MainWindow) -> None:
    bar = w.menuBar()
    file_menu = bar.addMenu("&File")
    file_menu.addAction(w.act_new)
    file_menu.addAction(w.act_open)
    w.recent_menu = file_menu.addMenu("Open &Recent")
    w.recent_menu.aboutToShow.connect(w.files.fill_recent)
    file_menu.addAction(w.act_save)
    file_menu.addAction(w.act_save_as)
    file_menu.addSeparator()
    file_menu.addAction(w.act_png)
    file_menu.addAction(w.act_svg)
    file_menu.addSeparator()
    file_menu.addAction(w.act_quit)
    edit_menu = bar.addMenu("&Edit")
    for act in (w.act_undo, w.act_redo, None, w.act_apply, None, w.act_rotate, w.act_reach, w.act_draw, None,
                w.act_limit):
        edit_menu.addSeparator() if act is None else edit_menu.addAction(act)
    view_menu = bar.addMenu("&View")
    for act in (w.act_fit, w.act_actual, w.act_zoom_in, w.act_zoom_out, None, *w.layer_actions.values(), None):
        view_menu.addSeparator() if act is None else view_menu.addAction(act)
    view_menu.addAction(w.dock.toggleViewAction())
    help_menu = bar.addMenu("&Help")
    help_menu.addAction(_action(w, "&How to Edit", w.show_help, ["F1"]))


def _make_toolbar(w: MainWindow) -> None:
    style = w.style()
    icons = {
        w.act_open: (QStyle.StandardPixmap.SP_DialogOpenButton, "Open"),
        w.act_save: (QStyle.StandardPixmap.SP_DialogSaveButton, "Save"),
        w.act_png: (QStyle.StandardPixmap.SP_FileIcon, "Export PNG"),
        w.act_undo: (QStyle.StandardPixmap.SP_ArrowBack, "Undo"),
        w.act_redo: (QStyle.StandardPixmap.SP_ArrowForward, "Redo"),
        w.act_fit: (QStyle.StandardPixmap.SP_TitleBarMaxButton, "Fit"),
    }
    for act, (pixmap, short) in icons.items():
        act.setIcon(style.standardIcon(pixmap))
        act.setIconText(short)
    w.act_rotate.setIconText("Rotate")
    w.act_reach.setIconText("Reach")
    w.act_draw.setIconText("Draw")
    tools = w.addToolBar("Main")
    tools.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
    tools.setObjectName("main-toolbar")
    for act in (
        w.act_open,
        w.act_save,
        w.act_png,
        None,
        w.act_undo,
        w.act_redo,
        None,
        w.act_rotate,
        w.act_reach,
        w.act_draw,
        None,
        w.act_fit,
    ):
        tools.addSeparator() if act is None else tools.addAction(act)
