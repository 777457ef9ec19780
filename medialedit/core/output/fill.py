"""What a moved part leaves behind: the background, estimated from the border or inpainted from around.

``"border"`` fills with the border's median colour (in the source's own terms, alpha included); ``"inpaint"``
fills each unknown pixel from the known pixels around it by a pull-push pyramid (the known pixels are averaged
down level by level until every pixel of a level has some, then the averages are brought back up into the
unknown pixels only), so its cost follows the window it is given, not the image. ``"auto"`` chooses the border
colour when the border is plain (see :func:`medialedit.core.raster.matte.border_is_plain`), else inpainting.
"""

from __future__ import annotations

import numpy as np

from medialedit.core.errors import MedialEditError
from medialedit.core.raster import border_colour, border_is_plain

BACKGROUNDS = ("auto", "border", "inpaint")


def check_background(background: str) -> str:
    """``background`` if it is a known fill; raises :class:`MedialEditError` otherwise.

    Parameters
    ----------
    background : str
        The fill asked for: one of :data:`BACKGROUNDS`.

    Returns
    -------
    str
        ``background`` itself.

    Raises
    ------
    MedialEditError
        When ``background`` is not one of :data:`BACKGROUNDS`.
    """
    if background not in BACKGROUNDS:
        raise MedialEditError(f"unknown background fill {background!r}: use 'auto', 'border' or 'inpaint'")
    return background


def resolve_background(document, background: str) -> str:
    """'border' or 'inpaint': what ``background`` means for ``document`` ('auto' looks at the border).

    Parameters
    ----------
    document : EditDocument
        The document (its source, and its render cache where the border's verdict is kept).
    background : str
        'auto', 'border' or 'inpaint'.

    Returns
    -------
    str
        'border' or 'inpaint'.

    Raises
    ------
    MedialEditError
        When ``background`` is not one of :data:`BACKGROUNDS`.
    """
    check_background(background)
    if background != "auto":
        return background
    cache = document.render_cache
    if "plain_border" not in cache:
        cache["plain_border"] = border_is_plain(document.source)
    return "border" if cache["plain_border"] else "inpaint"


def fill_colour(document, native: np.ndarray) -> np.ndarray:
    """The border's median colour of the native pixels (premultiplied when there is alpha), cached.

    Parameters
    ----------
    document : EditDocument
        The document whose render cache keeps the colour.
    native : ndarray (H, W) or (H, W, C)
        The source's native pixels.

    Returns
    -------
    (C,) ndarray
        The fill colour, one value per channel.
    """
    cache = document.render_cache
    if "fill_colour" not in cache:
        c = np.atleast_1d(np.round(border_colour(native)))
        cache["fill_colour"] = premultiply(c[None, None, :].astype(np.float32), native_alpha(native))[0, 0]
    return cache["fill_colour"]


def native_alpha(native: np.ndarray) -> int | None:
    """The index of the alpha channel of native pixels ((H, W, 2) or (H, W, 4)), or None.

    Parameters
    ----------
    native : ndarray
        Native pixels, (H, W) or (H, W, C).

    Returns
    -------
    int or None
        The last channel's index for LA and RGBA pixels, else None.
    """
    if native.ndim == 3 and native.shape[2] in (2, 4):
        return native.shape[2] - 1
    return None


def premultiply(pixels: np.ndarray, alpha_index: int | None, full: float = 255.0) -> np.ndarray:
    """(h, w, C) float32 with the colour channels multiplied by alpha / full (unchanged without alpha).

    Parameters
    ----------
    pixels : (h, w, C) float32 ndarray
        The pixels, straight (not premultiplied).
    alpha_index : int or None
        The alpha channel's index (the channels before it are colour), or None for no alpha.
    full : float, default 255.0
        The value of full opacity.

    Returns
    -------
    (h, w, C) float32 ndarray
        A premultiplied copy, or ``pixels`` itself without alpha.
    """
    if alpha_index is None:
        return pixels
    out = pixels.copy()
    a = out[..., alpha_index : alpha_index + 1] / full
    out[..., :alpha_index] *= a
    return out


def unpremultiply(pixels: np.ndarray, alpha_index: int | None, full: float = 255.0) -> np.ndarray:
    """The inverse of :func:`premultiply` (colour 0 where alpha is 0).

    Parameters
    ----------
    pixels : (h, w, C) float32 ndarray
        Premultiplied pixels.
    alpha_index : int or None
        The alpha channel's index (the channels before it are colour), or None for no alpha.
    full : float, default 255.0
        The value of full opacity.

    Returns
    -------
    (h, w, C) float32 ndarray
        A straight copy, or ``pixels`` itself without alpha.
    """
    if alpha_index is None:
        return pixels
    out = pixels.copy()
    a = out[..., alpha_index : alpha_index + 1] / full
    colour = out[..., :alpha_index]
    np.divide(colour, a, out=colour, where=a > 1e-6)
    colour[np.broadcast_to(a <= 1e-6, colour.shape)] = 0.0
    return out


def pull_push(pixels: np.ndarray, known: np.ndarray) -> np.ndarray:
    """``pixels`` (h, w, C) float32 with the pixels where ``known`` is False filled smoothly from the known ones.

    Each level halves the size, averaging the known pixels of each 2 x 2 block (weights in [0, 1]); going back
    up, a pixel takes its own average where its weight is full and blends in the coarser level's value where it
    is not.

    Parameters
    ----------
    pixels : (h, w, C) float32 ndarray
        The pixels; only the known ones are read.
    known : (h, w) bool ndarray
        The pixels to keep and to fill from.

    Returns
    -------
    (h, w, C) float32 ndarray
        A copy of ``pixels`` with the unknown ones filled.

    Raises
    ------
    MedialEditError
        When no pixel is known.
    """
    if not known.any():
        raise MedialEditError("nothing to inpaint from: no known background pixel around the object")
    levels = [(pixels * known[..., None], known.astype(np.float32))]
    while max(levels[-1][1].shape) > 1 and levels[-1][1].min() == 0.0:
        sums, weights = levels[-1]
        levels.append((_halve(sums), _halve(weights[..., None])[..., 0]))
    sums, weights = levels[-1]
    value = sums / np.maximum(weights, 1e-12)[..., None]
    for sums, weights in reversed(levels[:-1]):
        h, w = weights.shape
        up = np.repeat(np.repeat(value, 2, axis=0), 2, axis=1)[:h, :w]
        wgt = np.minimum(weights, 1.0)[..., None]
        own = sums / np.maximum(weights, 1e-12)[..., None]
        value = wgt * own + (1.0 - wgt) * up
    out = pixels.copy()
    out[~known] = value[~known]
    return out


def _halve(a: np.ndarray) -> np.ndarray:
    """Sum over 2 x 2 blocks (an odd last row or column is padded with zeros)."""
    h, w = a.shape[:2]
    pad = ((0, h % 2), (0, w % 2)) + ((0, 0),) * (a.ndim - 2)
    a = np.pad(a, pad)
    return a[0::2, 0::2] + a[1::2, 0::2] + a[0::2, 1::2] + a[1::2, 1::2]


def background_crop(
    document, native_crop: np.ndarray, hole: np.ndarray, background: str, colour: np.ndarray, full: float
) -> np.ndarray:
    """The background of a window: ``native_crop`` with ``hole`` filled by the border colour or inpainted.

    Inpainting fills from the rest of the window; a window that is all hole takes the border colour.

    Parameters
    ----------
    document : EditDocument
        The document (for what 'auto' means, see :func:`resolve_background`).
    native_crop : (h, w, C) float32 ndarray
        The window's native pixels, premultiplied.
    hole : (h, w) bool ndarray
        The pixels to fill.
    background : str
        'auto', 'border' or 'inpaint'.
    colour : (C,) ndarray
        The border colour (:func:`fill_colour`).
    full : float
        The value of full opacity (the inpainted values are clipped to [0, full]).

    Returns
    -------
    (h, w, C) float32 ndarray
        The window's background (a new array).
    """
    out = native_crop.copy()
    if not hole.any():
        return out
    if resolve_background(document, background) == "border" or hole.all():
        out[hole] = colour  # (inpainting with nothing known around in the window: the border colour)
        return out
    return np.clip(pull_push(native_crop, ~hole), 0.0, full)


__all__ = [
    "BACKGROUNDS",
    "background_crop",
    "check_background",
    "fill_colour",
    "native_alpha",
    "premultiply",
    "pull_push",
    "resolve_background",
    "unpremultiply",
]
