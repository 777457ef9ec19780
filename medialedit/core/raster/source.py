"""The decoded picture: :class:`SourceImage`, the 8-bit pixels as the file gave them, and the views that
rendering and masking read (RGBA, float values, windows of them), made only when asked for.

Arrays are indexed [row, column]; the pixel at (row r, column c) is the lattice point (x = c, y = r).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from medialedit.core.errors import ImageError
from medialedit.core.raster.matte import border_pixels


class SourceImage:
    """A decoded image (first frame of an animation).

    The decoded 8-bit array (:attr:`pixels`) is kept as it came; :attr:`rgba` and :attr:`values`, the views
    that rendering and masking read, are made from it the first time they are asked for (a 64-megapixel grey
    picture is then 64 MB, not 256 MB of RGBA plus 512 MB of float values). Masking and rendering work from
    :attr:`pixels` and windows of the values (:meth:`values_window`), never from full float copies.

    Parameters
    ----------
    rgba : ndarray (H, W, 4) uint8, optional
        The picture with straight alpha (needed unless ``pixels`` is given).
    values : ndarray (H, W) or (H, W, 3) float64, optional
        Grey or colour values in [0, 1] at the file's native precision (16-bit files keep 16 bits), as
        masking uses them; (H, W) for a grey image (also an RGB file whose three channels are equal).
        Default: the 8-bit pixels / 255.
    path : str or None
        Where it was read from.
    mode : str
        The file's PIL mode ("L", "RGB", "P", "I;16", "CMYK", ...).
    has_alpha : bool
        The image has an alpha channel that is not opaque everywhere.
    pixels : ndarray (H, W) or (H, W, 3|4) uint8, optional
        The decoded 8-bit picture (grey, RGB or RGBA); default ``rgba``.
    """

    __slots__ = ("_eight", "_grey", "_pixels", "_rgba", "_values", "has_alpha", "mode", "path")

    def __init__(
        self,
        rgba: np.ndarray | None = None,
        values: np.ndarray | None = None,
        path: str | None = None,
        mode: str = "RGBA",
        has_alpha: bool = False,
        *,
        pixels: np.ndarray | None = None,
    ) -> None:
        if pixels is None:
            if rgba is None:
                raise ImageError("a SourceImage needs its pixels (rgba or pixels)")
            pixels = rgba
        pixels = np.asarray(pixels)
        if pixels.dtype != np.uint8 or not (pixels.ndim == 2 or (pixels.ndim == 3 and pixels.shape[2] in (3, 4))):
            raise ImageError(f"unsupported pixels of shape {pixels.shape} and type {pixels.dtype}")
        self._pixels = pixels
        self._rgba = rgba if rgba is not None else (pixels if pixels.ndim == 3 and pixels.shape[2] == 4 else None)
        self._values = values
        self._eight = values is None  # the values are the 8-bit pixels / 255
        if values is not None:
            self._grey = values.ndim == 2
        else:
            self._grey = pixels.ndim == 2 or _channels_equal(pixels)
        self.path = path
        self.mode = mode
        self.has_alpha = bool(has_alpha)

    def __repr__(self) -> str:
        return f"SourceImage({self.width} x {self.height}, mode={self.mode!r}, path={self.path!r})"

    @property
    def width(self) -> int:
        """The width W in pixels (the number of columns)."""
        return int(self._pixels.shape[1])

    @property
    def height(self) -> int:
        """The height H in pixels (the number of rows)."""
        return int(self._pixels.shape[0])

    @property
    def is_colour(self) -> bool:
        """Whether :attr:`values` holds colour (H, W, 3) rather than grey (H, W)."""
        return not self._grey

    @property
    def pixels(self) -> np.ndarray:
        """The decoded 8-bit picture, not copied: (H, W) grey, (H, W, 3) RGB or (H, W, 4) RGBA uint8."""
        return self._pixels

    @property
    def eight_bit(self) -> bool:
        """Whether :attr:`values` are exactly the 8-bit :attr:`pixels` / 255 (not a 16-bit or float file)."""
        return self._eight

    @property
    def levels(self) -> np.ndarray:
        """The 8-bit grey (H, W) or colour (H, W, 3) uint8 values, views into :attr:`pixels`.

        For a 16-bit or float file: its values rounded to 8 bits.
        """
        p = self._pixels
        if p.ndim == 2:
            return p
        return p[..., 0] if self._grey else p[..., :3]

    @property
    def rgba(self) -> np.ndarray:
        """The picture with straight alpha (H, W, 4) uint8, as the editor shows it (made once, then kept)."""
        if self._rgba is None:
            p = self._pixels
            out = np.empty((p.shape[0], p.shape[1], 4), np.uint8)
            if p.ndim == 2:
                out[..., 0] = p
                out[..., 1] = p
                out[..., 2] = p
            else:
                out[..., :3] = p[..., :3]
            out[..., 3] = 255
            self._rgba = out
        return self._rgba

    @property
    def values(self) -> np.ndarray:
        """Grey (H, W) or colour (H, W, 3) float64 values in [0, 1].

        Made once for an 8-bit file, then kept: prefer :meth:`values_window` and :attr:`levels`.
        """
        if self._values is None:
            self._values = self.levels / 255.0
        return self._values

    def values_window(self, y0: int, y1: int, x0: int, x1: int, dtype: Any = np.float32) -> np.ndarray:
        """The values of rows ``y0:y1`` and columns ``x0:x1`` as ``dtype`` ((h, w) or (h, w, 3), in [0, 1]).

        Parameters
        ----------
        y0, y1, x0, x1 : int
            The window, ends exclusive.
        dtype : numpy dtype, default float32
            The type of the result.

        Returns
        -------
        ndarray
            A new array; nothing of the full image is converted.
        """
        if self._values is not None:
            return np.asarray(self._values[y0:y1, x0:x1], dtype=dtype)
        return self.levels[y0:y1, x0:x1].astype(dtype) / dtype(255.0)

    def border_values(self) -> np.ndarray:
        """The values of the image border (rows 0 and H-1, columns 0 and W-1), each once.

        Returns
        -------
        (N,) or (N, 3) float64 ndarray
            The border's grey or colour values, in [0, 1].
        """
        if self._values is not None:
            return np.asarray(border_pixels(self._values), dtype=np.float64)
        return border_pixels(self.levels) / 255.0

    @property
    def alpha(self) -> np.ndarray:
        """The alpha channel (H, W) in [0, 1]."""
        if self._pixels.ndim == 2 or self._pixels.shape[2] == 3:
            return np.ones(self._pixels.shape[:2])
        return self._pixels[..., 3].astype(np.float64) / 255.0

    @classmethod
    def from_array(cls, array: np.ndarray, path: str | None = None) -> SourceImage:
        """An image from an array, as :func:`read_image` would decode the same pixels from a file.

        Parameters
        ----------
        array : array_like
            (H, W) bool, uint8, uint16 or float in [0, 1] (grey), or (H, W, 3|4) uint8 (RGB or RGBA).
        path : str, optional
            Recorded as the image's :attr:`path`.

        Returns
        -------
        SourceImage
            The image; a grey array gives a grey image of mode "L".

        Raises
        ------
        ImageError
            For any other shape or type.
        """
        arr = np.asarray(array)
        if arr.ndim == 2:
            if arr.dtype == bool:
                return cls(pixels=arr.astype(np.uint8) * np.uint8(255), path=path, mode="L")
            if arr.dtype == np.uint8:
                return cls(pixels=np.ascontiguousarray(arr), path=path, mode="L")
            if arr.dtype == np.uint16:
                values = arr / 65535.0
            elif np.issubdtype(arr.dtype, np.floating):
                values = np.clip(arr.astype(np.float64), 0.0, 1.0)
            else:
                raise ImageError(f"unsupported grey array type {arr.dtype}")
            return cls(pixels=np.round(values * 255.0).astype(np.uint8), values=values, path=path, mode="L")
        if arr.ndim == 3 and arr.shape[2] in (3, 4) and arr.dtype == np.uint8:
            return from_pixels(np.ascontiguousarray(arr), path, "RGBA" if arr.shape[2] == 4 else "RGB")
        raise ImageError(f"unsupported image array of shape {arr.shape} and type {arr.dtype}")


def _channels_equal(pixels: np.ndarray) -> bool:
    """Whether the colour channels of (H, W, 3|4) uint8 pixels are equal everywhere (a grey picture stored as
    colour, or a grey palette); compared in bands of rows, so that the temporaries stay small."""
    step = max(1, (1 << 22) // max(1, pixels.shape[1]))
    for r in range(0, pixels.shape[0], step):
        band = pixels[r : r + step]
        if not (np.array_equal(band[..., 0], band[..., 1]) and np.array_equal(band[..., 1], band[..., 2])):
            return False
    return True


def from_pixels(pixels: np.ndarray, path: str | None, mode: str) -> SourceImage:
    """An image of (H, W, 3|4) uint8 pixels; alpha counts when it is not 255 everywhere.

    Parameters
    ----------
    pixels : (H, W, 3) or (H, W, 4) uint8 ndarray
        The decoded pixels (kept, not copied).
    path : str or None
        The file the pixels came from, if any.
    mode : str
        The file's PIL mode.

    Returns
    -------
    SourceImage
        The image.
    """
    has_alpha = pixels.shape[2] == 4 and bool((pixels[..., 3] != 255).any())
    return SourceImage(pixels=pixels, path=path, mode=mode, has_alpha=has_alpha)


__all__ = ["SourceImage", "from_pixels"]
