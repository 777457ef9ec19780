"""The object's matte: its per-pixel opacity, and the background estimated from the image border.

The matte is what lets a soft (antialiased) edge move with the part it belongs to. It is found in the same terms
as the binarization (:func:`medialedit.core.raster.image.figure_mask`):

- an image with a meaningful alpha channel: the alpha itself;
- otherwise the distance of each pixel from the background, the border's median (the colour distance for colour
  images, the grey difference for grey ones, both in [0, 1]): across the edge, a pixel of an object of colour F
  antialiased over a background B has the colour a F + (1 - a) B, whose distance from B grows linearly with its
  opacity a. So within :data:`EDGE_BAND` px of the mask's outline the matte is that distance ramped linearly
  from the *background level* (the median distance of the background near the edge) to the *object level* (the
  median distance of the object just inside the edge), clamped to [0, 1]; inside the mask it is 1, outside 0.

Everything here works on a window of the image (rows y0:y1, columns x0:x1), so that the cost follows the part of
the picture that changes, not the picture. Arrays are indexed [row, column]; x = column, y = row.
"""

from __future__ import annotations

import numpy as np

#: Width (px) of the band on each side of the mask's outline where the matte is estimated.
EDGE_BAND = 2
#: A border is plain when this share of its pixels lie within :data:`PLAIN_TOLERANCE` of its median colour.
PLAIN_SHARE = 0.9
PLAIN_TOLERANCE = 0.06

Window = tuple[int, int, int, int]  # (y0, y1, x0, x1)


def border_pixels(array: np.ndarray) -> np.ndarray:
    """The pixels of the image border (rows 0 and H-1, columns 0 and W-1), each once.

    Parameters
    ----------
    array : (H, W) or (H, W, C) ndarray
        The image.

    Returns
    -------
    (N,) or (N, C) ndarray
        The border pixels (all the pixels of an image at most 2 px high or wide).
    """
    a = np.asarray(array)
    if a.shape[0] <= 2 or a.shape[1] <= 2:
        return a.reshape(-1, *a.shape[2:])
    return np.concatenate([a[0], a[-1], a[1:-1, 0], a[1:-1, -1]], axis=0)


def border_colour(array: np.ndarray) -> np.ndarray:
    """The per-channel median of the border pixels of ``array``, in its native values.

    Parameters
    ----------
    array : (H, W) or (H, W, C) ndarray
        The image.

    Returns
    -------
    () or (C,) float64 ndarray
        The median of each channel over the border.
    """
    return np.median(border_pixels(array).astype(np.float64), axis=0)


def border_is_plain(values) -> bool:
    """Whether the border of ``values`` is one plain colour.

    Plain: at least :data:`PLAIN_SHARE` of its pixels within :data:`PLAIN_TOLERANCE` (Euclidean / sqrt(C)) of
    its median.

    Parameters
    ----------
    values : ndarray or SourceImage
        (H, W) or (H, W, C) values in [0, 1], or a SourceImage, whose border alone is read.

    Returns
    -------
    bool
        True for a plain border.
    """
    border = getattr(values, "border_values", None)
    b = border() if border is not None else border_pixels(values).astype(np.float64)
    b = b.reshape(len(b), -1)
    d = np.sqrt(((b - np.median(b, axis=0)) ** 2).mean(axis=1))
    return bool(np.mean(d <= PLAIN_TOLERANCE) >= PLAIN_SHARE)


def background_distance(values: np.ndarray, background: np.ndarray | float) -> np.ndarray:
    """Each pixel's distance from the background value, as the binarization measures it.

    Parameters
    ----------
    values : (h, w) or (h, w, 3) ndarray
        Grey or colour values in [0, 1].
    background : ndarray or float
        The background value (one per channel for colour).

    Returns
    -------
    (h, w) float32 ndarray
        For colour, the Euclidean distance / sqrt(3), in [0, 1]; for grey, the signed difference.
    """
    crop = np.asarray(values, dtype=np.float32)
    if crop.ndim == 3:
        d = crop - np.asarray(background, dtype=np.float32)
        return np.sqrt((d * d).sum(axis=2) / 3.0)
    return crop - np.float32(background)


def estimate_matte(
    source,
    mask: np.ndarray,
    window: Window,
    background: np.ndarray | float | None = None,
    *,
    use_alpha: bool | None = None,
) -> np.ndarray:
    """The object's opacity (h, w) float32 in [0, 1] on ``window`` of the image.

    Parameters
    ----------
    source : SourceImage
        The decoded image.
    mask : ndarray (H, W) bool
        The figure mask of the whole image (True = object).
    window : (y0, y1, x0, x1)
        The rows and columns wanted.
    background : array or float, optional
        The background value in ``source.values``' terms (default: the border's median).
    use_alpha : bool, optional
        Take the alpha channel (default: when the source has a meaningful one).

    Returns
    -------
    ndarray (h, w) float32
        The opacity in [0, 1].
    """
    y0, y1, x0, x1 = window
    if source.has_alpha if use_alpha is None else use_alpha:
        return source.pixels[y0:y1, x0:x1, 3].astype(np.float32) / np.float32(255.0)
    m = np.asarray(mask[y0:y1, x0:x1], dtype=bool)
    out = m.astype(np.float32)
    if not m.any() or m.all():
        return out
    inner = erode_cross(m, EDGE_BAND)
    outer = ~erode_cross(~m, EDGE_BAND)  # the dilation: beyond the window is not object
    band = outer & ~inner
    if not band.any():
        return out
    if background is None:
        background = np.median(source.border_values(), axis=0)
    # the distances are needed in the band and where the levels are measured: only there are they computed
    far_out = ~erode_cross(~outer, 2) & ~outer
    deep = inner & ~erode_cross(inner, 2)
    far_out = far_out if far_out.any() else ~m
    deep = deep if deep.any() else m
    need = np.flatnonzero(band | far_out | deep)  # (flat indices: boolean masks would be passes over the window)
    w = m.shape[1]
    d = background_distance(_values_at(source, window, need, w), background).ravel()
    if not source.is_colour:
        grey = background_distance(_values_at(source, window, np.flatnonzero(m), w), background)
        if np.median(grey) < 0:
            d = -d  # a dark object on a light background: the object's side is positive
    lo, hi = float(np.median(d[far_out.reshape(-1)[need]])), float(np.median(d[deep.reshape(-1)[need]]))
    if not hi > lo + 1e-6:
        return out
    in_band = band.reshape(-1)[need]
    out.reshape(-1)[need[in_band]] = np.clip((d[in_band] - lo) / (hi - lo), 0.0, 1.0)
    return out


def _values_at(source, window: Window, flat: np.ndarray, width: int) -> np.ndarray:
    """The values (K,) or (K, 1, 3) float32 in [0, 1] of the pixels ``flat`` (row-major indices into ``window``,
    ``width`` columns wide), as :meth:`~medialedit.core.raster.source.SourceImage.values_window` gives them
    (read at those pixels only: a boolean mask over a strided window is several times slower)."""
    y0, _, x0, _ = window
    rows = flat // width
    cols = flat - rows * width
    rows += y0
    cols += x0
    if source.eight_bit:
        values = source.levels[rows, cols].astype(np.float32) / np.float32(255.0)
    else:
        values = np.asarray(source.values[rows, cols], dtype=np.float32)
    return values[:, None, :] if values.ndim == 2 else values


def erode_cross(mask: np.ndarray, iterations: int = 1, *, outside: bool = True) -> np.ndarray:
    """``mask`` eroded ``iterations`` times by the 3 x 3 cross, by shifted slices.

    The result equals scipy's ``binary_erosion`` with ``border_value=outside``.

    Parameters
    ----------
    mask : (h, w) bool ndarray
        The mask (not changed).
    iterations : int, default 1
        How many times to erode.
    outside : bool, default True
        What the pixels beyond the array count as.

    Returns
    -------
    (h, w) bool ndarray
        The eroded mask (a new array).
    """
    out = np.array(mask, dtype=bool, copy=True)
    for _ in range(iterations):
        prev = out.copy()
        out[1:] &= prev[:-1]
        out[:-1] &= prev[1:]
        out[:, 1:] &= prev[:, :-1]
        out[:, :-1] &= prev[:, 1:]
        if not outside:
            out[0] = out[-1] = False
            out[:, 0] = out[:, -1] = False
    return out


__all__ = [
    "EDGE_BAND",
    "background_distance",
    "border_colour",
    "border_is_plain",
    "border_pixels",
    "erode_cross",
    "estimate_matte",
]
