"""Objects of a mask: its 8-connected components, the one the user picks, and the specks left out.

An image often holds several objects, or a photo's clutter. The user names the object to edit by a point
(x = column, y = row): the component holding that pixel, or the one nearest to it. Components smaller than a
size the user sets are specks: they are left out and counted, never silently.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from medialedit.core.errors import ImageError

#: Above this many components a mask looks like a photo's clutter: the user is told about picking one object.
MANY_COMPONENTS = 20

_EIGHT = np.ones((3, 3), dtype=bool)


@dataclass(frozen=True)
class ObjectReport:
    """What object selection did to a mask.

    Parameters
    ----------
    components : int or None
        Components (8-connected) of the mask before a pick, specks left out (None: not counted).
    specks : int, default 0
        Components left out for being smaller than the speck size.
    speck_pixels : int, default 0
        Their pixels in all.
    min_speck : int, default 0
        The speck size used (0: none left out).
    picked : tuple of float or None, default None
        The point the object was picked at.
    others : int, default 0
        Components left out because another one was picked.
    """

    components: int | None
    specks: int = 0
    speck_pixels: int = 0
    min_speck: int = 0
    picked: tuple[float, float] | None = None
    others: int = 0

    def lines(self) -> list[str]:
        """One-line notes for the user: specks left out, objects not picked, the hint about picking one.

        Returns
        -------
        list of str
            The notes, possibly none.
        """
        out = []
        if self.specks:
            out.append(
                f"specks left out: {self.specks} ({self.speck_pixels} px in all, each under {self.min_speck} px; "
                "change with --min-speck)"
            )
        if self.picked is not None:
            x, y = self.picked
            out.append(f"object picked at ({x:g}, {y:g}); {self.others} other object(s) left as they are")
        elif self.components is not None and self.components > MANY_COMPONENTS:
            out.append(many_components_hint(self.components))
        return out


def many_components_hint(components: int) -> str:
    """The one-line hint for a photo-like mask of ``components`` components.

    Parameters
    ----------
    components : int
        The mask's number of components.

    Returns
    -------
    str
        The hint, naming ``--object`` and the editor's click.
    """
    return (
        f"the mask has {components} separate objects: pick the one to edit with --object X,Y "
        "(in the editor: click it)"
    )


def pick_object(mask: np.ndarray, x: float, y: float) -> tuple[np.ndarray, int]:
    """The component of ``mask`` (8-connected) holding the pixel nearest (x, y), or nearest to it.

    Parameters
    ----------
    mask : (H, W) bool ndarray
        The mask.
    x, y : float
        The point (column, row), in pixels.

    Returns
    -------
    picked : (H, W) bool ndarray
        The component's mask.
    others : int
        How many other components were left out.

    Raises
    ------
    ImageError
        For a non-finite point or an empty mask.
    """
    if not (math.isfinite(float(x)) and math.isfinite(float(y))):
        raise ImageError(f"the object point must be finite numbers, got ({x}, {y})")
    m = np.asarray(mask, dtype=bool)
    row, col = nearest_true(m, float(x), float(y))
    from scipy import ndimage  # imported when used: it costs a tenth of a second
    labels, n = ndimage.label(m, structure=_EIGHT)
    picked = labels == labels[row, col]
    return picked, n - 1


def nearest_true(mask: np.ndarray, x: float, y: float) -> tuple[int, int]:
    """(row, column) of the True pixel of ``mask`` nearest the point (x, y), searched in growing windows.

    The cost follows the distance, not the image.

    Parameters
    ----------
    mask : (H, W) bool ndarray
        The mask.
    x, y : float
        The point (column, row), in pixels.

    Returns
    -------
    (int, int)
        The nearest True pixel's (row, column).

    Raises
    ------
    ImageError
        When the mask is empty.
    """
    h, w = mask.shape
    r0 = min(max(int(round(y)), 0), h - 1)
    c0 = min(max(int(round(x)), 0), w - 1)
    if mask[r0, c0] and abs(r0 - y) <= 0.5 and abs(c0 - x) <= 0.5:
        return r0, c0
    half = 8
    while True:
        y0, y1 = max(0, math.floor(y) - half), min(h, math.ceil(y) + half + 1)
        x0, x1 = max(0, math.floor(x) - half), min(w, math.ceil(x) + half + 1)
        rows, cols = np.nonzero(mask[y0:y1, x0:x1])
        full = y0 == 0 and x0 == 0 and y1 == h and x1 == w
        if rows.size:
            d2 = (rows + y0 - y) ** 2 + (cols + x0 - x) ** 2
            k = int(np.argmin(d2))
            # a hit within the window's inscribed radius is the nearest of the whole mask
            if full or math.sqrt(float(d2[k])) <= half:
                return int(rows[k] + y0), int(cols[k] + x0)
        elif full:
            raise ImageError("no figure: the mask is empty")
        half *= 2


def remove_specks(mask: np.ndarray, min_speck: int) -> tuple[np.ndarray, int, int, int]:
    """``mask`` without its components of fewer than ``min_speck`` pixels.

    Parameters
    ----------
    mask : (H, W) bool ndarray
        The mask (not changed).
    min_speck : int
        The smallest component kept, in pixels; 0 or less keeps every one.

    Returns
    -------
    mask : (H, W) bool ndarray
        A new mask without the specks.
    kept : int
        The components kept.
    specks : int
        The components removed.
    pixels : int
        The pixels removed.
    """
    m = np.array(mask, dtype=bool, copy=True)
    from scipy import ndimage  # imported when used: it costs a tenth of a second
    labels, n = ndimage.label(m, structure=_EIGHT)
    if n == 0 or min_speck <= 0:
        return m, n, 0, 0
    sizes = np.bincount(labels.ravel())
    small = sizes < min_speck
    small[0] = False
    m[small[labels]] = False
    return m, n - int(small.sum()), int(small.sum()), int(sizes[small].sum())


def select_objects(
    mask: np.ndarray, *, min_speck: int = 0, pick: tuple[float, float] | None = None, components: int | None = None
) -> tuple[np.ndarray, ObjectReport]:
    """Leave out specks (fewer than ``min_speck`` px) and, with ``pick``, every component but the picked one.

    The components are counted only when specks are removed or an object is picked (labelling costs a pass
    over the image); otherwise the report's count is ``components`` as given (None: not counted).

    Parameters
    ----------
    mask : (H, W) bool ndarray
        The mask.
    min_speck : int, default 0
        The smallest component kept, in pixels (0: none left out).
    pick : (float, float) or None, default None
        The point (x, y) naming the object to keep, or None to keep them all.
    components : int or None, default None
        The mask's component count, if known, reported when nothing has to be counted.

    Returns
    -------
    mask : (H, W) bool ndarray
        The objects kept.
    report : ObjectReport
        What was left out.

    Raises
    ------
    ImageError
        When nothing is left (every component a speck, an empty mask, or a non-finite point).
    """
    m = np.asarray(mask, dtype=bool)
    specks = speck_pixels = 0
    if min_speck > 0:
        m, components, specks, speck_pixels = remove_specks(m, min_speck)
        if components == 0:
            raise ImageError(f"no figure: every component is a speck under {min_speck} px (lower --min-speck)")
    others = 0
    if pick is not None:
        m, others = pick_object(m, *pick)
        components = others + 1
    pick = None if pick is None else (float(pick[0]), float(pick[1]))
    report = ObjectReport(components, specks, speck_pixels, int(min_speck), pick, others)
    return m, report


__all__ = [
    "MANY_COMPONENTS",
    "ObjectReport",
    "many_components_hint",
    "nearest_true",
    "pick_object",
    "remove_specks",
    "select_objects",
]
