"""Image input: reading a raster file, and turning it into a figure mask (True = figure).

Arrays are indexed [row, column]; the pixel at (row r, column c) is the lattice point (x = c, y = r).

Masking rules (:func:`figure_mask`):

- an image with a meaningful alpha channel (not all opaque): the figure is where alpha >= 0.5 (or >= an
  explicit ``threshold``);
- a grey image: Otsu's threshold on the grey values; the figure is the side that does not cover most of the
  image border, so black-on-white and white-on-black both work;
- a colour image: the distance of each pixel's colour from the background colour (the per-channel median of
  the border pixels), scaled to [0, 1], thresholded by Otsu; the figure is what is far from the background,
  so a textured object on a plain background comes out whole even where its luminance equals the
  background's.

``invert`` swaps figure and background after that; ``threshold`` replaces Otsu's value (on the grey value,
the colour distance or the alpha, all in [0, 1]). ``min_speck`` > 0 removes figure specks (8-connected
components) and fills pinholes (4-connected background components not touching the border) of fewer than
``min_speck`` pixels.
"""

from __future__ import annotations

import os
import struct
import warnings
import zlib
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage

from medialedit.core.errors import ImageError

#: Default limit on width x height, in pixels.
MAX_PIXELS = 64_000_000
#: Alpha at or above this (in [0, 1]) counts as figure when no threshold is given.
ALPHA_THRESHOLD = 0.5

_EIGHT = np.ones((3, 3), dtype=bool)


@dataclass(frozen=True)
class SourceImage:
    """A decoded image (first frame of an animation).

    Attributes
    ----------
    rgba : ndarray (H, W, 4) uint8
        The picture with straight alpha, as rendering samples it.
    values : ndarray (H, W) or (H, W, 3) float64
        Grey or colour values in [0, 1] at the file's native precision (16-bit files keep 16 bits), as
        masking uses them; (H, W) for a grey image (also an RGB file whose three channels are equal).
    path : str or None
        Where it was read from.
    mode : str
        The file's PIL mode ("L", "RGB", "P", "I;16", "CMYK", ...).
    has_alpha : bool
        The image has an alpha channel that is not opaque everywhere.
    """

    rgba: np.ndarray = field(repr=False)
    values: np.ndarray = field(repr=False)
    path: str | None = None
    mode: str = "RGBA"
    has_alpha: bool = False

    @property
    def width(self) -> int:
        return int(self.rgba.shape[1])

    @property
    def height(self) -> int:
        return int(self.rgba.shape[0])

    @property
    def is_colour(self) -> bool:
        return self.values.ndim == 3

    @property
    def alpha(self) -> np.ndarray:
        """The alpha channel (H, W) in [0, 1]."""
        return self.rgba[..., 3].astype(np.float64) / 255.0

    @classmethod
    def from_array(cls, array: np.ndarray, path: str | None = None) -> SourceImage:
        """An image from an array: (H, W) bool, uint8, uint16 or float in [0, 1] (grey), or (H, W, 3|4)
        uint8 (RGB or RGBA). Raises :class:`ImageError` for other shapes or types."""
        arr = np.asarray(array)
        if arr.ndim == 2:
            if arr.dtype == bool:
                values = arr.astype(np.float64)
            elif arr.dtype == np.uint8:
                values = arr / 255.0
            elif arr.dtype == np.uint16:
                values = arr / 65535.0
            elif np.issubdtype(arr.dtype, np.floating):
                values = np.clip(arr.astype(np.float64), 0.0, 1.0)
            else:
                raise ImageError(f"unsupported grey array type {arr.dtype}")
            grey = np.round(values * 255.0).astype(np.uint8)
            rgba = np.dstack([grey, grey, grey, np.full_like(grey, 255)])
            return cls(rgba=rgba, values=values, path=path, mode="L", has_alpha=False)
        if arr.ndim == 3 and arr.shape[2] in (3, 4) and arr.dtype == np.uint8:
            rgba = arr if arr.shape[2] == 4 else np.dstack([arr, np.full(arr.shape[:2], 255, np.uint8)])
            return _from_rgba(np.ascontiguousarray(rgba), path, "RGBA" if arr.shape[2] == 4 else "RGB")
        raise ImageError(f"unsupported image array of shape {arr.shape} and type {arr.dtype}")


@dataclass(frozen=True)
class MaskOptions:
    """The keyword arguments of :func:`figure_mask`, kept together (for example in a session)."""

    threshold: float | None = None
    invert: bool = False
    min_speck: int = 0

    def apply(self, image: SourceImage) -> np.ndarray:
        """``figure_mask(image, **options)``."""
        return figure_mask(image, threshold=self.threshold, invert=self.invert, min_speck=self.min_speck)

    def to_dict(self) -> dict:
        return {"threshold": self.threshold, "invert": self.invert, "min_speck": self.min_speck}

    @classmethod
    def from_dict(cls, data: dict) -> MaskOptions:
        """From :meth:`to_dict`'s form; raises :class:`ImageError` on bad values."""
        try:
            threshold = data.get("threshold")
            invert = data.get("invert", False)
            min_speck = data.get("min_speck", 0)
            if not isinstance(invert, bool) or isinstance(min_speck, bool) or isinstance(threshold, bool):
                raise TypeError
            if isinstance(min_speck, float) and not min_speck.is_integer():
                raise ValueError
            opts = cls(
                threshold=None if threshold is None else float(threshold),
                invert=invert,
                min_speck=int(min_speck),
            )
        except (TypeError, ValueError, AttributeError, OverflowError):
            raise ImageError(
                "bad mask options (threshold in [0, 1] or null, invert true/false, min_speck >= 0)"
            ) from None
        _check_options(opts.threshold, opts.min_speck)
        return opts


def read_image(path: str | os.PathLike, *, max_pixels: int | None = MAX_PIXELS) -> SourceImage:
    """Read PNG, JPEG, BMP, TIFF or GIF (the first frame) in any mode Pillow knows.

    Grey images keep their native precision (16-bit, 32-bit and float TIFF/PNG); Pillow decodes 16-bit
    *colour* files at 8 bits per channel. JPEG and TIFF orientation tags are applied.

    The size in the file's header is checked against ``max_pixels`` (width x height; ``None``: no limit)
    before any pixel is decoded. Raises :class:`ImageError` for a missing, unreadable, truncated or
    non-image file, or one above the limit.
    """
    from PIL import Image, ImageOps

    name = os.fspath(path)
    if not os.path.exists(name):
        raise ImageError(f"no such file: {name}")
    if os.path.isdir(name):
        raise ImageError(f"{name} is a folder, not an image")
    limit = None if max_pixels is None else int(max_pixels)
    if limit is not None and limit <= 0:
        raise ImageError(f"the pixel limit must be positive, not {max_pixels}")
    saved_bomb_limit = Image.MAX_IMAGE_PIXELS
    try:
        # Our limit, checked on the header size right after opening, is the one that counts (and gives the
        # better message); Pillow's own decompression-bomb check would fire first, so it is off meanwhile.
        Image.MAX_IMAGE_PIXELS = None
        with warnings.catch_warnings():
            # Pillow's complaints about damaged metadata would print beside our one-line message.
            warnings.simplefilter("ignore")
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            with Image.open(name) as im:
                w, h = im.size
                if w <= 0 or h <= 0:
                    raise ImageError(f"{name}: the image is empty ({w} x {h} pixels)")
                if limit is not None and w * h > limit:
                    raise ImageError(
                        f"{name}: {w} x {h} pixels is above the limit of {limit:,} pixels "
                        f"(raise it with --max-pixels)"
                    )
                mode = im.mode
                im.seek(0)
                im.load()
                im = ImageOps.exif_transpose(im) if im.format in ("JPEG", "TIFF", "MPO") else im
                return _decode(im, name, mode)
    except ImageError:
        raise
    except (Image.DecompressionBombError, Image.DecompressionBombWarning):
        raise ImageError(f"{name}: the image is larger than the pixel limit (a decompression bomb?)") from None
    except Image.UnidentifiedImageError:
        raise ImageError(f"{name}: not an image file Pillow can read") from None
    except MemoryError:
        raise ImageError(f"{name}: not enough memory to decode the image") from None
    except (OSError, SyntaxError, ValueError, EOFError, IndexError, KeyError, TypeError, ZeroDivisionError,
            zlib.error, struct.error) as err:
        detail = " ".join(str(err).split()) or type(err).__name__
        raise ImageError(f"{name}: cannot read the image ({detail})") from None
    finally:
        Image.MAX_IMAGE_PIXELS = saved_bomb_limit


def _decode(im, path: str, mode: str) -> SourceImage:
    """A loaded PIL image as a SourceImage, keeping 16-bit precision in ``values``."""
    if mode in ("I", "F") or mode.startswith("I;16"):
        raw = np.asarray(im).astype(np.float64)
        lo, hi = float(raw.min()), float(raw.max())
        if mode.startswith("I;16") and lo >= 0:
            values = raw / 65535.0
        elif mode == "I" and lo >= 0 and hi <= 65535:
            values = raw / (255.0 if hi <= 255 else 65535.0)  # 8- or 16-bit data in a 32-bit container
        elif mode == "F" and lo >= 0 and hi <= 1:
            values = raw
        else:  # signed or unbounded data: stretch to [0, 1]
            values = (raw - lo) / (hi - lo) if hi > lo else np.zeros_like(raw)
        grey = np.round(values * 255.0).astype(np.uint8)
        rgba = np.dstack([grey, grey, grey, np.full_like(grey, 255)])
        return SourceImage(rgba=rgba, values=values, path=path, mode=mode, has_alpha=False)
    if mode == "1":
        values = np.asarray(im, dtype=bool).astype(np.float64)
        grey = (values * 255).astype(np.uint8)
        rgba = np.dstack([grey, grey, grey, np.full_like(grey, 255)])
        return SourceImage(rgba=rgba, values=values, path=path, mode=mode, has_alpha=False)
    if mode == "L":
        grey = np.asarray(im, dtype=np.uint8)
        rgba = np.dstack([grey, grey, grey, np.full_like(grey, 255)])
        return SourceImage(rgba=rgba, values=grey / 255.0, path=path, mode=mode, has_alpha=False)
    rgba = np.asarray(im.convert("RGBA"), dtype=np.uint8)
    return _from_rgba(np.ascontiguousarray(rgba), path, mode)


def _from_rgba(rgba: np.ndarray, path: str | None, mode: str) -> SourceImage:
    rgb = rgba[..., :3]
    has_alpha = bool((rgba[..., 3] != 255).any())
    if (rgb[..., 0] == rgb[..., 1]).all() and (rgb[..., 1] == rgb[..., 2]).all():
        values = rgb[..., 0] / 255.0  # a grey picture stored as colour (or a grey palette)
    else:
        values = rgb / 255.0
    return SourceImage(rgba=rgba, values=values, path=path, mode=mode, has_alpha=has_alpha)


def figure_mask(
    image: SourceImage, *, threshold: float | None = None, invert: bool = False, min_speck: int = 0
) -> np.ndarray:
    """The figure mask (H, W) bool of an image, True = figure, by the rules in this module's docstring.

    Raises :class:`ImageError` for a bad threshold or speck size, a uniform image, and when the mask is
    empty or covers the whole image.
    """
    _check_options(threshold, min_speck)
    if image.has_alpha:
        mask = image.alpha >= (ALPHA_THRESHOLD if threshold is None else threshold)
    elif image.is_colour:
        colour = image.values
        distance = _colour_distance(colour, np.median(_border(colour), axis=0))
        mask = distance > _threshold(distance, threshold)
    else:
        grey = image.values
        bright = grey > _threshold(grey, threshold)
        # The figure is the side that does not cover most of the border.
        mask = bright if np.count_nonzero(_border(bright)) * 2 <= _border(bright).size else ~bright
    if invert:
        mask = ~mask
    if min_speck > 0:
        mask = clean_specks(mask, min_speck)
    count = int(np.count_nonzero(mask))
    if count == 0:
        raise ImageError("no figure: the mask is empty (try --invert or a --threshold)")
    if count == mask.size:
        raise ImageError("the mask covers the whole image: no background (try --invert or a --threshold)")
    return mask


def _colour_distance(colour: np.ndarray, background: np.ndarray) -> np.ndarray:
    """Euclidean distance (H, W) of each colour from ``background``, scaled to [0, 1]; computed in bands of
    rows so that the temporaries stay small on large images."""
    h, w = colour.shape[:2]
    out = np.empty((h, w), dtype=np.float64)
    step = max(1, (1 << 20) // max(1, w))
    for r in range(0, h, step):
        d = colour[r : r + step] - background
        np.einsum("ijk,ijk->ij", d, d, out=out[r : r + step])
    out /= 3.0
    return np.sqrt(out, out=out)


def clean_specks(mask: np.ndarray, min_speck: int) -> np.ndarray:
    """``mask`` without figure specks (8-connected components) of fewer than ``min_speck`` pixels and with
    pinholes (4-connected background components not touching the border) of fewer than ``min_speck``
    pixels filled."""
    out = np.array(mask, dtype=bool, copy=True)
    labels, n = ndimage.label(out, structure=_EIGHT)
    if n:
        sizes = np.bincount(labels.ravel())
        small = sizes < min_speck
        small[0] = False
        out[small[labels]] = False
    labels, n = ndimage.label(~out)
    if n:
        sizes = np.bincount(labels.ravel())
        small = sizes < min_speck
        small[0] = False
        small[np.unique(_border(labels))] = False
        out[small[labels]] = True
    return out


def _check_options(threshold: float | None, min_speck: int) -> None:
    if threshold is not None and not (np.isfinite(threshold) and 0.0 <= threshold <= 1.0):
        raise ImageError(f"the threshold must lie in [0, 1], not {threshold}")
    if int(min_speck) != min_speck or min_speck < 0:
        raise ImageError(f"the speck size must be a whole number >= 0, not {min_speck}")


def _threshold(values: np.ndarray, threshold: float | None) -> float:
    if threshold is not None:
        return float(threshold)
    lo, hi = float(values.min()), float(values.max())
    if hi <= lo:
        raise ImageError("the image is uniform: nothing to tell figure from background")
    from skimage.filters import threshold_otsu

    return float(threshold_otsu(values))


def _border(a: np.ndarray) -> np.ndarray:
    """The pixels of the image border (rows 0 and H-1, columns 0 and W-1), each once, along axis 0."""
    if a.shape[0] <= 2 or a.shape[1] <= 2:
        return a.reshape(-1, *a.shape[2:])
    return np.concatenate([a[0], a[-1], a[1:-1, 0], a[1:-1, -1]], axis=0)
