"""The canvas's picture: one pixmap of the image's size, of which only the changed window is uploaded again
after an edit.

A :class:`~medialedit.gui.pictures.Picture` is the document's unedited pixels (``base``) plus the window where
the core's render differs from them. When the next picture shown has the same base (a bend, an undo, a redo,
a drag's release), the layer paints into its pixmap only the window that changes: the old window put back from
the base, then the new window. A picture of another image is uploaded whole, once, straight from the base's
pixels (a QImage over the kept array, grey as ``Format_Grayscale8``: no full-size copy in Python).

Scene coordinates are image coordinates (pixel centres at integers), so the pixmap is drawn at (-0.5, -0.5).
"""

from __future__ import annotations

from PySide6.QtCore import QPoint, QRect, QRectF
from PySide6.QtGui import QColor, QPainter, QPixmap
from PySide6.QtWidgets import QGraphicsItem

from medialedit.gui import drawing
from medialedit.gui.pictures import Box, Picture


def box_pixels(box: Box | None) -> int:
    """The number of pixels of a window (x0, y0, x1, y1); 0 for None."""
    if box is None:
        return 0
    x0, y0, x1, y1 = box
    return max(0, x1 - x0) * max(0, y1 - y0)


class ImageLayer(QGraphicsItem):
    """The picture shown (:meth:`show`); :attr:`uploaded` counts the pixels the last :meth:`show` converted and
    painted into the pixmap, :attr:`full_uploads` the whole-image uploads so far."""

    def __init__(self) -> None:
        super().__init__()
        self._pixmap: QPixmap | None = None
        self.background = QColor(255, 255, 255)
        self.uploaded = 0
        self.full_uploads = 0
        self._shown: Picture | None = None
        self._base = None  # the QImage over the shown base's pixels (it keeps the array alive)
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemUsesExtendedStyleOption, True)

    def pixmap(self) -> QPixmap:
        """The pixmap shown (an empty one when there is none), as a QGraphicsPixmapItem would give it."""
        return self._pixmap if self._pixmap is not None else QPixmap()

    @property
    def picture(self) -> Picture | None:
        """The picture the pixmap holds."""
        return self._shown

    def boundingRect(self) -> QRectF:  # noqa: D102
        if self._pixmap is None:
            return QRectF()
        return QRectF(-0.5, -0.5, self._pixmap.width(), self._pixmap.height())

    def paint(self, painter: QPainter, option, widget=None) -> None:  # noqa: D102
        if self._pixmap is None:
            return
        # only the exposed part of the pixmap is drawn (the raster engine samples just the pixels it needs)
        exposed = option.exposedRect.intersected(self.boundingRect())
        if exposed.isEmpty():
            return
        painter.drawPixmap(exposed, self._pixmap, exposed.translated(0.5, 0.5))

    def show(self, picture: Picture | None) -> None:
        """Show ``picture`` (None: nothing), uploading only what differs from the picture shown when both have
        the same base."""
        if picture is None:
            self.prepareGeometryChange()
            self._pixmap, self._shown, self._base, self.uploaded = None, None, None, 0
            self.update()
            return
        old = self._shown
        same = old is not None and self._pixmap is not None and old.base is picture.base
        if not same:
            self.prepareGeometryChange()
            self._base = drawing.qimage(picture.base)
            self._pixmap = drawing.upload(self._base)
            self.background = drawing.background_colour(picture.base)
            self.full_uploads += 1
            self.uploaded = self._pixmap.width() * self._pixmap.height()
            restore = None
        else:
            restore = old.box
            self.uploaded = 0
        self._paint_windows(restore, picture)
        self._shown = picture
        self.update()

    def _paint_windows(self, restore: Box | None, picture: Picture) -> None:
        """Put the base back over ``restore`` (the old changed window), then paint ``picture``'s window."""
        if restore is None and picture.box is None:
            return
        painter = QPainter(self._pixmap)
        painter.setCompositionMode(QPainter.CompositionMode.CompositionMode_Source)
        try:
            if restore is not None:
                x0, y0, x1, y1 = restore
                rect = QRect(x0, y0, x1 - x0, y1 - y0)
                painter.drawImage(rect, self._base, rect)
                self.uploaded += box_pixels(restore)
            if picture.box is not None and picture.patch is not None:
                patch = drawing.qimage(picture.patch)
                painter.drawImage(QPoint(picture.box[0], picture.box[1]), patch)
                self.uploaded += box_pixels(picture.box)
        finally:
            painter.end()

    def clear(self) -> None:
        """Show nothing."""
        self.show(None)


__all__ = ["ImageLayer", "box_pixels"]
