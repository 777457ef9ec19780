"""All loops of the corridors' paths as flat arrays, from the native core when it is in use, and the native
core's certificate that they make valid polygons as they are (docs/method.md, step 1).

Private to :mod:`medialedit.core.raster.boundary`. Points are integer lattice points (x, y) in image
coordinates.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

from medialedit import _native
from medialedit.core.raster.lattice import FlatPaths
from medialedit.core.raster.loops import CorridorLoops, corridor_loops


@dataclass(frozen=True)
class TracedLoops:
    """The loops of area of every corridor's path, flat, and the boxes of what each path lost.

    Parameters
    ----------
    points : (L, 2) int64 array
        The loops' vertices, loop after loop, in image coordinates.
    offsets : (N + 1,) int64 array
        Loop ``i`` is ``points[offsets[i]:offsets[i + 1]]``.
    path : (N,) int64 array
        The path (corridor) of each loop, non-decreasing.
    sign : (N,) int64 array
        +1 for an outer loop (counter-clockwise), -1 for a hole (clockwise).
    boxes : (B, 4) int64 array
        Boxes (x0, y0, x1, y1, closed) around whatever of zero width a path lost.
    box_path : (B,) int64 array
        The path of each box, non-decreasing.
    owner : (N,) int64 array or None
        Only when the loops are certified to make valid polygons as they are: for a hole, the outer loop it
        lies in, -1 for the outer loops. None otherwise.
    """

    points: np.ndarray
    offsets: np.ndarray
    path: np.ndarray
    sign: np.ndarray
    boxes: np.ndarray
    box_path: np.ndarray
    owner: np.ndarray | None

    def loop(self, i: int) -> np.ndarray:
        """One loop's vertices.

        Parameters
        ----------
        i : int
            The loop's index.

        Returns
        -------
        (m, 2) int64 array
            Its vertices (a view).
        """
        return self.points[self.offsets[i] : self.offsets[i + 1]]

    def per_path(self, n_paths: int) -> list[CorridorLoops]:
        """The loops as :func:`corridor_loops` gives them, path by path.

        Parameters
        ----------
        n_paths : int
            How many paths there were.

        Returns
        -------
        list of CorridorLoops
            For each path: its loops, their signs and its boxes.
        """
        out: list[CorridorLoops] = [([], [], []) for _ in range(n_paths)]
        for i, (k, sg) in enumerate(zip(self.path.tolist(), self.sign.tolist(), strict=True)):
            out[k][0].append(self.loop(i))
            out[k][1].append(sg)
        for k, box in zip(self.box_path.tolist(), self.boxes.tolist(), strict=True):
            out[k][2].append(tuple(box))
        return out

    def polygons(self) -> np.ndarray:
        """The polygons (outer loop, its holes) of certified loops.

        Returns
        -------
        numpy.ndarray of shapely.Polygon
            One per outer loop, in loop order, each with its holes in loop order.

        Raises
        ------
        ValueError
            When the loops are not certified (:attr:`owner` is None).
        """
        if self.owner is None or _native.core is None:  # only the native core certifies loops
            raise ValueError("only certified loops make polygons as they are")
        xy, ring_of, ring_poly = _native.core.polygon_rings(self.points, self.offsets, self.sign, self.owner)
        if len(ring_poly) == 1:  # one ring: no grouping to do
            return np.array([shapely.polygons(xy)], dtype=object)
        return shapely.polygons(shapely.linearrings(xy, indices=ring_of), indices=ring_poly)


def traced_loops(paths: list[list[tuple[int, int]]] | FlatPaths, white: np.ndarray) -> TracedLoops:
    """:func:`corridor_loops` of all paths, flat (natively on the native core), certified when they can.

    The loops are certified to make valid polygons as they are when no lattice point lies on two loops or twice
    on one (every point of every side counted), no path gave more than one loop, and the white point of every
    hole's path lies strictly inside some outer loop (its owner is the smallest such; see
    :mod:`medialedit.core.raster.boundary`). Only the native core
    certifies; on the pure path :attr:`TracedLoops.owner` is None.

    Parameters
    ----------
    paths : list of list of (int, int), or FlatPaths
        The closed shortest paths, as lists of (x, y) points or all at once as :data:`FlatPaths`.
    white : (K, 2) int64 array
        A white point of each path's corridor, (x, y) in image coordinates.

    Returns
    -------
    TracedLoops
        The loops and boxes of every path (the boxes of one path may come in another order than
        :func:`corridor_loops` gives them).
    """
    if _native.core is not None and isinstance(paths, tuple):
        pts, offsets, path, sign, boxes, box_path, certified, owner = _native.core.corridor_loops(*paths, white)
        if not certified or (owner[sign < 0] < 0).any():
            owner = None
        return TracedLoops(pts, offsets, path, sign, boxes, box_path, owner)
    found = corridor_loops(paths)
    loops = [q for ls, _, _ in found for q in ls]
    sizes = [len(q) for q in loops]
    return TracedLoops(
        points=np.concatenate(loops).astype(np.int64) if loops else np.zeros((0, 2), dtype=np.int64),
        offsets=np.concatenate(([0], np.cumsum(sizes))).astype(np.int64),
        path=np.repeat(np.arange(len(found)), [len(ls) for ls, _, _ in found]).astype(np.int64),
        sign=np.array([sg for _, ss, _ in found for sg in ss], dtype=np.int64),
        boxes=np.array([b for _, _, bs in found for b in bs], dtype=np.int64).reshape(-1, 4),
        box_path=np.repeat(np.arange(len(found)), [len(bs) for _, _, bs in found]).astype(np.int64),
        owner=None,
    )
