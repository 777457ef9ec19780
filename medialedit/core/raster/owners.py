"""Which outer loop each hole loop of a traced figure belongs to (pure path and uncertified loops).

Private to :mod:`medialedit.core.raster.boundary`. Loops are (m, 2) int64 arrays of lattice points (x, y) in
image coordinates; black and white points are flat indices into the padded mask.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import Polygon

#: A ring's (m, 2) vertices, a black point of the component it belongs to and a white point of its corridor.
Loop = tuple[np.ndarray, int, int]


def owners_by_white_points(shells: list[Loop], holes: list[Loop], wp: int) -> list[int] | None:
    """The outer loop each hole belongs to, when every corridor gave one loop at most.

    A white point of a hole's corridor lies in the hole's component of the background, so it is strictly
    inside the outer loop of the hole's figure component and of every component around that one, and inside
    no other outer loop (the shortest path of a corridor leaves its white points outside or on it, and the
    components inside the hole are ringed by corridors of that same background component). The hole's own
    component is the smallest of those around it.

    Parameters
    ----------
    shells, holes : list of Loop
        The outer loops and the hole loops.
    wp : int
        Row length of the padded mask (the white points are flat indices into it).

    Returns
    -------
    list of int or None
        For each hole, the index of its outer loop; None when some hole is in no outer loop (then
        :func:`owners_by_labels` decides).
    """
    outer = shapely.polygons(shapely.linearrings(
        np.concatenate([loop for loop, _, _ in shells]).astype(np.float64),
        indices=np.repeat(np.arange(len(shells)), [len(loop) for loop, _, _ in shells]),
    ))
    ys, xs = np.divmod(np.array([w for _, _, w in holes], dtype=np.int64), wp)
    points = shapely.points(xs.astype(np.float64) - 1.0, ys.astype(np.float64) - 1.0)
    hole_idx, shell_idx = shapely.STRtree(outer).query(points, predicate="within")
    if len(np.unique(hole_idx)) < len(holes):
        return None
    order = np.lexsort((shapely.area(outer)[shell_idx], hole_idx))
    first = np.concatenate(([True], hole_idx[order][1:] != hole_idx[order][:-1]))
    return shell_idx[order][first].tolist()


def owners_by_labels(shells: list[Loop], holes: list[Loop], padded: np.ndarray) -> list[int]:
    """The outer loop each hole belongs to, through the 8-connected labels of the figure.

    A hole belongs to the component of the black point of its corridor; within a component with several outer
    loops (its path touched itself), to the smallest one that contains it.

    Parameters
    ----------
    shells, holes : list of Loop
        The outer loops and the hole loops.
    padded : numpy.ndarray
        (H + 2, W + 2) uint8 mask, 1 = black, with one background pixel all round.

    Returns
    -------
    list of int
        For each hole, the index of its outer loop, or -1 when none was found.
    """
    from scipy import ndimage  # imported when used: it costs a tenth of a second
    labels = ndimage.label(padded, structure=np.ones((3, 3), dtype=bool))[0].ravel()
    by_component: dict[int, list[int]] = {}
    for i, (_, point, _) in enumerate(shells):
        by_component.setdefault(int(labels[point]), []).append(i)
    owners = []
    for loop, point, _ in holes:
        candidates = by_component.get(int(labels[point]), [])
        if len(candidates) == 1:
            owners.append(candidates[0])
        elif candidates:
            owners.append(smallest_container(loop, [shells[i][0] for i in candidates], candidates))
        else:
            owners.append(-1)
    return owners


def smallest_container(loop: np.ndarray, outers: list[np.ndarray], ids: list[int]) -> int:
    """The id of the smallest of the outer loops that covers the loop (the first id when none does).

    Parameters
    ----------
    loop : (m, 2) array
        A hole loop.
    outers : list of (k, 2) arrays
        Candidate outer loops.
    ids : list of int
        Their ids.

    Returns
    -------
    int
        The chosen id.
    """
    hole = Polygon(loop)
    best, best_area = ids[0], np.inf
    for outer, i in zip(outers, ids, strict=True):
        poly = Polygon(outer)
        if poly.area < best_area and poly.covers(hole):
            best, best_area = i, poly.area
    return best
