"""The panel's Bend / Reach section: the numbers of a bend along a limb and of a reach with two joints.

The first joint (J of a bend, J1 of a reach) is the selected one. A bend takes the end point E, the total angle
and the number of links k (0: automatic, the core's default for the angle); a reach takes the second joint J2
and the target of the limb's end. Each has its Apply. An Alt+drag or a reach fills in the numbers it used, so
they can be adjusted and applied again.
"""

from __future__ import annotations

from PySide6.QtCore import Signal
from PySide6.QtWidgets import QDoubleSpinBox, QFormLayout, QGroupBox, QHBoxLayout, QLabel, QPushButton, QSpinBox

from medialedit.core.edit import Bend, Reach
from medialedit.core.edit.operations import MAX_BEND_LINKS
from medialedit.gui.chaining import ChainPreview
from medialedit.gui.model import ViewerModel
from medialedit.gui.signals import ModelSignals

COORDINATE_RANGE = 100_000.0


def _coordinate() -> QDoubleSpinBox:
    box = QDoubleSpinBox()
    box.setRange(-COORDINATE_RANGE, COORDINATE_RANGE)
    box.setDecimals(1)
    return box


def _pair(a: QDoubleSpinBox, b: QDoubleSpinBox, extra: QPushButton | None = None) -> QHBoxLayout:
    row = QHBoxLayout()
    for widget in (a, b, extra):
        if widget is not None:
            row.addWidget(widget)
    return row


class ChainBox(QGroupBox):
    """The Bend / Reach numbers and their Apply buttons, bound to a :class:`ViewerModel`."""

    bend_requested = Signal(float, float, float, object)  # ex, ey, total angle, k (None: automatic)
    reach_requested = Signal(float, float, float, float)  # x2, y2, tx, ty

    def __init__(self, model: ViewerModel, signals: ModelSignals) -> None:
        super().__init__("Bend / Reach")
        self.model = model
        form = QFormLayout(self)
        self.joint_label = QLabel("first joint: the selected one")
        self.joint_label.setWordWrap(True)
        form.addRow(self.joint_label)
        self.second_x, self.second_y = _coordinate(), _coordinate()
        self.second_x.setToolTip("A bend's end point E, or a reach's second joint J2 (x, pixels)")
        self.second_y.setToolTip("A bend's end point E, or a reach's second joint J2 (y, pixels)")
        form.addRow("End / joint 2", _pair(self.second_x, self.second_y))
        self.bend_angle = QDoubleSpinBox()
        self.bend_angle.setRange(-360.0, 360.0)
        self.bend_angle.setDecimals(1)
        self.bend_angle.setSuffix(" deg")
        self.bend_angle.setValue(90.0)
        self.links = QSpinBox()
        self.links.setRange(0, MAX_BEND_LINKS)
        self.links.setSpecialValueText("auto")
        self.links.setToolTip("The number of links k of a bend (auto: at least 8, no turn above 5 degrees)")
        self.apply_bend = QPushButton("Apply bend")
        self.apply_bend.setToolTip("Bend from the selected joint to the end point by the angle, over k links")
        self.apply_bend.clicked.connect(self._on_bend)
        form.addRow("Bend angle", self.bend_angle)
        form.addRow("Links k", self.links)
        form.addRow(self.apply_bend)
        self.target_x, self.target_y = _coordinate(), _coordinate()
        self.apply_reach = QPushButton("Apply reach")
        self.apply_reach.setToolTip("Turn the selected joint and joint 2 so that the limb's end meets the target")
        self.apply_reach.clicked.connect(self._on_reach)
        form.addRow("Reach target", _pair(self.target_x, self.target_y))
        form.addRow(self.apply_reach)
        signals.selection_changed.connect(self._on_selection)
        signals.preview_changed.connect(self._on_preview)
        self._on_selection()

    def links_value(self) -> int | None:
        """The k asked for (None: automatic)."""
        k = int(self.links.value())
        return None if k == 0 else k

    def _on_bend(self) -> None:
        self.bend_requested.emit(float(self.second_x.value()), float(self.second_y.value()),
                                 float(self.bend_angle.value()), self.links_value())

    def _on_reach(self) -> None:
        self.reach_requested.emit(float(self.second_x.value()), float(self.second_y.value()),
                                  float(self.target_x.value()), float(self.target_y.value()))

    def _on_selection(self) -> None:
        sel = self.model.selection
        if sel is None:
            self.joint_label.setText("first joint: none selected (click near the skeleton)")
        else:
            p = sel.point
            self.joint_label.setText(f"first joint: ({p.x:.1f}, {p.y:.1f}), radius {p.r:.1f}")
        for button in (self.apply_bend, self.apply_reach):
            button.setEnabled(sel is not None)

    def _on_preview(self) -> None:
        p = self.model.chain.preview
        if p is not None and (p.released or p.op is None):  # at the start and at the release, not every frame
            self.show_numbers(p)

    def show_numbers(self, preview: ChainPreview) -> None:
        """Fill in the numbers of a bend or reach in progress."""
        op = preview.op
        self.second_x.setValue(preview.second[0])
        self.second_y.setValue(preview.second[1])
        if isinstance(op, Bend):
            self.bend_angle.setValue(op.angle)
        elif isinstance(op, Reach):
            self.target_x.setValue(op.tx)
            self.target_y.setValue(op.ty)


__all__ = ["ChainBox"]
