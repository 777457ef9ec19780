"""Mask builders and independent oracles shared by the boundary tests (no code of the package under test)."""

from __future__ import annotations

import numpy as np
import shapely
from scipy import ndimage
from skimage.measure import find_contours

EIGHT = np.ones((3, 3), dtype=bool)


def centres(shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """x (column) and y (row) of every pixel centre, as (H, W) float arrays."""
    ys, xs = np.mgrid[: shape[0], : shape[1]]
    return xs.astype(float), ys.astype(float)


def ellipse_mask(shape, cx, cy, a, b, angle_deg=0.0) -> np.ndarray:
    """Pixels whose centres lie in the open ellipse: a digitally convex set by construction."""
    xs, ys = centres(shape)
    t = np.deg2rad(angle_deg)
    u = (xs - cx) * np.cos(t) + (ys - cy) * np.sin(t)
    v = -(xs - cx) * np.sin(t) + (ys - cy) * np.cos(t)
    return (u / a) ** 2 + (v / b) ** 2 < 1.0


def rectangle_mask(shape, cx, cy, half_w, half_h, angle_deg) -> np.ndarray:
    """Pixels whose centres lie in the closed rotated rectangle: digitally convex by construction."""
    xs, ys = centres(shape)
    t = np.deg2rad(angle_deg)
    u = (xs - cx) * np.cos(t) + (ys - cy) * np.sin(t)
    v = -(xs - cx) * np.sin(t) + (ys - cy) * np.cos(t)
    return (np.abs(u) <= half_w) & (np.abs(v) <= half_h)


def polygon_mask(shape, polygons) -> np.ndarray:
    """Pixels whose centres lie inside (closed) any of the shapely polygons."""
    xs, ys = centres(shape)
    geom = shapely.union_all(polygons)
    return shapely.intersects_xy(geom, xs.ravel(), ys.ravel()).reshape(shape)


def letter_masks(size: int = 48) -> dict[str, np.ndarray]:
    """Block letters drawn from polygons (no fonts): A, B, O, P, R with holes, and e-like shapes."""
    s = size / 48.0

    def poly(pts, holes=()):
        return shapely.Polygon([(x * s, y * s) for x, y in pts], [[(x * s, y * s) for x, y in h] for h in holes])

    shape = (size, size)
    letters = {
        "O": [poly([(8, 6), (40, 6), (40, 42), (8, 42)], [[(16, 14), (32, 14), (32, 34), (16, 34)]])],
        "A": [poly([(24, 4), (42, 44), (33, 44), (29, 34), (19, 34), (15, 44), (6, 44)],
                   [[(24, 15), (27.5, 27), (20.5, 27)]])],
        "B": [poly([(8, 4), (32, 4), (38, 10), (38, 20), (34, 24), (40, 30), (40, 40), (34, 44), (8, 44)],
                   [[(15, 10), (29, 10), (31, 13), (31, 18), (29, 20), (15, 20)],
                    [(15, 28), (31, 28), (33, 31), (33, 36), (31, 38), (15, 38)]])],
        "P": [poly([(8, 4), (34, 4), (40, 10), (40, 22), (34, 28), (16, 28), (16, 44), (8, 44)],
                   [[(16, 11), (31, 11), (33, 14), (33, 18), (31, 21), (16, 21)]])],
        "Q": [poly([(10, 4), (38, 4), (44, 10), (44, 38), (38, 44), (10, 44), (4, 38), (4, 10)],
                   [[(13, 12), (35, 12), (36, 36), (12, 36)]]),
              poly([(30, 30), (36, 28), (46, 46), (40, 47)])],
    }
    return {k: polygon_mask(shape, v) for k, v in letters.items()}


def contour_length(mask: np.ndarray) -> float:
    """Length of the marching-squares contours at 0.5 with the figure 8-connected (padded, so all close)."""
    contours = find_contours(np.pad(mask, 1).astype(float), 0.5, fully_connected="high")
    return float(sum(np.hypot(*np.diff(c, axis=0).T).sum() for c in contours))


def components8(mask: np.ndarray) -> int:
    return int(ndimage.label(mask, structure=EIGHT)[1])


def holes4(mask: np.ndarray) -> int:
    """4-connected background components that do not touch the image border."""
    labels, n = ndimage.label(~mask)
    border = np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]])
    return n - len(set(border.tolist()) - {0})


def remove_checkerboards(small: np.ndarray) -> np.ndarray:
    """Fill one background pixel of every 2 x 2 checkerboard square until none is left (then 8- and
    4-connectivity of the figure agree)."""
    m = small.copy()
    while True:
        a, b, c, d = m[:-1, :-1], m[:-1, 1:], m[1:, :-1], m[1:, 1:]
        main = a & d & ~b & ~c
        anti = b & c & ~a & ~d
        if main.any():
            r, q = np.argwhere(main)[0]
            m[r, q + 1] = True
        elif anti.any():
            r, q = np.argwhere(anti)[0]
            m[r, q] = True
        else:
            return m


def clean_mask(small: np.ndarray, factor: int) -> np.ndarray:
    """A mask with no zero-width parts: ``small`` without checkerboards, upsampled by ``factor`` >= 2."""
    m = remove_checkerboards(np.asarray(small, dtype=bool))
    return np.repeat(np.repeat(m, factor, axis=0), factor, axis=1)


def _collinear(pts: np.ndarray) -> bool:
    return len(pts) < 3 or np.linalg.matrix_rank(pts - pts[0]) < 2


def topology_oracle(mask: np.ndarray) -> tuple[int, int, int, int]:
    """(components, holes, dropped, filled) that the minimal-perimeter figure of any mask must have:
    8-connected figure components and 4-connected background components off the border, those whose
    pixel centres all lie on one line (a pixel, a straight one-pixel line) having zero width, so that
    they count as dropped (figure) or filled (background) pixels instead."""
    labels, n = ndimage.label(mask, structure=EIGHT)
    components = dropped = 0
    for i in range(1, n + 1):
        pts = np.argwhere(labels == i)
        if _collinear(pts):
            dropped += len(pts)
        else:
            components += 1
    labels, n = ndimage.label(~mask)
    border = set(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]]).tolist())
    holes = filled = 0
    for i in range(1, n + 1):
        if i in border:
            continue
        pts = np.argwhere(labels == i)
        if _collinear(pts):
            filled += len(pts)
        else:
            holes += 1
    return components, holes, dropped, filled
