"""Bilinear sampling of a window of native pixels at flat indices, without broadcasting or fancy indexing.

:class:`PixelWindow` keeps a window of the source's native pixels row-major (three channels padded to four lanes,
which gather several times faster) and reads them at flat indices; :class:`Taps` holds the four bilinear
neighbours of points in it and interpolates exactly as :func:`gather` does (the same float32 operations in the
same order), on flat lanes. Coordinates: x = column, y = row, pixel centres at integers.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from medialedit.core.output.box import Box
from medialedit.core.output.fill import native_alpha, premultiply
from medialedit.core.raster.pixels import NativePixels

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
class PixelWindow:
    """The source's native pixels in a window, kept as they are and read at flat (row-major) indices.

    Three channels get a fourth, unused lane: rows of 4 bytes are gathered several times faster than rows of 3.

    Parameters
    ----------
    box : Box
        The window.
    pixels : ndarray (h * w, K)
        Its native values, row-major; K is the number of channels, or 4 for three.
    channels : int
        The number of channels C.
    alpha : int or None
        The alpha channel's index, or None.
    full : float
        The value of full intensity (255, or 65535 for 16-bit grey).
    """

    box: Box
    pixels: np.ndarray
    channels: int
    alpha: int | None
    full: float

    @classmethod
    def of(cls, native: NativePixels, box: Box) -> PixelWindow:
        """A copy of the native pixels of ``box``.

        Parameters
        ----------
        native : NativePixels
            The source's native pixels.
        box : Box
            The window, inside the picture.

        Returns
        -------
        PixelWindow
            The window's pixels.
        """
        crop = native.array[box.slices]
        h, w = box.height, box.width
        channels = 1 if crop.ndim == 2 else crop.shape[2]
        if channels == 3:
            pixels = np.empty((h, w, 4), crop.dtype)
            for c in range(3):  # (channel by channel: several times faster than pixels[..., :3] = crop)
                pixels[..., c] = crop[..., c]
            pixels[..., 3] = 0
            pixels = pixels.reshape(h * w, 4)
        else:
            pixels = np.ascontiguousarray(crop).reshape(h * w, channels)
        return cls(box, pixels, channels, native_alpha(native.array), native.full_scale)

    def lanes(self, index: np.ndarray, shift: int = 0) -> np.ndarray:
        """The premultiplied values of the pixels ``index + shift``, every stored lane.

        Parameters
        ----------
        index : ndarray (M,) of int
            Flat indices into the window.
        shift : int, default 0
            Added to every index (a neighbour's step).

        Returns
        -------
        ndarray (M, K) float32
            The values (the unused lane of three channels included).
        """
        pixels = self.pixels[shift:] if shift else self.pixels
        values = np.take(pixels, index, axis=0).astype(np.float32)  # (take: faster than fancy indexing)
        if self.alpha is None:
            return values
        return premultiply(values[:, None, :], self.alpha, self.full)[:, 0, :]

    def at(self, index: np.ndarray) -> np.ndarray:
        """The premultiplied values of the pixels ``index``.

        Parameters
        ----------
        index : ndarray (M,) of int
            Flat indices into the window.

        Returns
        -------
        ndarray (M, C) float32
            The values.
        """
        return self.lanes(index)[:, : self.channels]

    def put(self, index: np.ndarray, values: np.ndarray) -> None:
        """Write native values at the pixels ``index``, one item per pixel.

        Parameters
        ----------
        index : ndarray (M,) of int
            Flat indices into the window.
        values : ndarray (M, C) or (M, K), or (C,) or (K,)
            The native values, one row per pixel or one for all.
        """
        values = np.asarray(values, dtype=self.pixels.dtype)
        lanes = self.pixels.shape[1]
        if values.shape[-1] != lanes:  # (the unused lane)
            padded = np.zeros((*values.shape[:-1], lanes), self.pixels.dtype)
            padded[..., : values.shape[-1]] = values
            values = padded
        size = lanes * self.pixels.itemsize
        if size not in (1, 2, 4, 8):
            self.pixels[index] = values
            return
        item = np.dtype(f"u{size}")
        np.put(self.pixels.view(item).reshape(-1), index, np.ascontiguousarray(values).view(item).reshape(-1))

    def copy_to(self, patch: np.ndarray, box: Box) -> None:
        """Copy the pixels of ``box`` into ``patch``, channel by channel.

        Parameters
        ----------
        patch : ndarray (h, w, C)
            Where to write (may be a view of a larger picture).
        box : Box
            The pixels copied, inside the window.
        """
        dy, dx = box.y0 - self.box.y0, box.x0 - self.box.x0
        crop = self.pixels.reshape(self.box.height, self.box.width, -1)[dy : dy + box.height, dx : dx + box.width]
        for c in range(self.channels):
            patch[..., c] = crop[..., c]

    def everything(self) -> np.ndarray:
        """The premultiplied values of the whole window.

        Returns
        -------
        ndarray (h, w, C) float32
            The values.
        """
        values = self.pixels[:, : self.channels].astype(np.float32).reshape(self.box.height, self.box.width, -1)
        return premultiply(values, self.alpha, self.full)


@dataclass(frozen=True)
class Taps:
    """The four bilinear neighbours of points in a window and their weights, in the arithmetic of :func:`gather`.

    The clamp (as in :func:`corners`) keeps all four inside, ``dx``, ``dy`` and ``dx + dy`` after the first.

    Parameters
    ----------
    i00 : ndarray (M,) of int
        The flat index of each point's top-left neighbour.
    fx, fy : ndarray (M,) float32
        The weights across and down.
    dx, dy : int
        The flat steps to the right and lower neighbours (see :func:`steps`).
    """

    i00: np.ndarray
    fx: np.ndarray
    fy: np.ndarray
    dx: int
    dy: int

    @classmethod
    def of(cls, box: Box, x: np.ndarray, y: np.ndarray) -> Taps:
        """The taps of points in ``box``, clamped at its border.

        Parameters
        ----------
        box : Box
            The window.
        x, y : ndarray (M,) float
            The points, in image coordinates.

        Returns
        -------
        Taps
            Their neighbours and weights: the numbers of :func:`corners`.
        """
        yi, fy = _axis(y, box.y0, box.height)
        xi, fx = _axis(x, box.x0, box.width)
        yi *= box.width
        yi += xi
        return cls(yi, fx, fy, *steps(box))

    def take(self, k: np.ndarray) -> Taps:
        """The taps of the points ``k``.

        Parameters
        ----------
        k : ndarray of int
            Indices of points.

        Returns
        -------
        Taps
            Those points' taps.
        """
        return Taps(self.i00[k], self.fx[k], self.fy[k], self.dx, self.dy)

    def sample(self, at: Reader) -> np.ndarray:
        """Bilinear samples of the values ``at`` reads.

        Parameters
        ----------
        at : callable
            The values (M, C) float32 of pixels at flat indices.

        Returns
        -------
        ndarray (M, C) float32
            The samples.
        """
        i, fx, fy = self.i00, self.fx[:, None], self.fy[:, None]
        a, b = at(i), at(i + self.dx)
        top = a + (b - a) * fx
        a, b = at(i + self.dy), at(i + (self.dx + self.dy))
        bottom = a + (b - a) * fx
        return top + (bottom - top) * fy

    def lerp(self, window: PixelWindow) -> np.ndarray:
        """:meth:`sample` of ``window.lanes``: the same arithmetic on flat lanes (no broadcasting).

        Parameters
        ----------
        window : PixelWindow
            The window whose pixels are sampled.

        Returns
        -------
        ndarray (M, K) float32
            The samples, every stored lane.
        """
        k = window.pixels.shape[1]
        i, dx, dy = self.i00, self.dx, self.dy
        fx = np.repeat(self.fx, k)
        top, b = window.lanes(i).reshape(-1), window.lanes(i, dx).reshape(-1)
        b -= top
        b *= fx
        b += top
        top = b
        a, bottom = window.lanes(i, dy).reshape(-1), window.lanes(i, dx + dy).reshape(-1)
        bottom -= a
        bottom *= fx
        bottom += a
        bottom -= top
        bottom *= np.repeat(self.fy, k)
        bottom += top
        return bottom.reshape(-1, k)


def _axis(v: np.ndarray, origin: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    """The first neighbour (int) and the weight (float32) along one axis of ``n`` pixels from ``origin``, as
    :func:`corners` has them: clamped to [0, n - 1], the neighbour at most n - 2."""
    v = np.subtract(v, origin)
    np.clip(v, 0.0, n - 1.0, out=v)
    vi = v.astype(np.intp)  # the floor: v >= 0
    np.minimum(vi, max(n - 2, 0), out=vi)
    v -= vi
    return vi, v.astype(np.float32)


def steps(box: Box) -> tuple[int, int]:
    """The flat steps (dx, dy) from a tap to its right and lower neighbours in ``box``.

    Across a single column or row the step is 0, as the clamp of :func:`corners` has it.

    Parameters
    ----------
    box : Box
        The window.

    Returns
    -------
    (int, int)
        1 or 0, and the width or 0.
    """
    return (1 if box.width >= 2 else 0), (box.width if box.height >= 2 else 0)


def all_four(flags: np.ndarray, box: Box) -> np.ndarray:
    """Whether ``flags`` holds the four taps whose top-left one is at each flat index.

    Parameters
    ----------
    flags : ndarray (h * w,) bool
        The pixels of ``box``, flat.
    box : Box
        The window.

    Returns
    -------
    ndarray bool
        At each flat index (read it at :attr:`Taps.i00`), the four pixels' AND.
    """
    n, (dx, dy) = len(flags), steps(box)
    four = flags[: n - dx - dy] & flags[dx : n - dy]
    four &= flags[dy : n - dx]
    four &= flags[dx + dy :]
    return four


__all__ = ["Corners", "PixelWindow", "Reader", "Taps", "all_four", "bilinear", "corners", "gather", "steps"]
