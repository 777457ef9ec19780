"""Two parts of the view model: the document shown (with its picture) and the view options (layers, pruning).

Plain Python (no Qt). A document, once shown, is never changed: edits are made on a
:meth:`~medialedit.core.edit.document.EditDocument.snapshot` off the UI thread and the result is shown in its
place (see :mod:`medialedit.gui.edits`), so a picture being rendered from the shown document never sees it
change.
"""

from __future__ import annotations

from enum import Enum
from typing import TYPE_CHECKING

import numpy as np

from medialedit.core.edit import EditDocument
from medialedit.core.errors import DeformationError
from medialedit.core.medial import prune
from medialedit.core.shape import figure_rings

if TYPE_CHECKING:
    from medialedit.gui.model import ViewerModel
    from medialedit.gui.pictures import Picture

LAYERS: tuple[str, ...] = ("image", "outline", "pruned", "full", "circles")
LAYER_TITLES: dict[str, str] = {
    "image": "Image",
    "outline": "Figure outline",
    "pruned": "Pruned skeleton",
    "full": "Full skeleton (pruned branches marked)",
    "circles": "Inscribed circles",
}
DEFAULT_EPS = 1.5
#: The blank sheet's size before anything is opened (New Drawing sizes it to the view).
BLANK_SIZE = (640, 480)


class Mode(Enum):
    """What a click on the canvas does."""

    ROTATE = "rotate"
    DRAW = "draw"
    REACH = "reach"


class DocumentState:
    """The document shown, its rendered picture, the time of the last rebuild, and whether a job is busy."""

    def __init__(self, model: ViewerModel) -> None:
        self._model = model
        self.document: EditDocument | None = None
        self.image: Picture | None = None  # the core's render (the unedited pixels and the changed window)
        self.image_document: EditDocument | None = None  # the document ``image`` was rendered from
        self.rebuild_ms: float | None = None
        self.busy = False
        #: The blank sheet's (width, height) while there is no document: a drawn figure's canvas.
        self.blank_size: tuple[int, int] = BLANK_SIZE

    def show(
        self, document: EditDocument | None, *, rebuild_ms: float | None = None, image: Picture | None = None
    ) -> None:
        """Show ``document`` (a new one, or the same again after a failure); clears selection, hover and drag.

        Parameters
        ----------
        document : EditDocument or None
            What to show (None: the blank sheet).
        rebuild_ms : float, optional
            How long building it took (shown in the panel).
        image : Picture, optional
            Its picture, when already rendered; otherwise the old picture stays until :meth:`set_image`.
        """
        m = self._model
        self.document = document
        new_image = image is not None or document is None
        if new_image:  # before the document is announced: whoever renders missing pictures sees it has one
            self.image, self.image_document = image, document
        if rebuild_ms is not None:
            self.rebuild_ms = rebuild_ms
        m.picking.forget()
        m.drag.forget()
        m.chain.forget()
        m.view.update_prune()
        m.events.document_changed.emit()
        if new_image:
            m.events.image_changed.emit()

    def set_image(self, rgba: Picture | None, document: EditDocument | None) -> None:
        """The picture of ``document``; ignored unless that is the document shown (a late render).

        Parameters
        ----------
        rgba : Picture or None
            The core's render.
        document : EditDocument or None
            The document it was rendered from.
        """
        if document is not self.document:
            return
        self.image = rgba
        self.image_document = document
        self._model.events.image_changed.emit()

    @property
    def image_is_stale(self) -> bool:
        """A document is shown whose picture has not been rendered yet."""
        return self.document is not None and self.image_document is not self.document

    def require(self) -> EditDocument:
        """The document shown; raises :class:`DeformationError` when there is none."""
        if self.document is None:
            raise DeformationError("no document: open an image or draw a polygon first")
        return self.document

    def figure_info(self) -> dict[str, object]:
        """Counts about the figure: components, holes, outline vertices, skeleton vertices and edges, and the
        edges that pruning shows (empty without a document)."""
        if self.document is None:
            return {}
        figure = self.document.figure
        polygons = list(getattr(figure, "geoms", [figure]))
        skeleton = self.document.skeleton
        return {
            "components": len(polygons),
            "holes": sum(len(p.interiors) for p in polygons),
            "outline vertices": int(sum(len(ring) for ring in figure_rings(figure))),
            "vertices": int(len(skeleton.nodes)),
            "edges": int(len(skeleton.edge_nodes)),
            "shown edges": int(self._model.view.shown_edges.sum()),
        }

    def draw_size(self) -> tuple[int, int]:
        """The canvas size to give a drawn figure: the current document's, or the blank sheet's."""
        if self.document is None:
            return self.blank_size
        w, h = self.document.size
        return int(w), int(h)


class ViewOptions:
    """Which layers show, the pruning threshold and the skeleton edges it keeps."""

    def __init__(self, model: ViewerModel) -> None:
        self._model = model
        self.layers: dict[str, bool] = {name: name in ("image", "outline", "pruned") for name in LAYERS}
        self.prune_eps: float = DEFAULT_EPS
        self.shown_edges: np.ndarray = np.zeros(0, dtype=bool)

    def set_layer(self, name: str, visible: bool) -> None:
        """Show or hide one of :data:`LAYERS`; raises KeyError for another name."""
        if name not in self.layers:
            raise KeyError(name)
        if self.layers[name] != visible:
            self.layers[name] = visible
            if name == "full":  # picking uses hidden branches only while the full skeleton shows
                self._model.picking.reshown()
            self._model.events.layers_changed.emit()

    def set_prune_eps(self, eps: float) -> None:
        """Change the pruning threshold (pixels); the shown skeleton follows at once."""
        eps = max(0.0, float(eps))
        if eps != self.prune_eps:
            self.prune_eps = eps
            self.update_prune()

    def update_prune(self) -> None:
        """Prune the shown document's skeleton again (a new document, a new threshold)."""
        document = self._model.doc.document
        if document is None:
            self.shown_edges = np.zeros(0, dtype=bool)
        else:
            self.shown_edges = np.asarray(prune(document.skeleton, self.prune_eps), dtype=bool)
        self._model.picking.reshown()  # which side a press turns depends on the sides shown
        self._model.events.prune_changed.emit()

    def shown(self) -> np.ndarray | None:
        """The edges picking may use: the pruned ones, or None (all edges) while the full skeleton is shown or
        when they do not fit the skeleton."""
        document = self._model.doc.document
        if document is None or self.layers["full"] or len(self.shown_edges) != len(document.skeleton.edge_nodes):
            return None
        return self.shown_edges


__all__ = ["BLANK_SIZE", "DEFAULT_EPS", "LAYERS", "LAYER_TITLES", "DocumentState", "Mode", "ViewOptions"]
