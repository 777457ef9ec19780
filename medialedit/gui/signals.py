"""The Qt adapter of the view model: its plain change events as Qt signals, for the widgets to connect to."""

from __future__ import annotations

from PySide6.QtCore import QObject, Signal

from medialedit.gui.events import EVENT_NAMES
from medialedit.gui.model import ViewerModel


class ModelSignals(QObject):
    """One Qt signal per event of ``model.events`` (same names), emitted when the event is."""

    selection_changed = Signal()
    hover_changed = Signal()
    preview_changed = Signal()
    prune_changed = Signal()
    document_changed = Signal()
    image_changed = Signal()
    layers_changed = Signal()
    draw_changed = Signal()
    mode_changed = Signal()

    def __init__(self, model: ViewerModel, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.model = model
        for name in EVENT_NAMES:
            getattr(model.events, name).connect(getattr(self, name).emit)


__all__ = ["ModelSignals"]
