"""The picture before any rotation, in the source's own terms, and what kind of picture it is.

A document read from an image starts from the image's native pixels (:func:`medialedit.core.raster.pixels.
native_pixels`); a drawn one from its figure in black on a white canvas. *Binary* pictures hold exactly two
values (a silhouette): rendering draws them in their own polarity. Everything else is a *colour* picture whose
pixels move with the shape. Both are cached in ``document.render_cache``.
"""

from __future__ import annotations

import numpy as np

from medialedit.core.output.region import coverage, figure_raster
from medialedit.core.raster.pixels import NativePixels, native_pixels


def base_pixels(document, antialias: bool = False) -> NativePixels:
    """The picture before any rotation, in the source's terms (a drawn figure: black on a white canvas).

    Parameters
    ----------
    document : EditDocument
        The document; the result is cached in its render cache.
    antialias : bool, default False
        For a drawn figure, grey the outline by the figure's coverage of each pixel.

    Returns
    -------
    NativePixels
        The source's native pixels, or the drawn figure as "L" pixels.
    """
    key = f"native:{bool(antialias) and document.source is None}"
    cache = document.render_cache
    if key not in cache:
        if document.source is not None:
            cache[key] = native_pixels(document.source)
        else:
            w, h = document.size
            figure = document.initial_figure
            inside = figure_raster(figure, (h, w))
            value = coverage(figure, (h, w), inside) if antialias else inside
            grey = np.clip(255.0 * (1.0 - value) + 0.5, 0, 255).astype(np.uint8)
            cache[key] = NativePixels(grey, "L")
    return cache[key]


def source_kind(document, native: NativePixels) -> tuple[str, np.ndarray | None, np.ndarray | None]:
    """('binary', figure value, background value) for a two-valued or drawn source, else ('colour', None, None).

    The answer is cached on the document.

    Parameters
    ----------
    document : EditDocument
        The document (its source, mask and render cache).
    native : NativePixels
        The picture before any rotation (:func:`base_pixels`).

    Returns
    -------
    kind : str
        'binary' or 'colour'.
    figure_value : ndarray or None
        The figure's value (one per channel) of a binary picture.
    background_value : ndarray or None
        The background's value of a binary picture.
    """
    cache = document.render_cache
    if "kind" not in cache:
        cache["kind"] = _find_kind(document, native)
    return cache["kind"]


def _find_kind(document, native: NativePixels):
    a = native.array
    if document.source is None:
        return "binary", np.array([0], np.uint8), np.array([255], np.uint8)
    flat = a.reshape(a.shape[0], a.shape[1], -1)
    mask = document.mask
    if mask is None:
        return "binary", np.zeros(flat.shape[2], a.dtype), np.full(flat.shape[2], 255, a.dtype)
    if a.ndim == 2 and a.dtype == np.uint8 and a.flags.c_contiguous and mask.flags.c_contiguous:
        return _grey_kind(a, np.asarray(mask, dtype=bool))
    v0 = flat[0, 0].copy()
    is0 = _equal(flat, v0)
    if is0.all() or not mask.any() or mask.all():
        return "colour", None, None
    first_other = np.unravel_index(int(np.argmin(is0)), is0.shape)
    v1 = flat[first_other].copy()
    is1 = _equal(flat, v1)
    if not np.all(is0 | is1):
        return "colour", None, None
    # the figure's value is the one most of the mask holds
    on0 = int(np.count_nonzero(is0 & mask))
    fg, bg = (v0, v1) if on0 * 2 >= int(np.count_nonzero(mask)) else (v1, v0)
    return "binary", fg, bg


def _grey_kind(a: np.ndarray, mask: np.ndarray):
    """:func:`_find_kind` of (H, W) uint8 pixels, by Pillow's histograms (of the image, and under the mask)."""
    from PIL import Image

    image = Image.frombuffer("L", a.shape[::-1], a, "raw", "L", 0, 1)
    counts = np.asarray(image.histogram())
    levels = np.flatnonzero(counts)
    if len(levels) != 2:
        return "colour", None, None
    under = np.asarray(image.histogram(mask=Image.frombuffer("L", mask.shape[::-1], mask.view(np.uint8), "raw",
                                                             "L", 0, 1)))
    total = int(under.sum())
    if total == 0 or total == a.size:
        return "colour", None, None
    v0 = int(a[0, 0])
    v1 = int(levels[0] if levels[1] == v0 else levels[1])
    # the figure's value is the one most of the mask holds
    fg, bg = (v0, v1) if int(under[v0]) * 2 >= total else (v1, v0)
    return "binary", np.array([fg], np.uint8), np.array([bg], np.uint8)


def _equal(flat: np.ndarray, value: np.ndarray) -> np.ndarray:
    """(H, W) bool: the pixels of (H, W, C) ``flat`` equal to ``value`` (C,) in every channel."""
    out = flat[..., 0] == value[0]
    for c in range(1, flat.shape[2]):
        out &= flat[..., c] == value[c]
    return out


__all__ = ["base_pixels", "source_kind"]
