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

    Parameters
    ----------
    angle_deg : float
        The angle in degrees, counter-clockwise on screen.

    Returns
    -------
    ndarray (2, 2)
        The rotation matrix in (x, y) numbers.
    """
    t = math.radians(angle_deg)
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, s], [-s, c]])


def rotate_points(points: np.ndarray, centre: tuple[float, float], angle_deg: float) -> np.ndarray:
    """Points turned by ``angle_deg`` (screen counter-clockwise) around ``centre``.

    Parameters
    ----------
    points : (..., 2) array
        The points (x, y) in pixels.
    centre : (float, float)
        The centre of the rotation.
    angle_deg : float
        The angle in degrees, counter-clockwise on screen.

    Returns
    -------
    (..., 2) array
        The turned points, as floats.
    """
    pts = np.asarray(points, dtype=float)
    c = np.asarray(centre, dtype=float)
    return (pts - c) @ rotation_matrix(angle_deg).T + c


def rotate_geometry(geom: BaseGeometry, centre: tuple[float, float], angle_deg: float) -> BaseGeometry:
    """A shapely geometry turned by ``angle_deg`` (screen counter-clockwise) around ``centre``.

    Parameters
    ----------
    geom : BaseGeometry
        Any shapely geometry.
    centre : (float, float)
        The centre of the rotation.
    angle_deg : float
        The angle in degrees, counter-clockwise on screen.

    Returns
    -------
    BaseGeometry
        The turned geometry, of the same type.
    """
    return shapely.transform(geom, lambda pts: rotate_points(pts, centre, angle_deg))


def disk_segments(radius: float, chord_error: float = 0.05) -> int:
    """How many sides a regular polygon inscribed in a circle needs to stay within ``chord_error`` of it.

    The largest distance of the circle from the polygon is the sagitta ``r (1 - cos(pi / n))``.

    Parameters
    ----------
    radius : float
        The circle's radius in pixels.
    chord_error : float, default 0.05
        The largest sagitta allowed, in pixels.

    Returns
    -------
    int
        The number of sides, at least 8.
    """
    if radius <= chord_error:
        return 8
    n = math.pi / math.acos(1.0 - chord_error / radius)
    return max(8, math.ceil(n))


def disk(centre: tuple[float, float], radius: float, chord_error: float = 0.05) -> Polygon:
    """The disk of ``radius`` around ``centre`` as an inscribed regular polygon with sagitta <= ``chord_error``.

    The polygon lies inside the true disk, so a disk inscribed in a figure stays inside it.

    Parameters
    ----------
    centre : (float, float)
        The disk's centre.
    radius : float
        Its radius in pixels.
    chord_error : float, default 0.05
        The largest sagitta allowed (see :func:`disk_segments`).

    Returns
    -------
    Polygon
        The inscribed regular polygon.
    """
    n = disk_segments(radius, chord_error)
    t = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    cx, cy = centre
    ring = np.column_stack([cx + radius * np.cos(t), cy + radius * np.sin(t)])
    return Polygon(ring)


def wrap_angle(angle_deg: float) -> float:
    """The same turn as ``angle_deg`` expressed in (-180, 180] degrees (360 becomes exactly 0).

    Parameters
    ----------
    angle_deg : float
        Any finite angle in degrees.

    Returns
    -------
    float
        The equivalent angle in the half-open interval (-180, 180].
    """
    a = math.fmod(float(angle_deg), 360.0)
    if a > 180.0:
        a -= 360.0
    elif a <= -180.0:
        a += 360.0
    return a


def project_on_segments(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The feet of points on segments a-b (row by row, broadcasting) and their parameters in [0, 1].

    Parameters
    ----------
    points : (..., 2) array
        Query points (x, y) in pixels.
    a, b : (..., 2) arrays
        Segment ends; a zero-length segment (a == b) projects everything onto ``a``.

    Returns
    -------
    feet : (..., 2) array
        The point of each segment nearest to its query point.
    t : (...,) array
        The feet's positions, 0 at ``a`` and 1 at ``b``.
    """
    p = np.asarray(points, dtype=float)
    a = np.asarray(a, dtype=float)
    ab = np.asarray(b, dtype=float) - a
    ll = np.sum(ab * ab, axis=-1)
    safe = np.where(ll > 0, ll, 1.0)
    t = np.where(ll > 0, np.sum((p - a) * ab, axis=-1) / safe, 0.0)
    t = np.clip(t, 0.0, 1.0)
    return a + t[..., None] * ab, t


def project_point(x: float, y: float, segments: np.ndarray) -> np.ndarray:
    """The feet of one point on a few segments, in scalar arithmetic: :func:`project_on_segments`'s numbers.

    The same IEEE operations in the same order as the array version (so the same feet, bit for bit), without
    numpy's cost per call, which dominates for the two or three sites of a skeleton point.

    Parameters
    ----------
    x, y : float
        The point, in pixels.
    segments : (k, 4) array
        Rows (x0, y0, x1, y1); a zero-length segment projects the point onto its end.

    Returns
    -------
    (k, 2) float64 array
        The foot on each segment.
    """
    out = np.empty((len(segments), 2))
    for i, (ax, ay, bx, by) in enumerate(np.asarray(segments, dtype=float).tolist()):
        dx, dy = bx - ax, by - ay
        # numpy's sums over the last axis start from 0.0: the same, down to the sign of a zero
        ll = 0.0 + dx * dx + dy * dy
        t = (0.0 + (x - ax) * dx + (y - ay) * dy) / ll if ll > 0 else 0.0
        t = min(max(t, 0.0), 1.0)
        out[i, 0], out[i, 1] = ax + t * dx, ay + t * dy
    return out


def point_segment_distance(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances from points to segments a-b (row by row, broadcasting; a point segment has a == b).

    Parameters
    ----------
    points, a, b : (..., 2) arrays
        Query points and segment ends in pixels.

    Returns
    -------
    (...,) array
        The Euclidean distance from each point to the nearest point of its segment.
    """
    feet, _ = project_on_segments(points, a, b)
    d = np.asarray(points, dtype=float) - feet
    return np.hypot(d[..., 0], d[..., 1])
