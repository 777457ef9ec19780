"""The pictures of recently shown documents, so that undo and redo show a document and its picture together.

Plain Python (no Qt). Documents are never changed once shown, so a picture stays right for its document; the
cache holds them weakly (a document nobody keeps is dropped with its picture) and within a byte budget, the
least recently used going first.
"""

from __future__ import annotations

import weakref
from collections import OrderedDict

import numpy as np

from medialedit.core.edit import EditDocument

#: Bytes of pictures kept (a 13-megapixel RGBA picture is 52 MB).
BUDGET_BYTES = 400 * 1024 * 1024


class Pictures:
    """Rendered pictures by document, least recently used dropped first beyond ``budget`` bytes."""

    def __init__(self, budget: int = BUDGET_BYTES) -> None:
        self.budget = int(budget)
        self._items: OrderedDict[int, tuple[weakref.ref[EditDocument], np.ndarray]] = OrderedDict()

    def get(self, document: EditDocument | None) -> np.ndarray | None:
        """The picture of ``document``, or None when none is kept."""
        if document is None:
            return None
        entry = self._items.get(id(document))
        if entry is None or entry[0]() is not document:
            return None
        self._items.move_to_end(id(document))
        return entry[1]

    def put(self, document: EditDocument, rgba: np.ndarray | None) -> None:
        """Keep ``rgba`` as the picture of ``document`` (None: forget it)."""
        key = id(document)
        self._items.pop(key, None)
        if rgba is None:
            return
        self._items[key] = (weakref.ref(document, lambda _ref, key=key: self._drop(key, _ref)), rgba)
        while self.nbytes > self.budget and len(self._items) > 1:
            self._items.popitem(last=False)

    def _drop(self, key: int, ref: weakref.ref) -> None:
        entry = self._items.get(key)
        if entry is not None and entry[0] is ref:
            del self._items[key]

    def clear(self) -> None:
        """Keep no picture."""
        self._items.clear()

    @property
    def nbytes(self) -> int:
        """Bytes of the pictures kept."""
        return int(sum(rgba.nbytes for _ref, rgba in self._items.values()))

    def __len__(self) -> int:
        return len(self._items)


__all__ = ["BUDGET_BYTES", "Pictures"]
