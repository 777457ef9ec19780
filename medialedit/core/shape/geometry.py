"""Small geometric helpers shared by the stages: rotations as seen on screen, and polygonal disks.

Coordinates are image coordinates (x = column, y = row, y grows downwards). A positive angle is
counter-clockwise *on screen*, so in (x, y) numbers it turns +x towards -y.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry


def rotation_matrix(angle_deg: float) -> np.ndarray:
    """The 2x2 matrix ``A`` with ``A @ (x, y)`` turned by ``angle_deg`` counter-clockwise on screen.

    With y pointing down, that is ``[[cos, sin], [-sin, cos]]``: +x goes to (cos, -sin), up the screen.
    """
    t = math.radians(angle_deg)
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, s], [-s, c]])


def rotate_points(points: np.ndarray, centre: tuple[float, float], angle_deg: float) -> np.ndarray:
    """Points (..., 2) turned by ``angle_deg`` (screen counter-clockwise) around ``centre``."""
    pts = np.asarray(points, dtype=float)
    c = np.asarray(centre, dtype=float)
    return (pts - c) @ rotation_matrix(angle_deg).T + c


def rotate_geometry(geom: BaseGeometry, centre: tuple[float, float], angle_deg: float) -> BaseGeometry:
    """A shapely geometry turned by ``angle_deg`` (screen counter-clockwise) around ``centre``."""
    return shapely.transform(geom, lambda pts: rotate_points(pts, centre, angle_deg))


def disk_segments(radius: float, chord_error: float = 0.05) -> int:
    """How many sides a regular polygon inscribed in a circle of ``radius`` needs so that no point of the
    circle is farther than ``chord_error`` from it (the sagitta ``r (1 - cos(pi / n))``)."""
    if radius <= chord_error:
        return 8
    n = math.pi / math.acos(1.0 - chord_error / radius)
    return max(8, math.ceil(n))


def disk(centre: tuple[float, float], radius: float, chord_error: float = 0.05) -> Polygon:
    """The disk of ``radius`` around ``centre`` as an inscribed regular polygon with sagitta <= ``chord_error``.

    The polygon lies inside the true disk, so a disk inscribed in a figure stays inside it.
    """
    n = disk_segments(radius, chord_error)
    t = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    cx, cy = centre
    ring = np.column_stack([cx + radius * np.cos(t), cy + radius * np.sin(t)])
    return Polygon(ring)
