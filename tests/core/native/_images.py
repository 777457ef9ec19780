"""The real images the native and pure paths are compared on: every example, and scikit-image's pictures."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = sorted((ROOT / "examples").glob("*.png"))
#: scikit-image's pictures: the horse's silhouette, and photos thresholded by the default mask.
PHOTOS = ("horse", "coins", "camera", "astronaut")


@cache
def image_mask(name: str) -> np.ndarray:
    """The figure mask of an example file (by path) or of a scikit-image picture (by name)."""
    from skimage import data

    from medialedit.core.raster import SourceImage, figure_mask, read_image

    if name == "horse":
        return ~data.horse().astype(bool)
    if name in PHOTOS:
        return figure_mask(SourceImage.from_array(getattr(data, name)()))
    return figure_mask(read_image(name))


IMAGES = [str(p) for p in EXAMPLES] + list(PHOTOS)
#: The same as pytest parameters, the astronaut (several seconds on the pure path) marked slow.
IMAGE_PARAMS = [pytest.param(n, marks=pytest.mark.slow) if n == "astronaut" else n for n in IMAGES]


def image_id(name: str) -> str:
    return Path(name).stem
