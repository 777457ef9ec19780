"""The source's own pixels: the array an exported picture is written in, and its RGBA view for display.

A :class:`~medialedit.core.raster.image.SourceImage` keeps ``rgba`` (8 bits a channel, what the editor shows)
and ``values`` (grey or colour at the file's precision). :func:`native_pixels` gives back the pixels in the
file's own terms, so that an unedited pixel can be written byte for byte as it was read:

========================  ================  =========================
file mode                 native array      written as (PIL mode)
========================  ================  =========================
``1``                     (H, W) uint8      ``1`` (values 0 and 255)
``L``, grey ``P``         (H, W) uint8      ``L``
``I;16*``, ``I``, ``F``   (H, W) uint16     ``I;16``
``LA``, ``La``            (H, W, 2) uint8   ``LA``
with meaningful alpha     (H, W, 4) uint8   ``RGBA``
anything else             (H, W, 3) uint8   ``RGB``
========================  ================  =========================

Arrays are indexed [row, column]; the pixel at (row r, column c) is the lattice point (x = c, y = r).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Modes decoded at 16 bits (or more) of grey: written back as 16-bit grey.
WIDE_GREY = ("I", "F")


@dataclass(frozen=True)
class NativePixels:
    """The pixels in the source's own terms.

    Parameters
    ----------
    array : ndarray
        (H, W) for grey, (H, W, C) otherwise; uint8, or uint16 for 16-bit grey.
    mode : str
        The PIL mode to write it in ("1", "L", "I;16", "LA", "RGB", "RGBA").
    """

    array: np.ndarray
    mode: str

    @property
    def channels(self) -> int:
        """The number of channels: 1 for (H, W) pixels, else C."""
        return 1 if self.array.ndim == 2 else int(self.array.shape[2])

    @property
    def has_alpha(self) -> bool:
        """Whether the pixels carry alpha (mode "LA" or "RGBA")."""
        return self.mode in ("LA", "RGBA")

    @property
    def full_scale(self) -> float:
        """The value of full intensity: 255, or 65535 for 16-bit grey."""
        return 65535.0 if self.array.dtype == np.uint16 else 255.0


def native_mode(source) -> str:
    """The PIL mode an exported picture of ``source`` is written in (see the table in the module docstring).

    Parameters
    ----------
    source : SourceImage
        The source image.

    Returns
    -------
    str
        "1", "L", "I;16", "LA", "RGB" or "RGBA".
    """
    mode = source.mode
    if mode == "1":
        return "1"
    if mode.startswith("I;16") or mode in WIDE_GREY:
        return "I;16"
    if mode in ("LA", "La") and not source.is_colour:
        return "LA"
    if source.has_alpha or mode in ("RGBA", "RGBa"):
        return "RGBA"  # an RGBA file stays RGBA, opaque or not
    if mode == "L" or (mode == "P" and not source.is_colour):
        return "L"
    return "RGB"


def native_pixels(source) -> NativePixels:
    """The pixels of ``source`` in its own terms; views into ``source.pixels`` where possible.

    Parameters
    ----------
    source : SourceImage
        The source image.

    Returns
    -------
    NativePixels
        The array and the mode it is written in (:func:`native_mode`).
    """
    mode = native_mode(source)
    if mode == "I;16":
        values = np.asarray(source.values, dtype=np.float64)
        return NativePixels(np.round(values * 65535.0).astype(np.uint16), mode)
    pixels = source.pixels  # the decoded 8-bit array, (H, W), (H, W, 3) or (H, W, 4)
    if mode in ("1", "L"):
        return NativePixels(pixels if pixels.ndim == 2 else np.ascontiguousarray(pixels[..., 0]), mode)
    if mode == "LA":
        return NativePixels(np.ascontiguousarray(source.rgba[..., [0, 3]]), mode)
    if mode == "RGBA":
        return NativePixels(source.rgba, mode)
    if pixels.ndim == 3 and pixels.shape[2] == 3:
        return NativePixels(pixels, mode)
    return NativePixels(np.ascontiguousarray(pixels[..., :3]), mode)  # once: every copy of a strided view is slow


def to_rgba(array: np.ndarray, mode: str) -> np.ndarray:
    """A native array (as :func:`native_pixels` gives it) as (H, W, 4) uint8 straight-alpha RGBA.

    Parameters
    ----------
    array : ndarray
        (H, W), (H, W, 2), (H, W, 3) or (H, W, 4); uint8, or uint16 for 16-bit grey.
    mode : str
        The array's PIL mode (not read: the shape and dtype tell the layout).

    Returns
    -------
    (H, W, 4) uint8 ndarray
        The RGBA pixels (a new array).
    """
    a = np.asarray(array)
    if a.dtype == np.uint16:
        a = ((a.astype(np.uint32) * 255 + 32767) // 65535).astype(np.uint8)
    h, w = a.shape[:2]
    out = np.empty((h, w, 4), np.uint8)
    if a.ndim == 2:
        out[..., 0] = a
        out[..., 1] = a
        out[..., 2] = a
        out[..., 3] = 255
    elif a.shape[2] == 2:
        out[..., :3] = a[..., :1]
        out[..., 3] = a[..., 1]
    elif a.shape[2] == 3:
        out[..., :3] = a
        out[..., 3] = 255
    else:
        out[:] = a
    return out


def to_pil(array: np.ndarray, mode: str):
    """A PIL image of a native array in ``mode`` (see :func:`native_pixels`).

    Parameters
    ----------
    array : ndarray
        The native array.
    mode : str
        Its PIL mode: "1" is written from values above 127, "I;16" as little-endian 16 bits.

    Returns
    -------
    PIL.Image.Image
        The image.
    """
    from PIL import Image

    a = np.ascontiguousarray(array)
    if mode == "1":
        return Image.fromarray(a > 127)
    if mode == "I;16":
        return Image.fromarray(a.astype("<u2"))
    return Image.fromarray(a)  # (H, W) -> L, (H, W, 2) -> LA, 3 -> RGB, 4 -> RGBA


__all__ = ["NativePixels", "native_mode", "native_pixels", "to_pil", "to_rgba"]
