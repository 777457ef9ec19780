"""Colour rendering: the moved pixels sampled from the source and composited over what lies under them.

Every moved pixel is mapped back to the source (:func:`medialedit.core.output.mapping.map_region`) and sampled
there once, bilinearly, so no blur builds up with the number of edits. Where the four source pixels around the
sample are opaque object (matte 1), the sample is the pixel; elsewhere the object's colour and matte
(:func:`medialedit.core.raster.matte.estimate_matte`) are composited (premultiplied) over what lies under the
pixel: the source where its content stays, else the background left behind (the border colour, or the window
inpainted: :mod:`medialedit.core.output.fill`). The source is read at the pixels needed, as its own 8- or 16-bit
values: the only float arrays are as long as the moved pixels (and the window, when inpainting).

Coordinates: x = column, y = row, pixel centres at integers.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from shapely.geometry.base import BaseGeometry

from medialedit.core.output.box import GROW, Box, grow, nonzero
from medialedit.core.output.fill import (
    fill_colour,
    native_alpha,
    premultiply,
    pull_push,
    resolve_background,
    unpremultiply,
)
from medialedit.core.output.mapping import Fraction, map_region
from medialedit.core.output.motion import Motion
from medialedit.core.output.region import coverage
from medialedit.core.raster.matte import estimate_matte
from medialedit.core.raster.pixels import NativePixels

if TYPE_CHECKING:
    from medialedit.core.edit.document import EditDocument

#: Extra pixels read around the changed region's box for sampling (bilinear neighbours, the soft edge).
SAMPLE_MARGIN = GROW + 3

#: Values of pixels at flat indices of a window: (M, C) float32, premultiplied.
Reader = Callable[[np.ndarray], np.ndarray]


Corners = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def corners(shape: tuple[int, int], pts: np.ndarray) -> Corners:
    """The bilinear neighbours and weights of points in an (h, w) window, clamped at its border.

    Parameters
    ----------
    shape : (int, int)
        The window's (h, w).
    pts : ndarray (M, 2)
        The points (x, y) in the window's pixels.

    Returns
    -------
    tuple of ndarray
        (y0, x0, y1, x1, fx (M, 1), fy (M, 1)).
    """
    h, w = shape
    x = np.clip(pts[:, 0], 0.0, w - 1.0)
    y = np.clip(pts[:, 1], 0.0, h - 1.0)
    x0 = np.minimum(np.floor(x).astype(np.intp), max(w - 2, 0))
    y0 = np.minimum(np.floor(y).astype(np.intp), max(h - 2, 0))
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = (x - x0).astype(np.float32)[:, None], (y - y0).astype(np.float32)[:, None]
    return y0, x0, y1, x1, fx, fy


def gather(image: np.ndarray, c: Corners, k: np.ndarray | None = None) -> np.ndarray:
    """Bilinear samples of an image at the points of ``c``.

    Parameters
    ----------
    image : ndarray (h, w, C) float32
        The image.
    c : tuple of ndarray
        The points' neighbours and weights, from :func:`corners`.
    k : ndarray of int, optional
        Sample only the points of these indices.

    Returns
    -------
    ndarray (M, C)
        The samples.
    """
    y0, x0, y1, x1, fx, fy = c if k is None else (v[k] for v in c)
    w = image.shape[1]
    flat = image.reshape(-1, image.shape[2])
    r0, r1 = y0 * w, y1 * w
    a, b = np.take(flat, r0 + x0, axis=0), np.take(flat, r0 + x1, axis=0)
    top = a + (b - a) * fx
    a, b = np.take(flat, r1 + x0, axis=0), np.take(flat, r1 + x1, axis=0)
    bottom = a + (b - a) * fx
    return top + (bottom - top) * fy


def bilinear(image: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Sample an image bilinearly at points, clamped at its border.

    Parameters
    ----------
    image : ndarray (h, w, C) float32
        The image.
    pts : ndarray (M, 2)
        The points (x, y) in the image's pixels.

    Returns
    -------
    ndarray (M, C)
        The samples.
    """
    return gather(image, corners(image.shape[:2], pts))


@dataclass(frozen=True)
class _Window:
    """The source's native pixels in a window, kept as they are and read at flat (row-major) indices."""

    box: Box
    pixels: np.ndarray
    alpha: int | None
    full: float

    @classmethod
    def of(cls, native: NativePixels, box: Box) -> _Window:
        pixels = np.ascontiguousarray(native.array[box.slices]).reshape(box.height * box.width, -1)
        return cls(box, pixels, native_alpha(native.array), native.full_scale)

    def at(self, index: np.ndarray) -> np.ndarray:
        """(M, C) float32 premultiplied values of the pixels ``index``."""
        values = np.take(self.pixels, index, axis=0).astype(np.float32)  # (take: faster than fancy indexing)
        if self.alpha is None:
            return values
        return premultiply(values[:, None, :], self.alpha, self.full)[:, 0, :]

    def everything(self) -> np.ndarray:
        """(h, w, C) float32 premultiplied values of the whole window."""
        values = self.pixels.astype(np.float32).reshape(self.box.height, self.box.width, -1)
        return premultiply(values, self.alpha, self.full)


@dataclass(frozen=True)
class _Taps:
    """The four bilinear neighbours of points (flat indices into a window, clamped at its border) and the
    weights (M, 1) float32, in the arithmetic of :func:`gather`."""

    i00: np.ndarray
    i01: np.ndarray
    i10: np.ndarray
    i11: np.ndarray
    fx: np.ndarray
    fy: np.ndarray

    @classmethod
    def of(cls, box: Box, pts: np.ndarray) -> _Taps:
        y0, x0, y1, x1, fx, fy = corners((box.height, box.width), pts - (box.x0, box.y0))
        w = box.width
        return cls(y0 * w + x0, y0 * w + x1, y1 * w + x0, y1 * w + x1, fx, fy)

    def take(self, k: np.ndarray) -> _Taps:
        return _Taps(self.i00[k], self.i01[k], self.i10[k], self.i11[k], self.fx[k], self.fy[k])

    def sample(self, at: Reader) -> np.ndarray:
        """Bilinear samples (M, C) of the values ``at`` reads."""
        a, b = at(self.i00), at(self.i01)
        top = a + (b - a) * self.fx
        a, b = at(self.i10), at(self.i11)
        bottom = a + (b - a) * self.fx
        return top + (bottom - top) * self.fy


def _background(
    document: EditDocument, native: NativePixels, window: _Window, hole: np.ndarray, background: str
) -> Reader:
    """What lies under the object where it has left: the window's pixels with ``hole`` (h, w) filled by the
    border colour or inpainted from the rest of the window, read at flat indices."""
    holes = hole.ravel()
    if not holes.any():
        return window.at
    if resolve_background(document, background) == "border" or holes.all():
        # (inpainting with nothing known around in the window: the border colour)
        colour = fill_colour(document, native.array)[None, :]
        return lambda i: np.where(np.take(holes, i)[:, None], colour, window.at(i))
    filled = np.clip(pull_push(window.everything(), ~hole), 0.0, window.full).reshape(len(holes), -1)
    return lambda i: np.take(filled, i, axis=0)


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
    index, src, rest = map_region(motions, box, region, fraction)
    touched: np.ndarray = np.zeros(h * w, dtype=bool)
    touched[index] = True
    touched = touched.reshape(h, w)
    wide = outer.grow(GROW, size)
    mask = document.mask
    assert mask is not None  # a colour picture has a source, hence a mask (see base.source_kind)
    hole = grow(np.asarray(mask[wide.slices], dtype=bool), GROW)
    hole = hole[outer.y0 - wide.y0 : outer.y1 - wide.y0, outer.x0 - wide.x0 : outer.x1 - wide.x0]
    window = _Window.of(native, outer)
    fill = _background(document, native, window, hole, background)
    # what stays of the object: the last rotation's rest where no rotation moved the pixel
    dy, dx = box.y0 - outer.y0, box.x0 - outer.x0
    keep = grow(rest & ~touched, GROW) & ~touched
    stays = keep | ~hole[dy : dy + h, dx : dx + w]  # the source's own content is what shows there
    flat = patch.reshape(h, w, -1)
    rows, cols = nonzero(region & ~touched & ~stays)
    if rows.size:
        flat[rows, cols] = _to_native(fill((rows + dy) * outer.width + cols + dx), window, flat.dtype)
    if index.size:
        _draw_moved(document, flat, window, fill, box, (index, src), stays, figure if antialias else None)


def _draw_moved(document, flat, window: _Window, fill: Reader, box: Box, moved, stays, figure) -> None:
    """Draw the moved pixels ``moved`` (flat indices into ``box``, source points): the sample itself where the
    four source pixels around it are opaque object, else the composite (:func:`_composite`)."""
    index, src = moved
    outer = window.box
    use_alpha = bool(document.source.has_alpha) and not getattr(document.mask_options, "ignore_alpha", False)
    matte = estimate_matte(document.source, document.mask, (outer.y0, outer.y1, outer.x0, outer.x1),
                           use_alpha=use_alpha).ravel()
    taps = _Taps.of(outer, src)
    rows, cols = np.divmod(index, box.width)
    out = np.empty((len(index), window.pixels.shape[1]), np.float32)
    soft = np.arange(len(index))
    if figure is None:  # samples whose four neighbours are opaque object: the object's own colour, nothing under
        solid = matte >= 1.0
        opaque = np.take(solid, taps.i00) & np.take(solid, taps.i01) & np.take(solid, taps.i10)
        opaque &= np.take(solid, taps.i11)
        k = np.flatnonzero(opaque)
        out[k] = taps.take(k).sample(window.at)
        soft = np.flatnonzero(~opaque)
    if soft.size:
        r, c = rows[soft], cols[soft]
        own = (r + (box.y0 - outer.y0)) * outer.width + c + (box.x0 - outer.x0)
        exact = None if figure is None else (figure, document.size, box, r, c)
        out[soft] = _composite(window, fill, matte, taps.take(soft), own, stays[r, c], exact)
    flat[rows, cols] = _to_native(out, window, flat.dtype)


def _composite(window: _Window, fill: Reader, matte: np.ndarray, taps: _Taps, own, stays, exact) -> np.ndarray:
    """The moved object's colour and matte sampled at ``taps``, composited (premultiplied) over what lies under
    the pixels ``own`` (flat indices into the window): the source where it ``stays``, the background fill
    elsewhere. With ``exact`` (figure, size, box, rows, cols), the exact outline's coverage limits the opacity
    along the new outline."""
    under = np.where(stays[:, None], window.at(own), fill(own))
    alpha = taps.sample(lambda i: np.take(matte, i)[:, None])[:, 0]
    layer = taps.sample(window.at) - (1.0 - alpha)[:, None] * taps.sample(fill)  # the object's own share: alpha F
    if exact is not None:
        figure, size, box, rows, cols = exact
        cov = coverage(figure, (size[1], size[0]), None, box)[rows, cols].astype(np.float32)
        lower = np.minimum(alpha, cov)
        layer *= np.divide(lower, alpha, out=np.zeros_like(alpha), where=alpha > 1e-6)[:, None]
        alpha = lower
    return layer + (1.0 - alpha)[:, None] * under


def _to_native(values: np.ndarray, window: _Window, dtype) -> np.ndarray:
    """Premultiplied (M, C) float values as native (M, C) integers, rounded and clamped."""
    v = unpremultiply(values[:, None, :], window.alpha, window.full)[:, 0, :]
    return np.clip(v + 0.5, 0.0, window.full).astype(dtype)


__all__ = ["SAMPLE_MARGIN", "bilinear", "colour_patch", "corners", "gather"]
