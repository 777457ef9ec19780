"""Image input: reading a raster file, and the options that turn it into a figure mask (True = figure).

Arrays are indexed [row, column]; the pixel at (row r, column c) is the lattice point (x = c, y = r).

:func:`read_image` decodes a file into a :class:`~medialedit.core.raster.source.SourceImage`;
:class:`MaskOptions` keeps the keyword arguments of :func:`figure_mask`, whose masking rules (alpha, grey
Otsu, colour distance from the border; ``invert``, ``threshold``, ``min_speck``) are in
:mod:`medialedit.core.raster.binarize`, and re-exported here with :class:`MaskError` and
:func:`clean_specks`.
"""

from __future__ import annotations

import os
import struct
import warnings
import zlib
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from medialedit.core.errors import ImageError
from medialedit.core.files import check_regular_file
from medialedit.core.raster.binarize import (
    _border,
    _check_options,
    clean_specks,
    figure_mask,
)
from medialedit.core.raster.source import SourceImage, from_pixels

if TYPE_CHECKING:
    from PIL import Image

    from medialedit.core.raster.objects import ObjectReport

#: Default limit on width x height, in pixels.
MAX_PIXELS = 64_000_000


@dataclass(frozen=True)
class MaskOptions:
    """The keyword arguments of :func:`figure_mask`, kept together (for example in a session).

    Parameters
    ----------
    threshold : float or None, default None
        The threshold in [0, 1] on the grey value, the colour distance or the alpha; None: Otsu's (or 0.5 on
        alpha).
    invert : bool, default False
        Swap figure and background.
    min_speck : int, default 0
        Remove figure specks and fill pinholes of fewer pixels than this.
    ignore_alpha : bool, default False
        Mask the grey or colour values even when the image has an alpha channel.
    pick : (float, float) or None, default None
        Keep only the object (8-connected component) holding this point (x, y), or nearest to it (see
        :mod:`medialedit.core.raster.objects`); None: every component.
    """

    threshold: float | None = None
    invert: bool = False
    min_speck: int = 0
    ignore_alpha: bool = False
    pick: tuple[float, float] | None = None

    def apply_report(self, image: SourceImage) -> tuple[np.ndarray, ObjectReport]:
        """The figure mask of ``image`` with these options, and what object selection did.

        Parameters
        ----------
        image : SourceImage
            The decoded image.

        Returns
        -------
        mask : ndarray (H, W) bool
            As :meth:`apply` gives it.
        report : ObjectReport
            The :class:`~medialedit.core.raster.objects.ObjectReport` of the specks left out and the object
            picked.

        Raises
        ------
        ImageError
            As :func:`figure_mask` does, and when no object is left after selection.
        """
        from medialedit.core.raster.objects import select_objects

        raw = figure_mask(image, threshold=self.threshold, invert=self.invert, ignore_alpha=self.ignore_alpha)
        mask, report = select_objects(raw, min_speck=self.min_speck, pick=self.pick)
        if self.min_speck > 0:
            mask = clean_specks(mask, self.min_speck)  # the specks are gone already: this fills the pinholes
        return mask, report

    def apply(self, image: SourceImage) -> np.ndarray:
        """The figure mask of ``image`` with these options: ``figure_mask(image, **options)``.

        Parameters
        ----------
        image : SourceImage
            The decoded image.

        Returns
        -------
        ndarray (H, W) bool
            True = figure.

        Raises
        ------
        ImageError
            As :func:`figure_mask` does.
        """
        if self.pick is not None:
            return self.apply_report(image)[0]
        return figure_mask(
            image,
            threshold=self.threshold,
            invert=self.invert,
            min_speck=self.min_speck,
            ignore_alpha=self.ignore_alpha,
        )

    def to_dict(self) -> dict[str, Any]:
        """The options as a JSON-ready dict (the form :meth:`from_dict` reads and sessions store).

        Returns
        -------
        dict
            ``{"threshold": float or None, "invert": bool, "min_speck": int, "ignore_alpha": bool}``, and
            ``"pick": [x, y]`` when an object is picked.
        """
        out: dict[str, Any] = {
            "threshold": self.threshold,
            "invert": self.invert,
            "min_speck": self.min_speck,
            "ignore_alpha": self.ignore_alpha,
        }
        if self.pick is not None:
            out["pick"] = [float(self.pick[0]), float(self.pick[1])]
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> MaskOptions:
        """The options from :meth:`to_dict`'s form; missing keys take their defaults.

        Parameters
        ----------
        data : dict
            Keys among "threshold", "invert", "min_speck" and "ignore_alpha".

        Returns
        -------
        MaskOptions
            The options, checked as :func:`figure_mask` checks them.

        Raises
        ------
        ImageError
            On a value of the wrong type or out of range.
        """
        try:
            threshold = data.get("threshold")
            invert = data.get("invert", False)
            min_speck = data.get("min_speck", 0)
            ignore_alpha = data.get("ignore_alpha", False)
            if not isinstance(invert, bool) or isinstance(min_speck, bool) or isinstance(threshold, bool):
                raise TypeError
            if not isinstance(ignore_alpha, bool):
                raise TypeError
            if isinstance(min_speck, float) and not min_speck.is_integer():
                raise ValueError
            pick = _pick_point(data.get("pick"))
            opts = cls(
                threshold=None if threshold is None else float(threshold),
                invert=invert,
                min_speck=int(min_speck),
                ignore_alpha=ignore_alpha,
                pick=pick,
            )
        except (TypeError, ValueError, AttributeError, OverflowError):
            raise ImageError(
                "bad mask options (threshold in [0, 1] or null, invert and ignore_alpha true/false, "
                "min_speck >= 0, pick [x, y] or null)"
            ) from None
        _check_options(opts.threshold, opts.min_speck)
        return opts


def _pick_point(value: Any) -> tuple[float, float] | None:
    """A session's ``"pick"``: None, or two finite numbers (raises TypeError / ValueError otherwise)."""
    if value is None:
        return None
    if not isinstance(value, list | tuple) or len(value) != 2 or any(isinstance(v, bool) for v in value):
        raise TypeError
    x, y = float(value[0]), float(value[1])
    if not (np.isfinite(x) and np.isfinite(y)):
        raise ValueError
    return (x, y)


def read_image(path: str | os.PathLike, *, max_pixels: int | None = MAX_PIXELS) -> SourceImage:
    """Read PNG, JPEG, BMP, TIFF or GIF (the first frame) in any mode Pillow knows.

    Grey images keep their native precision (16-bit, 32-bit and float TIFF/PNG); Pillow decodes 16-bit
    *colour* files at 8 bits per channel. JPEG and TIFF orientation tags are applied. In a float image, NaN
    marks a missing pixel: it takes the background's value (the median of the finite border pixels).

    Parameters
    ----------
    path : str or os.PathLike
        The image file.
    max_pixels : int or None, default MAX_PIXELS
        The limit on width x height, checked on the size in the file's header before any pixel is decoded;
        None: no limit.

    Returns
    -------
    SourceImage
        The decoded first frame.

    Raises
    ------
    ImageError
        For a missing, unreadable, truncated or non-image file, one above the limit, anything but a regular
        file (refused before it is opened: a FIFO would block), a symlink loop, or a float image with an
        infinite value or with NaN everywhere.
    """
    from PIL import Image, ImageOps

    name = os.fspath(path)
    check_regular_file(name, ImageError, what="an image")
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
                frame = ImageOps.exif_transpose(im) if im.format in ("JPEG", "TIFF", "MPO") else im
                return _decode(frame, name, mode)
    except ImageError:
        raise
    except (Image.DecompressionBombError, Image.DecompressionBombWarning):
        raise ImageError(f"{name}: the image is larger than the pixel limit (a decompression bomb?)") from None
    except Image.UnidentifiedImageError:
        raise ImageError(f"{name}: not an image file medialedit can read (PNG, JPEG, BMP, TIFF, GIF, WebP)") from None
    except MemoryError:
        raise ImageError(f"{name}: not enough memory to decode the image") from None
    except (OSError, SyntaxError, ValueError, EOFError, IndexError, KeyError, TypeError, ZeroDivisionError,
            zlib.error, struct.error) as err:
        detail = " ".join(str(err).split()) or type(err).__name__
        raise ImageError(f"{name}: cannot read the image ({detail})") from None
    finally:
        Image.MAX_IMAGE_PIXELS = saved_bomb_limit


def _decode(im: Image.Image, path: str, mode: str) -> SourceImage:
    """A loaded PIL image as a SourceImage, keeping 16-bit precision in ``values`` (8-bit files are kept as
    decoded: grey (H, W), RGB (H, W, 3) or RGBA (H, W, 4))."""
    if mode in ("I", "F") or mode.startswith("I;16"):
        raw = _finite_values(np.asarray(im).astype(np.float64), path)
        lo, hi = float(raw.min()), float(raw.max())
        if mode.startswith("I;16") and lo >= 0:
            values = raw / 65535.0
        elif mode == "I" and lo >= 0 and hi <= 65535:
            values = raw / (255.0 if hi <= 255 else 65535.0)  # 8- or 16-bit data in a 32-bit container
        elif mode == "F" and lo >= 0 and hi <= 1:
            values = raw
        else:  # signed or unbounded data: stretch to [0, 1]
            # halved first, so that values near the float range do not overflow
            values = (raw * 0.5 - lo * 0.5) / (hi * 0.5 - lo * 0.5) if hi > lo else np.zeros_like(raw)
        grey = np.round(values * 255.0).astype(np.uint8)
        return SourceImage(pixels=grey, values=values, path=path, mode=mode, has_alpha=False)
    if mode == "1":
        grey = np.asarray(im, dtype=bool).view(np.uint8) * np.uint8(255)
        return SourceImage(pixels=grey, path=path, mode=mode, has_alpha=False)
    if mode == "L":
        return SourceImage(pixels=np.asarray(im, dtype=np.uint8), path=path, mode=mode, has_alpha=False)
    if mode == "RGB" and im.mode == "RGB":
        return from_pixels(np.ascontiguousarray(np.asarray(im, dtype=np.uint8)), path, mode)
    rgba = np.asarray(im.convert("RGBA"), dtype=np.uint8)
    return from_pixels(np.ascontiguousarray(rgba), path, mode)


def _finite_values(raw: np.ndarray, path: str) -> np.ndarray:
    """Float pixel values with NaN (a missing value) replaced by the background's value, the median of the
    finite border pixels; raises :class:`ImageError` for an infinite value or when every pixel is NaN."""
    infinite = int(np.count_nonzero(np.isinf(raw)))
    if infinite:
        raise ImageError(
            f"{path}: {infinite} pixel(s) hold an infinite value; only finite values (or NaN for missing) "
            "can be masked"
        )
    missing = np.isnan(raw)
    if not missing.any():
        return raw
    if missing.all():
        raise ImageError(f"{path}: every pixel is NaN (missing): nothing to mask")
    border = _border(raw)
    border = border[~np.isnan(border)]
    out = raw.copy()
    out[missing] = float(np.median(border if border.size else raw[~missing]))
    return out


__all__ = [
    "MAX_PIXELS",
    "MaskOptions",
    "read_image",
]
