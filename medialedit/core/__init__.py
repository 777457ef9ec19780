"""The geometric core of medialedit: image -> mask -> figure -> skeleton -> deformation -> rendering.

Coordinates everywhere: x = column, y = row, pixel centres at integers. Angles in degrees,
positive = counter-clockwise as seen on screen (where y grows downwards).
This package never imports Qt.
"""

from medialedit.core.errors import (
    DeformationError,
    FigureError,
    ImageError,
    MedialEditError,
    SessionError,
    SkeletonError,
)

__all__ = [
    "DeformationError",
    "FigureError",
    "ImageError",
    "MedialEditError",
    "SessionError",
    "SkeletonError",
]
