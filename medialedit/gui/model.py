"""The view model of the editor: everything the window shows and the user is doing, without any widget.

Plain Python: it imports no Qt, so it is tested without a window (and without PySide6 imported at all). It is
made of small parts, each with its own state and methods:

- :attr:`ViewerModel.doc` (:class:`~medialedit.gui.state.DocumentState`): the document shown and its picture;
- :attr:`ViewerModel.view` (:class:`~medialedit.gui.state.ViewOptions`): layers, pruning threshold, shown edges;
- :attr:`ViewerModel.picking` (:class:`~medialedit.gui.picking.Picking`): the selected joint and the hover;
- :attr:`ViewerModel.drag` (:class:`~medialedit.gui.dragging.Dragging`): the live preview of a drag;
- :attr:`ViewerModel.draft` (:class:`~medialedit.gui.draft.Draft`): the polygon being drawn;
- :attr:`ViewerModel.chain` (:class:`~medialedit.gui.chaining.Chaining`): a bend or reach in progress.

Each part announces its changes through :attr:`ViewerModel.events` (:class:`~medialedit.gui.events.ModelEvents`);
:class:`~medialedit.gui.signals.ModelSignals` turns them into Qt signals for the views. Every geometric
question is asked of :mod:`medialedit.core`.
"""

from __future__ import annotations

from medialedit.core.deform import Selection
from medialedit.core.edit import EditDocument
from medialedit.gui.chaining import Chaining
from medialedit.gui.draft import Draft
from medialedit.gui.dragging import Dragging, Preview
from medialedit.gui.events import ModelEvents
from medialedit.gui.picking import Hover, Picking
from medialedit.gui.state import DocumentState, Mode, ViewOptions


class ViewerModel:
    """The editor's state, as parts (see the module's description) sharing one set of events."""

    def __init__(self) -> None:
        self.events = ModelEvents()
        self.mode: Mode = Mode.ROTATE
        self.doc = DocumentState(self)
        self.view = ViewOptions(self)
        self.picking = Picking(self)
        self.drag = Dragging(self)
        self.draft = Draft(self)
        self.chain = Chaining(self)

    # the state most views read, for short
    @property
    def document(self) -> EditDocument | None:
        """The document shown (None: the blank sheet)."""
        return self.doc.document

    @property
    def selection(self) -> Selection | None:
        """The selected joint."""
        return self.picking.selection

    @property
    def hover(self) -> Hover | None:
        """What lies under the cursor."""
        return self.picking.hover

    @property
    def preview(self) -> Preview | None:
        """The drag in progress."""
        return self.drag.preview

    def set_mode(self, mode: Mode) -> None:
        """Switch between rotating, reaching and drawing; drops a half-drawn polygon and any drag."""
        if mode is self.mode:
            return
        self.drag.cancel()
        self.chain.cancel()
        self.draft.discard()
        self.mode = mode
        self.picking.clear_hover()
        self.events.mode_changed.emit()


__all__ = ["ViewerModel"]
