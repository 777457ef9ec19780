"""The window's actions: menus, toolbar and keyboard shortcuts (a mixin of :class:`MainWindow`)."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QActionGroup, QKeySequence
from PySide6.QtWidgets import QStyle

from medialedit.gui.model import LAYER_TITLES, LAYERS, Mode


class ActionsMixin:
    """Builds the actions of the main window; the slots they call are the window's."""

    def _action(self, text: str, slot, shortcuts=(), tip: str = "") -> QAction:
        action = QAction(text, self)
        if shortcuts:
            action.setShortcuts([QKeySequence(s) for s in shortcuts])
        if tip:
            action.setStatusTip(tip)
        action.triggered.connect(lambda _checked=False: slot())
        self.addAction(action)
        return action

    def _make_actions(self) -> None:
        a = self._action
        self.act_new = a("&New Drawing", self.new_drawing, ["Ctrl+N"], "Draw a polygon on a blank sheet")
        self.act_open = a("&Open...", self.open_dialog, ["Ctrl+O"], "Open an image or a saved session")
        self.act_save = a("&Save Session...", self.save_session_dialog, ["Ctrl+S"], "Save the edit as a session")
        self.act_png = a("Export &PNG...", self.export_png_dialog, ["Ctrl+E"], "Save the bent image as PNG")
        self.act_svg = a("Export S&VG...", self.export_svg_dialog, [], "Save figure and skeleton as SVG")
        self.act_quit = a("&Quit", self.close, ["Ctrl+Q"])
        self.act_undo = a("&Undo", self.undo, ["Ctrl+Z"])
        self.act_redo = a("&Redo", self.redo, ["Ctrl+Shift+Z", "Ctrl+Y"])
        self.act_apply = a("&Apply Angle", lambda: self.apply_angle(self.panel.angle.value()), ["Ctrl+Return"])
        self.act_fit = a("&Fit to Window", self.canvas.fit, ["Ctrl+0"])
        self.act_zoom_in = a("Zoom &In", lambda: self.canvas.zoom(1.25), ["Ctrl++", "Ctrl+="])
        self.act_zoom_out = a("Zoom &Out", lambda: self.canvas.zoom(0.8), ["Ctrl+-"])
        self.act_rotate = a("&Rotate Mode", lambda: self.set_mode(Mode.ROTATE), ["R"], "Click a joint, drag to bend")
        self.act_draw = a("&Draw Mode", lambda: self.set_mode(Mode.DRAW), ["D"], "Click vertices, Enter closes")
        group = QActionGroup(self)
        for act in (self.act_rotate, self.act_draw):
            act.setCheckable(True)
            group.addAction(act)
        self.act_rotate.setChecked(True)
        self.layer_actions: dict[str, QAction] = {}
        for i, name in enumerate(LAYERS):
            act = QAction(LAYER_TITLES[name], self)
            act.setCheckable(True)
            act.setChecked(self.model.layers[name])
            act.setShortcut(QKeySequence(f"Ctrl+{i + 1}"))
            act.toggled.connect(lambda on, n=name: self.model.set_layer(n, on))
            self.addAction(act)
            self.layer_actions[name] = act
        self.model.layers_changed.connect(self._sync_layers)

        bar = self.menuBar()
        file_menu = bar.addMenu("&File")
        file_menu.addAction(self.act_new)
        file_menu.addAction(self.act_open)
        self.recent_menu = file_menu.addMenu("Open &Recent")
        self.recent_menu.aboutToShow.connect(self._fill_recent)
        file_menu.addAction(self.act_save)
        file_menu.addSeparator()
        file_menu.addAction(self.act_png)
        file_menu.addAction(self.act_svg)
        file_menu.addSeparator()
        file_menu.addAction(self.act_quit)
        edit_menu = bar.addMenu("&Edit")
        edit_menu.addAction(self.act_undo)
        edit_menu.addAction(self.act_redo)
        edit_menu.addSeparator()
        edit_menu.addAction(self.act_apply)
        edit_menu.addSeparator()
        edit_menu.addAction(self.act_rotate)
        edit_menu.addAction(self.act_draw)
        view_menu = bar.addMenu("&View")
        view_menu.addAction(self.act_fit)
        view_menu.addAction(self.act_zoom_in)
        view_menu.addAction(self.act_zoom_out)
        view_menu.addSeparator()
        for act in self.layer_actions.values():
            view_menu.addAction(act)
        view_menu.addSeparator()
        view_menu.addAction(self.dock.toggleViewAction())
        help_menu = bar.addMenu("&Help")
        help_menu.addAction(self._action("&How to Edit", self._show_help, ["F1"]))

        style = self.style()
        icons = {
            self.act_open: (QStyle.StandardPixmap.SP_DialogOpenButton, "Open"),
            self.act_save: (QStyle.StandardPixmap.SP_DialogSaveButton, "Save"),
            self.act_png: (QStyle.StandardPixmap.SP_FileIcon, "Export PNG"),
            self.act_undo: (QStyle.StandardPixmap.SP_ArrowBack, "Undo"),
            self.act_redo: (QStyle.StandardPixmap.SP_ArrowForward, "Redo"),
            self.act_fit: (QStyle.StandardPixmap.SP_TitleBarMaxButton, "Fit"),
        }
        for act, (pixmap, short) in icons.items():
            act.setIcon(style.standardIcon(pixmap))
            act.setIconText(short)
        self.act_rotate.setIconText("Rotate")
        self.act_draw.setIconText("Draw")
        tools = self.addToolBar("Main")
        tools.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
        tools.setObjectName("main-toolbar")
        for act in (
            self.act_open,
            self.act_save,
            self.act_png,
            None,
            self.act_undo,
            self.act_redo,
            None,
            self.act_rotate,
            self.act_draw,
            None,
            self.act_fit,
        ):
            if act is None:
                tools.addSeparator()
            else:
                tools.addAction(act)
