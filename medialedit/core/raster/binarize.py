"""Binarization: an image turned into a figure mask (True = figure), and the cleaning of small specks.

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
``min_speck`` pixels. The options kept together are :class:`medialedit.core.raster.image.MaskOptions`.
"""

from __future__ import annotations

import numpy as np

from medialedit.core.errors import ImageError
from medialedit.core.raster.source import SourceImage

#: Alpha at or above this (in [0, 1]) counts as figure when no threshold is given.
ALPHA_THRESHOLD = 0.5

_EIGHT = np.ones((3, 3), dtype=bool)


class MaskError(ImageError):
    """The mask of an image is unusable: empty, full, or the alpha channel carries nothing.

    Parameters
    ----------
    finding : str
        What was found ("the alpha channel is empty").
    options : tuple of str
        The mask options that can help, as command-line flags ("--ignore-alpha"); the message advises them.
    """

    def __init__(self, finding: str, options: tuple[str, ...]) -> None:
        if options == ("--ignore-alpha",):
            advice = "use --ignore-alpha"
        else:
            advice = "try " + " or ".join(f"a {o}" if o == "--threshold" else o for o in options)
        super().__init__(f"{finding}; {advice}")
        self.finding = finding
        self.options = options



def figure_mask(
    image: SourceImage,
    *,
    threshold: float | None = None,
    invert: bool = False,
    min_speck: int = 0,
    ignore_alpha: bool = False,
) -> np.ndarray:
    """The figure mask of an image, True = figure, by the rules in this module's docstring.

    Parameters
    ----------
    image : SourceImage
        The decoded image.
    threshold : float or None, default None
        The threshold in [0, 1] on the grey value, the colour distance or the alpha; None: Otsu's threshold
        (:data:`ALPHA_THRESHOLD` on alpha).
    invert : bool, default False
        Swap figure and background.
    min_speck : int, default 0
        When positive, remove figure specks and fill pinholes of fewer pixels (see :func:`clean_specks`).
    ignore_alpha : bool, default False
        Mask the grey or colour values even when the image has an alpha channel.

    Returns
    -------
    ndarray (H, W) bool
        True = figure.

    Raises
    ------
    ImageError
        For a bad threshold or speck size, a uniform image, and when the mask is empty or covers the whole
        image (a :class:`MaskError`, also when the alpha channel is the same everywhere, 0 for example, so
        that only the colours can tell the figure).
    """
    _check_options(threshold, min_speck)
    if image.has_alpha and not ignore_alpha:
        mask = _alpha_mask(image.pixels[..., 3], threshold)
    elif image.is_colour:
        mask = _colour_mask(image, threshold)
    else:
        mask = _grey_mask(image, threshold)
    if invert:
        mask = ~mask
    if min_speck > 0:
        mask = clean_specks(mask, min_speck)
    count = int(np.count_nonzero(mask))
    if count == 0:
        raise MaskError("no figure: the mask is empty", ("--invert", "--threshold"))
    if count == mask.size:
        raise MaskError("the mask covers the whole image: no background", ("--invert", "--threshold"))
    return mask


def _alpha_mask(alpha: np.ndarray, threshold: float | None) -> np.ndarray:
    """Where the (H, W) uint8 alpha / 255 is at least the threshold (:data:`ALPHA_THRESHOLD` by default)."""
    lo, hi = int(alpha.min()), int(alpha.max())
    if lo == hi:
        found = "empty (0 everywhere)" if hi == 0 else f"uniform ({hi} everywhere)"
        raise MaskError(f"the alpha channel is {found}", ("--ignore-alpha",))
    t = ALPHA_THRESHOLD if threshold is None else threshold
    return _at_least(alpha, _LEVELS >= t)


def _grey_mask(image: SourceImage, threshold: float | None) -> np.ndarray:
    """The side of the grey threshold that does not cover most of the border."""
    if image.eight_bit:  # the values are level / 255: threshold the 256 levels, compare the uint8 pixels
        grey = image.levels
        counts = _level_counts(grey)
        if threshold is None and np.count_nonzero(counts) < 2:
            raise ImageError("the image is uniform: nothing to tell figure from background")
        present = np.flatnonzero(counts)
        t = float(threshold) if threshold is not None else _otsu(_LEVELS[present], counts[present])
        bright = _at_least(grey, _LEVELS > t)
    else:
        grey = image.values
        bright = grey > _threshold(grey, threshold)
    # The figure is the side that does not cover most of the border.
    return bright if np.count_nonzero(_border(bright)) * 2 <= _border(bright).size else ~bright


def _colour_mask(image: SourceImage, threshold: float | None) -> np.ndarray:
    """What is far from the border's median colour (the distance thresholded by Otsu's method)."""
    distance = _colour_distance(image.levels, np.median(image.border_values(), axis=0))
    return distance > _threshold(distance, threshold)


#: The values of the 256 levels of an 8-bit channel, as ``level / 255`` gives them.
_LEVELS = np.arange(256) / 255.0


def _at_least(pixels: np.ndarray, accept: np.ndarray) -> np.ndarray:
    """(H, W) bool: where uint8 ``pixels`` hold a level that ``accept`` (256,) bool, a monotone step (False
    then True), accepts; one comparison instead of a table look-up."""
    if not accept.any():
        return np.zeros(pixels.shape, dtype=bool)
    return pixels >= np.uint8(np.argmax(accept))


def _level_counts(pixels: np.ndarray) -> np.ndarray:
    """How many pixels hold each of the 256 levels of (H, W) uint8 ``pixels``: (256,) int64, by Pillow's
    histogram (one C pass) of bands of rows, each shared with Pillow or copied contiguous if strided."""
    from PIL import Image

    counts = np.zeros(256, dtype=np.int64)
    step = pixels.shape[0] if pixels.flags.c_contiguous else max(1, (1 << 22) // max(1, pixels.shape[1]))
    for r in range(0, pixels.shape[0], step):
        band = np.ascontiguousarray(pixels[r : r + step])
        image = Image.frombuffer("L", band.shape[::-1], band, "raw", "L", 0, 1)
        counts += np.asarray(image.histogram(), dtype=np.int64)
    return counts


def _otsu(values: np.ndarray, counts: np.ndarray | None = None) -> float:
    """Otsu's threshold of ``values`` (weighted by ``counts`` when given) on 256 bins between their minimum and
    maximum: the centre of the bin that best separates the two classes (as scikit-image's ``threshold_otsu``,
    counts in float32 included, so that masks do not change)."""
    hist, edges = np.histogram(values.ravel(), bins=256, weights=None if counts is None else counts.ravel())
    centres = (edges[:-1] + edges[1:]) / 2.0
    w = hist.astype(np.float32)
    weight1 = np.cumsum(w)
    weight2 = np.cumsum(w[::-1])[::-1]
    mean1 = np.cumsum(w * centres) / weight1
    mean2 = (np.cumsum((w * centres)[::-1]) / weight2[::-1])[::-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        variance = weight1[:-1] * weight2[1:] * (mean1[:-1] - mean2[1:]) ** 2
    return float(centres[int(np.nanargmax(variance))])


def _colour_distance(levels: np.ndarray, background: np.ndarray) -> np.ndarray:
    """Euclidean distance (H, W) float64 of each colour of (H, W, 3) uint8 ``levels`` (value = level / 255)
    from ``background``, scaled to [0, 1]; per-channel tables of squared differences, in bands of rows so that
    the temporaries stay small on large images."""
    h, w = levels.shape[:2]
    tables = [(_LEVELS - float(background[c])) ** 2 for c in range(3)]
    out = np.empty((h, w), dtype=np.float64)
    step = max(1, (1 << 20) // max(1, w))
    for r in range(0, h, step):
        band = levels[r : r + step]
        o = out[r : r + step]
        np.take(tables[0], band[..., 0], out=o)
        o += tables[1][band[..., 1]]
        o += tables[2][band[..., 2]]
    out /= 3.0
    return np.sqrt(out, out=out)


def clean_specks(mask: np.ndarray, min_speck: int) -> np.ndarray:
    """Remove small figure specks from a mask and fill its small pinholes.

    Parameters
    ----------
    mask : ndarray (H, W) bool
        True = figure.
    min_speck : int
        Figure specks (8-connected components) and pinholes (4-connected background components not touching
        the border) of fewer pixels than this go.

    Returns
    -------
    ndarray (H, W) bool
        A new mask; ``mask`` is not changed.
    """
    out = np.array(mask, dtype=bool, copy=True)
    from scipy import ndimage  # imported when used: it costs a tenth of a second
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
    return _otsu(values)


def _border(a: np.ndarray) -> np.ndarray:
    """The pixels of the image border (rows 0 and H-1, columns 0 and W-1), each once, along axis 0."""
    if a.shape[0] <= 2 or a.shape[1] <= 2:
        return a.reshape(-1, *a.shape[2:])
    return np.concatenate([a[0], a[-1], a[1:-1, 0], a[1:-1, -1]], axis=0)
