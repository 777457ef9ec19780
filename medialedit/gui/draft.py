"""The drawing part of the view model: the polygon being drawn in draw mode. Plain Python (no Qt).

Vertices are image coordinates (x = column, y = row, pixel centres at integers); the core repairs or refuses the
closed polygon (:meth:`~medialedit.core.edit.document.EditDocument.from_polygon`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from medialedit.gui.model import ViewerModel


class Draft:
    """The vertices clicked so far and the cursor (for the rubber band to the next vertex)."""

    def __init__(self, model: ViewerModel) -> None:
        self._model = model
        self.points: list[tuple[float, float]] = []
        self.cursor: tuple[float, float] | None = None

    def add(self, x: float, y: float) -> None:
        """Add a vertex at (x, y)."""
        self.points.append((float(x), float(y)))
        self._changed()

    def pop(self) -> None:
        """Remove the last vertex."""
        if self.points:
            self.points.pop()
            self._changed()

    def move(self, x: float, y: float) -> None:
        """The cursor is at (x, y)."""
        self.cursor = (float(x), float(y))
        self._changed()

    def discard(self) -> None:
        """Forget the polygon being drawn."""
        if self.points or self.cursor is not None:
            self.points = []
            self.cursor = None
            self._changed()

    def take(self) -> np.ndarray:
        """Close the polygon: its vertices (N, 2); the drawing starts afresh."""
        points = np.array(self.points, dtype=float).reshape(-1, 2)
        self.points = []
        self.cursor = None
        self._changed()
        return points

    def _changed(self) -> None:
        self._model.events.draw_changed.emit()


__all__ = ["Draft"]
