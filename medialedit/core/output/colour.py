"""Colour rendering: the moved pixels sampled from the source and composited over what lies under them.

Every moved pixel is mapped back to the source (:func:`medialedit.core.output.mapping.map_moved`) and sampled
there once, bilinearly, so no blur builds up with the number of edits. Where the four source pixels around the
sample are opaque object (matte 1), the sample is the pixel; elsewhere the object's colour and matte
(:func:`medialedit.core.raster.matte.estimate_matte`) are composited (premultiplied) over what lies under the
pixel: the source where its content stays, else the background left behind (the border colour, or the window
inpainted: :mod:`medialedit.core.output.fill`).

The source is read from a copy of the window in its own 8- or 16-bit values
(:class:`~medialedit.core.output.sampling.PixelWindow`), :data:`CHUNK` moved pixels at a time, so the float
temporaries stay small (the window itself is float only when inpainting); the new values are written into that
copy once everything is sampled, and the changed box is copied out of it.

Coordinates: x = column, y = row, pixel centres at integers.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from shapely.geometry.base import BaseGeometry

from medialedit.core.output.box import GROW, Box, grow, nonzero
from medialedit.core.output.fill import (
    fill_colour,
    pull_push,
    resolve_background,
    unpremultiply,
)
from medialedit.core.output.mapping import Fraction, MovedPixels, map_moved
from medialedit.core.output.motion import Motion
from medialedit.core.output.region import coverage
from medialedit.core.output.sampling import PixelWindow, Reader, Taps, all_four, bilinear, corners, gather
from medialedit.core.raster.matte import estimate_matte
from medialedit.core.raster.pixels import NativePixels

if TYPE_CHECKING:
    from medialedit.core.edit.document import EditDocument

#: Extra pixels read around the changed region's box for sampling (bilinear neighbours, the soft edge).
SAMPLE_MARGIN = GROW + 3

#: The moved pixels are sampled this many at a time: their temporaries (at most 4 lanes of float32, 125 kB) stay
#: in the cache and under the C allocator's threshold for fresh memory (128 kB).
CHUNK = 8000

@dataclass(frozen=True)
class _Fill:
    """What lies under the object where it has left: read at flat indices of the window; ``colour`` (C,) is
    the one value of every pixel of the hole when it is filled by the border colour (else None)."""

    at: Reader
    colour: np.ndarray | None = None


def _background(
    document: EditDocument, native: NativePixels, window: PixelWindow, hole: np.ndarray, background: str
) -> _Fill:
    """The window's pixels with ``hole`` (h, w) filled by the border colour or inpainted from the rest of the
    window."""
    holes = hole.ravel()
    if not holes.any():
        return _Fill(window.at)
    if resolve_background(document, background) == "border" or holes.all():
        # (inpainting with nothing known around in the window: the border colour)
        colour = fill_colour(document, native.array)[None, :]
        return _Fill(lambda i: np.where(np.take(holes, i)[:, None], colour, window.at(i)), colour[0])
    filled = np.clip(pull_push(window.everything(), ~hole), 0.0, window.full).reshape(len(holes), -1)
    return _Fill(lambda i: np.take(filled, i, axis=0))


def colour_patch(
    document: EditDocument, patch: np.ndarray, native: NativePixels, figure: BaseGeometry, box: Box,
    region: np.ndarray, motions: list[Motion], antialias: bool, background: str, fraction: Fraction | None = None,
) -> None:
    """Draw the changed region of a colour source into ``patch``.

    Parameters
    ----------
    document : EditDocument
        The document (its source, mask and caches).
    patch : ndarray (h, w) or (h, w, C)
        The native pixels of ``box``, the source's on entry; the region's pixels are drawn into it.
    native : NativePixels
        The source's native pixels.
    figure : BaseGeometry
        The figure drawn (for the antialiased outline).
    box : Box
        The window.
    region : ndarray (h, w) bool
        The changed region in the window.
    motions : list of Motion
        The rotations that do not cancel out.
    antialias : bool
        Limit the opacity along the new outline by the exact outline's coverage.
    background : str
        'auto', 'border' or 'inpaint'.
    fraction : callable, optional
        The disk's law (default :func:`~medialedit.core.output.mapping.disk_fraction`).
    """
    h, w = box.height, box.width
    size = document.size
    outer = box.grow(SAMPLE_MARGIN, size)
    moved = map_moved(motions, box, region, fraction)
    touched: np.ndarray = np.zeros(h * w, dtype=bool)
    touched[moved.index] = True
    touched = touched.reshape(h, w)
    wide = outer.grow(GROW, size)
    mask = document.mask
    assert mask is not None  # a colour picture has a source, hence a mask (see base.source_kind)
    hole = grow(np.asarray(mask[wide.slices], dtype=bool), GROW)
    hole = hole[outer.y0 - wide.y0 : outer.y1 - wide.y0, outer.x0 - wide.x0 : outer.x1 - wide.x0]
    window = PixelWindow.of(native, outer)
    fill = _background(document, native, window, hole, background)
    # what stays of the object: the last rotation's rest where no rotation moved the pixel
    dy, dx = box.y0 - outer.y0, box.x0 - outer.x0
    keep = grow(moved.rest & ~touched, GROW) & ~touched
    stays = keep | ~hole[dy : dy + h, dx : dx + w]  # the source's own content is what shows there
    rows, cols = nonzero(region & ~touched & ~stays)  # left behind (all in the hole)
    left = (rows + dy) * outer.width + cols + dx
    if fill.colour is not None:
        left_values = _to_native(fill.colour[None, :].copy(), window, window.pixels.dtype)[0]
    else:
        left_values = _to_native(fill.at(left), window, window.pixels.dtype)
    if moved.index.size:  # (sampled from the window before anything is written into it)
        _draw_moved(document, window, fill, box, moved, stays, figure if antialias else None)
    if left.size:
        window.put(left, left_values)
    window.copy_to(patch.reshape(h, w, -1), box)


def _matte(document: EditDocument, outer: Box) -> np.ndarray:
    """The object's matte in the window ``outer`` (the border's median, which it is measured against, cached)."""
    source, mask = document.source, document.mask
    assert source is not None and mask is not None  # a colour picture has both (see base.source_kind)
    use_alpha = bool(source.has_alpha) and not getattr(document.mask_options, "ignore_alpha", False)
    background = None
    if not use_alpha:
        cache = document.render_cache
        if "matte_background" not in cache:
            cache["matte_background"] = np.median(source.border_values(), axis=0)
        background = cache["matte_background"]
    return estimate_matte(source, mask, (outer.y0, outer.y1, outer.x0, outer.x1), background,
                          use_alpha=use_alpha)


def _draw_moved(document, window: PixelWindow, fill: _Fill, box: Box, moved: MovedPixels, stays, figure) -> None:
    """Draw the moved pixels ``moved`` into the window: the sample itself where the four source pixels around
    it are opaque object, else the composite (:func:`_composite`).

    The samples (and the composites) are taken :data:`CHUNK` pixels at a time, so that their temporaries stay
    in the cache, and written after the last is taken."""
    outer = window.box
    matte = _matte(document, outer).ravel()
    rows, cols = moved.rows, moved.cols
    values = np.empty((len(rows), window.pixels.shape[1]), window.pixels.dtype)
    if figure is None:  # samples whose four neighbours are opaque object: the object's own colour, nothing under
        solid = all_four(matte >= 1.0, outer)
        parts = []
        for lo in range(0, len(rows), CHUNK):
            taps = Taps.of(outer, moved.x[lo : lo + CHUNK], moved.y[lo : lo + CHUNK])
            values[lo : lo + CHUNK] = _to_native(taps.lerp(window), window, values.dtype)
            parts.append(np.flatnonzero(~np.take(solid, taps.i00)) + lo)
        soft = np.concatenate(parts)
    else:
        soft = np.arange(len(rows))
    cov = None if figure is None or not soft.size else coverage(figure, document.size[::-1], None, box)
    for lo in range(0, len(soft), CHUNK):
        k = soft[lo : lo + CHUNK]
        r, c = rows[k], cols[k]
        own = (r + (box.y0 - outer.y0)) * outer.width + c + (box.x0 - outer.x0)
        taps = Taps.of(outer, moved.x[k], moved.y[k])
        limit = None if cov is None else cov[r, c].astype(np.float32)
        mixed = _composite(window, fill.at, matte, taps, own, stays[r, c], limit)
        values[k, : window.channels] = _to_native(mixed, window, values.dtype)
    window.put((rows + (box.y0 - outer.y0)) * outer.width + cols + (box.x0 - outer.x0), values)


def _composite(window: PixelWindow, fill: Reader, matte: np.ndarray, taps: Taps, own, stays, limit) -> np.ndarray:
    """The moved object's colour and matte sampled at ``taps``, composited (premultiplied) over what lies under
    the pixels ``own`` (flat indices into the window): the source where it ``stays``, the background fill
    elsewhere. With ``limit`` (float32, the exact new outline's coverage of each pixel), the opacity is at most
    that."""
    under = np.where(stays[:, None], window.at(own), fill(own))
    alpha = taps.sample(lambda i: np.take(matte, i)[:, None])[:, 0]
    layer = taps.sample(window.at) - (1.0 - alpha)[:, None] * taps.sample(fill)  # the object's own share: alpha F
    if limit is not None:
        lower = np.minimum(alpha, limit)
        layer *= np.divide(lower, alpha, out=np.zeros_like(alpha), where=alpha > 1e-6)[:, None]
        alpha = lower
    return layer + (1.0 - alpha)[:, None] * under


def _to_native(values: np.ndarray, window: PixelWindow, dtype) -> np.ndarray:
    """Premultiplied (M, K) float values as native (M, K) integers, rounded and clamped (``values`` may be
    overwritten)."""
    v = unpremultiply(values[:, None, :], window.alpha, window.full)[:, 0, :]
    v += 0.5
    np.clip(v, 0.0, window.full, out=v)
    return v.astype(dtype)


__all__ = ["SAMPLE_MARGIN", "bilinear", "colour_patch", "corners", "gather"]
