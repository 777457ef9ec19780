"""Shared figures and oracles of the deformation tests: a T-shaped figure, an independent screen rotation,
pixel grids offset from the lattice, and IoU helpers."""

from __future__ import annotations

import math

import numpy as np
import shapely

from medialedit.core.medial import build_skeleton
from medialedit.core.shape import figure_from_points


def t_shape(arm_half: int = 10, arm_end: int = 180, body: tuple[int, int, int, int] = (20, 20, 100, 100)):
    """A square body with a horizontal rectangular arm on its right side, centred at y = 60."""
    x0, y0, x1, y1 = body
    cy = (y0 + y1) // 2
    pts = [(x0, y0), (x1, y0), (x1, cy - arm_half), (arm_end, cy - arm_half), (arm_end, cy + arm_half),
           (x1, cy + arm_half), (x1, y1), (x0, y1)]
    return figure_from_points(pts)


def make_tee():
    """The T of :func:`t_shape` and its skeleton."""
    figure = t_shape()
    return figure, build_skeleton(figure)


def screen_rotate(points: np.ndarray, centre, angle_deg: float) -> np.ndarray:
    """Independent screen-CCW rotation: +x turns towards -y (up the screen) for a positive angle."""
    t = math.radians(angle_deg)
    d = np.asarray(points, float) - centre
    x = d[:, 0] * math.cos(t) + d[:, 1] * math.sin(t)
    y = -d[:, 0] * math.sin(t) + d[:, 1] * math.cos(t)
    return np.column_stack([x, y]) + centre


def grid(shape=(220, 260)):
    """Sample points of a pixel grid, offset from the lattice so that no sample falls on an integer line
    (the test figures have integer sides, and turned by 90 degrees they stay on them)."""
    ys, xs = np.mgrid[0 : shape[0], 0 : shape[1]]
    return xs + 0.3, ys + 0.15


def raster(geom, shape=(220, 260)):
    xs, ys = grid(shape)
    return shapely.contains_xy(geom, xs, ys)


def iou(a: np.ndarray, b: np.ndarray) -> float:
    return (a & b).sum() / max(1, (a | b).sum())


def geom_iou(a, b) -> float:
    return a.intersection(b).area / a.union(b).area




def polyline(a: np.ndarray, b: np.ndarray) -> shapely.MultiLineString:
    """The chords a[i] -> b[i] as one shapely geometry."""
    return shapely.MultiLineString([[tuple(u), tuple(v)] for u, v in zip(a, b, strict=True)])
