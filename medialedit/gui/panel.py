"""The side panel: layers, pruning threshold, binarization, the numeric angle for the selected joint, the
numbers of a bend or a reach (:mod:`medialedit.gui.chain_panel`), and information about the figure."""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDoubleSpinBox,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSlider,
    QVBoxLayout,
    QWidget,
)

from medialedit.gui.chain_panel import ChainBox
from medialedit.gui.model import ViewerModel
from medialedit.gui.signals import ModelSignals
from medialedit.gui.state import LAYER_TITLES, LAYERS

EPS_MAX = 20.0
EPS_STEPS_PER_PX = 10  # the slider moves in tenths of a pixel
INFO_TITLES = {
    "components": "Components",
    "holes": "Holes",
    "outline vertices": "Outline vertices",
    "vertices": "Skeleton vertices",
    "edges": "Skeleton edges",
    "shown edges": "Shown edges",
    "radius": "Radius under cursor",
    "rebuild": "Last rebuild",
}


class Panel(QWidget):
    """Controls and read-outs bound to a :class:`ViewerModel`."""

    apply_angle_requested = Signal(float)
    binarize_requested = Signal(object, bool)  # threshold (float or None = automatic), invert

    def __init__(self, model: ViewerModel, signals: ModelSignals, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.model = model
        layout = QVBoxLayout(self)
        self.chain_box = ChainBox(model, signals)  # Bend / Reach
        for box in (self._layers_box(), self._pruning_box(), self._rotation_box(), self.chain_box, self._info_box()):
            layout.addWidget(box)
        self.mask_box = self._mask_box()
        layout.addWidget(self.mask_box)
        layout.addStretch(1)

        signals.document_changed.connect(self._on_document)
        signals.prune_changed.connect(self._on_info)
        signals.selection_changed.connect(self._on_selection)
        signals.hover_changed.connect(self._on_hover)
        self._on_eps(self.eps_slider.value())
        self._on_document()

    def _layers_box(self) -> QGroupBox:
        box = QGroupBox("Layers")
        lay = QVBoxLayout(box)
        view = self.model.view
        self.layer_boxes: dict[str, QCheckBox] = {}
        for name in LAYERS:
            cb = QCheckBox(LAYER_TITLES[name])
            cb.setChecked(view.layers[name])
            cb.toggled.connect(lambda on, n=name: view.set_layer(n, on))
            lay.addWidget(cb)
            self.layer_boxes[name] = cb
        return box

    def _pruning_box(self) -> QGroupBox:
        box = QGroupBox("Pruning")
        form = QFormLayout(box)
        self.eps_slider = QSlider(Qt.Orientation.Horizontal)
        self.eps_slider.setRange(0, int(EPS_MAX * EPS_STEPS_PER_PX))
        self.eps_slider.setValue(int(round(self.model.view.prune_eps * EPS_STEPS_PER_PX)))
        self.eps_slider.setToolTip("Branches whose removal moves the silhouette by less than this are hidden")
        self.eps_label = QLabel()
        self.eps_slider.valueChanged.connect(self._on_eps)
        form.addRow("Threshold", self.eps_slider)
        form.addRow("", self.eps_label)
        return box

    def _rotation_box(self) -> QGroupBox:
        box = QGroupBox("Rotation")
        form = QFormLayout(box)
        self.side_combo = QComboBox()
        self.side_combo.currentIndexChanged.connect(self._on_side)
        form.addRow("Side", self.side_combo)
        row = QHBoxLayout()
        self.angle = QDoubleSpinBox()
        self.angle.setRange(-360.0, 360.0)
        self.angle.setDecimals(1)
        self.angle.setSuffix(" deg")
        self.angle.setValue(30.0)
        self.apply_button = QPushButton("Apply")
        self.apply_button.clicked.connect(lambda: self.apply_angle_requested.emit(float(self.angle.value())))
        row.addWidget(self.angle)
        row.addWidget(self.apply_button)
        form.addRow("Angle", row)
        self.joint_label = QLabel("no joint selected")
        self.joint_label.setWordWrap(True)
        form.addRow(self.joint_label)
        return box

    def _info_box(self) -> QGroupBox:
        box = QGroupBox("Figure")
        form = QFormLayout(box)
        self.info_labels: dict[str, QLabel] = {}
        for key, title in INFO_TITLES.items():
            label = QLabel("-")
            label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
            form.addRow(title, label)
            self.info_labels[key] = label
        return box

    def _mask_box(self) -> QGroupBox:
        box = QGroupBox("Binarization")
        form = QFormLayout(box)
        row = QHBoxLayout()
        self.auto_threshold = QCheckBox("automatic")
        self.auto_threshold.setChecked(True)
        self.threshold = QDoubleSpinBox()
        self.threshold.setRange(0.0, 1.0)
        self.threshold.setSingleStep(0.02)
        self.threshold.setDecimals(3)
        self.threshold.setValue(0.5)
        self.threshold.setEnabled(False)
        self.auto_threshold.toggled.connect(lambda on: self.threshold.setEnabled(not on))
        row.addWidget(self.auto_threshold)
        row.addWidget(self.threshold)
        form.addRow("Threshold", row)
        self.invert = QCheckBox("figure is light on dark")
        form.addRow("Invert", self.invert)
        self.ignore_alpha = QCheckBox("use the colours, not the alpha channel")
        self.ignore_alpha.setToolTip("Tell the figure by its grey or colour values even when the image has an "
                                     "alpha channel (for example one that is 0 everywhere)")
        form.addRow("Ignore alpha", self.ignore_alpha)
        self.only_picked = QCheckBox("only the one last clicked")
        self.only_picked.setToolTip("Keep only the object under the last click on the canvas (a photo's clutter "
                                    "is left out)")
        form.addRow("Object", self.only_picked)
        self.binarize_button = QPushButton("Rebuild figure")
        self.binarize_button.clicked.connect(self._on_binarize)
        form.addRow(self.binarize_button)
        return box

    def _on_eps(self, value: int) -> None:
        eps = value / EPS_STEPS_PER_PX
        self.eps_label.setText(f"{eps:.1f} px")
        self.model.view.set_prune_eps(eps)

    def _on_binarize(self) -> None:
        threshold = None if self.auto_threshold.isChecked() else float(self.threshold.value())
        self.binarize_requested.emit(threshold, self.invert.isChecked())

    def _on_document(self) -> None:
        doc = self.model.document
        source = getattr(doc, "source", None) if doc is not None else None
        self.mask_box.setEnabled(source is not None and getattr(source, "path", None) is not None)
        if doc is not None and source is not None:
            opts = getattr(doc, "mask_options", None)
            if opts is not None:
                self.auto_threshold.setChecked(opts.threshold is None)
                if opts.threshold is not None:
                    self.threshold.setValue(float(opts.threshold))
                self.invert.setChecked(bool(opts.invert))
                self.ignore_alpha.setChecked(bool(opts.ignore_alpha))
                self.only_picked.setChecked(getattr(opts, "pick", None) is not None)
        self._on_info()
        self._on_selection()

    def _on_info(self) -> None:
        info = self.model.doc.figure_info()
        for key, label in self.info_labels.items():
            if key not in ("radius", "rebuild"):
                label.setText(str(info[key]) if key in info else "-")  # no document: an empty panel
        ms = self.model.doc.rebuild_ms if self.model.document is not None else None
        self.info_labels["rebuild"].setText("-" if ms is None else f"{ms:.0f} ms")
        self._on_hover()

    def _on_selection(self) -> None:
        sel = self.model.selection
        self.side_combo.blockSignals(True)
        self.side_combo.clear()
        if sel is None:
            self.joint_label.setText("no joint selected: click near the skeleton")
            self.apply_button.setEnabled(False)
        else:
            doc = self.model.document
            for i, side in enumerate(sel.sides):
                nx, ny = doc.skeleton.nodes[side.towards]
                self.side_combo.addItem(f"{i + 1}: towards ({nx:.0f}, {ny:.0f})")
            self.side_combo.setCurrentIndex(sel.side_index)
            p = sel.point
            kind = f"vertex {p.node}" if p.node is not None else f"inside edge {p.edge}"
            self.joint_label.setText(f"joint at ({p.x:.1f}, {p.y:.1f}), {kind}, radius {p.r:.1f}")
            self.apply_button.setEnabled(True)
        self.side_combo.setEnabled(sel is not None)
        self.side_combo.blockSignals(False)

    def _on_side(self, index: int) -> None:
        self.model.picking.set_side(index)

    def _on_hover(self) -> None:
        hov = self.model.hover
        r = None if hov is None else hov.radius
        self.info_labels["radius"].setText("-" if r is None else f"{r:.2f} px")
