"""The editor's pictures: :class:`Picture` (a document's picture as the unedited pixels plus the changed
window) and the pictures of recently shown documents, so that undo and redo show a document and its picture
together.

Plain Python (no Qt). A picture never holds a full-size copy: its :attr:`Picture.base` is the document's own
unedited 8-bit pixels (shared by every document of one image), and only the window where the core's render
differs from them (:func:`medialedit.core.output.render.render_patch`) is its own. So the canvas uploads only
that window after a bend, and a cache of many pictures costs only their windows.

Documents are never changed once shown, so a picture stays right for its document; the cache holds them
weakly (a document nobody keeps is dropped with its picture) and within a byte budget of windows, the least
recently used going first.
"""

from __future__ import annotations

import weakref
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from medialedit.core.edit import EditDocument
from medialedit.core.output.render import render_patch

#: Bytes of pictures' own windows kept (a whole 13-megapixel RGBA window would be 52 MB).
BUDGET_BYTES = 400 * 1024 * 1024

Box = tuple[int, int, int, int]


@dataclass(frozen=True, eq=False)
class Picture:
    """A document's picture as the editor shows it: the core's render, kept as the unedited pixels and the
    changed window.

    Parameters
    ----------
    base : ndarray
        The picture before any rotation, 8-bit, not copied: (H, W) grey, (H, W, 3) RGB or (H, W, 4) RGBA
        (straight alpha).
    box : (int, int, int, int) or None
        The changed window (x0, y0, x1, y1), ends exclusive; None: the picture is ``base``.
    patch : ndarray (h, w, 4) uint8 or None
        The window's RGBA pixels (straight alpha).
    """

    base: np.ndarray
    box: Box | None = None
    patch: np.ndarray | None = None

    @property
    def shape(self) -> tuple[int, int, int]:
        """(H, W, 4), the shape of the RGBA picture."""
        return (int(self.base.shape[0]), int(self.base.shape[1]), 4)

    @property
    def nbytes(self) -> int:
        """Bytes of its own (the window; the base is the document's)."""
        return 0 if self.patch is None else int(self.patch.nbytes)

    def pixel(self, row: int, col: int) -> tuple[int, int, int, int]:
        """The RGBA value at (row, col)."""
        if self.box is not None and self.patch is not None:
            x0, y0, x1, y1 = self.box
            if x0 <= col < x1 and y0 <= row < y1:
                return tuple(int(v) for v in self.patch[row - y0, col - x0])  # type: ignore[return-value]
        return tuple(int(v) for v in rgba_of(self.base[row : row + 1, col : col + 1])[0, 0])  # type: ignore

    def rgba(self) -> np.ndarray:
        """The whole picture as a new (H, W, 4) uint8 array (for tests and checks; the editor never needs it)."""
        out = rgba_of(self.base)
        if self.box is not None and self.patch is not None:
            x0, y0, x1, y1 = self.box
            out[y0:y1, x0:x1] = self.patch
        return out


def rgba_of(pixels: np.ndarray) -> np.ndarray:
    """8-bit grey (H, W), RGB (H, W, 3) or RGBA (H, W, 4) pixels as a new (H, W, 4) uint8 RGBA array."""
    out = np.empty((pixels.shape[0], pixels.shape[1], 4), np.uint8)
    if pixels.ndim == 2:
        out[..., :3] = pixels[..., None]
        out[..., 3] = 255
    elif pixels.shape[2] == 3:
        out[..., :3] = pixels
        out[..., 3] = 255
    else:
        out[:] = pixels
    return out


_DRAWN: dict[int, tuple[object, np.ndarray]] = {}  # id(initial figure) -> (that figure, its canvas)


def base_pixels(document: EditDocument) -> np.ndarray:
    """The 8-bit pixels of ``document``'s picture before any rotation, not copied where the core keeps them:
    the source's decoded pixels (its RGBA when the alpha is meaningful), or for a drawing its canvas with no
    rotation (black on white), made once for all the documents of that drawing."""
    source = document.source
    if source is not None:
        return source.rgba if source.has_alpha else source.pixels
    figure = document.initial_figure
    entry = _DRAWN.get(id(figure))
    if entry is None or entry[0] is not figure:  # the entry keeps its figure alive: its id is not reused
        from medialedit.core.output import render

        plain = document.snapshot()
        while plain.operations:
            plain.undo()
        if len(_DRAWN) >= 4:
            _DRAWN.clear()
        entry = (figure, np.ascontiguousarray(render(plain)[..., 0]))
        _DRAWN[id(figure)] = entry
    return entry[1]


def make_picture(document: EditDocument) -> Picture:
    """The picture of ``document``: its unedited pixels and the core's changed window (only that is rendered).

    Parameters
    ----------
    document : EditDocument
        The document (only read).

    Returns
    -------
    Picture
        Equal, pixel for pixel, to the core's :func:`~medialedit.core.output.render` of ``document``.
    """
    base = base_pixels(document)
    patch = render_patch(document)
    if patch is None:
        return Picture(base)
    return Picture(base, patch.box.as_tuple(), np.ascontiguousarray(patch.rgba()))


class Pictures:
    """Rendered pictures by document, least recently used dropped first beyond ``budget`` bytes."""

    def __init__(self, budget: int = BUDGET_BYTES) -> None:
        self.budget = int(budget)
        self._items: OrderedDict[int, tuple[weakref.ref[EditDocument], Picture]] = OrderedDict()

    def get(self, document: EditDocument | None) -> Picture | None:
        """The picture of ``document``, or None when none is kept."""
        if document is None:
            return None
        entry = self._items.get(id(document))
        if entry is None or entry[0]() is not document:
            return None
        self._items.move_to_end(id(document))
        return entry[1]

    def put(self, document: EditDocument, rgba: Picture | None) -> None:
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


__all__ = ["BUDGET_BYTES", "Picture", "Pictures", "base_pixels", "make_picture", "rgba_of"]
