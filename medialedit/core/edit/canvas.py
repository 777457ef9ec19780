"""The canvas of a drawn polygon: its size, chosen around the figure when none is given, and the images' pixel
limit, checked before anything is allocated."""

from __future__ import annotations

import math
from typing import Any

from medialedit.core.errors import DeformationError, shorten

#: Smallest canvas (px) given to a drawn polygon without an image, and its margin around the polygon.
MIN_CANVAS = 256
CANVAS_MARGIN = 32


def check_canvas(w: int, h: int, max_pixels: int | None) -> None:
    """Refuse a canvas above the pixel limit, before anything is allocated.

    Parameters
    ----------
    w, h : int
        The canvas size in pixels.
    max_pixels : int or None
        The limit on w x h; None: the images' limit, :data:`~medialedit.core.raster.image.MAX_PIXELS`.

    Raises
    ------
    DeformationError
        When w x h is above the limit (huge sizes are not echoed in full).
    """
    from medialedit.core.raster.image import MAX_PIXELS

    limit = MAX_PIXELS if max_pixels is None else int(max_pixels)
    if w * h > limit:
        raise DeformationError(
            f"a canvas of {shorten(w)} x {shorten(h)} pixels is above the limit of {limit:,} pixels"
        )


def drawn_canvas(figure: Any, size: tuple[int, int] | None, max_pixels: int | None) -> tuple[int, int]:
    """The canvas of a drawn polygon: the size given, or one around the figure; checked.

    Parameters
    ----------
    figure : Figure
        The drawn figure.
    size : (int, int) or None
        The canvas (width, height); None: the figure's extent plus :data:`CANVAS_MARGIN`, at least
        :data:`MIN_CANVAS` px a side.
    max_pixels : int or None
        The limit on width x height (see :func:`check_canvas`).

    Returns
    -------
    (int, int)
        The canvas (width, height).

    Raises
    ------
    DeformationError
        For a size that is not positive, or above the pixel limit.
    """
    if size is None:
        _, _, maxx, maxy = figure.bounds
        size = (
            max(MIN_CANVAS, math.ceil(max(maxx, 0.0)) + CANVAS_MARGIN),
            max(MIN_CANVAS, math.ceil(max(maxy, 0.0)) + CANVAS_MARGIN),
        )
    w, h = (int(v) for v in size)
    if w < 1 or h < 1:
        raise DeformationError(f"the canvas size must be positive, got {shorten(w)} x {shorten(h)}")
    check_canvas(w, h, max_pixels)
    return w, h
