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

    def figure(self) -> shapely.Polygon | shapely.MultiPolygon:
        """The figure of certified loops, built by GEOS from the native core's WKB in one call.

        Returns
        -------
        shapely.Polygon or shapely.MultiPolygon
            A Polygon for one outer loop, else a MultiPolygon of the outer loops in loop order; each polygon has
            its holes in loop order.

        Raises
        ------
        ValueError
            When the loops are not certified (:attr:`owner` is None) or none is an outer loop.
        """
        if self.owner is None or _native.core is None:  # only the native core certifies loops
            raise ValueError("only certified loops make polygons as they are")
        return shapely.from_wkb(_native.core.polygon_wkb(self.points, self.offsets, self.sign, self.owner))

    def polygons(self) -> np.ndarray:
        """The polygons (outer loop, its holes) of certified loops: the parts of :meth:`figure`.

        Returns
        -------
        numpy.ndarray of shapely.Polygon
            One per outer loop, in loop order, each with its holes in loop order (none without an outer loop).
        """
        if self.owner is not None and not (self.sign > 0).any():
            return np.empty(0, dtype=object)
        return shapely.get_parts(self.figure())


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
        return _native_loops(_native.core.corridor_loops(*paths, white))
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


def _native_loops(found: tuple) -> TracedLoops:
    """TracedLoops from the native core's corridor_loops answer (certified only when every hole has an owner)."""
    pts, offsets, path, sign, boxes, box_path, certified, owner = found
    if not certified or (owner[sign < 0] < 0).any():
        owner = None
    return TracedLoops(pts, offsets, path, sign, boxes, box_path, owner)


@dataclass(frozen=True)
class QuickFigure:
    """The figure of a mask whose certified loops alone make it (see :func:`trace_mask`).

    Parameters
    ----------
    figure : shapely.Polygon or shapely.MultiPolygon
        The outer loops in loop order, each with the holes it owns.
    dropped, filled : int
        Black pixels of the corridors that gave no loop (dropped), white ones of hole corridors that gave none
        (filled).
    components, holes : int
        How many outer loops and hole loops the figure has.
    """

    figure: shapely.Polygon | shapely.MultiPolygon
    dropped: int
    filled: int
    components: int
    holes: int


def trace_mask(
    mask: np.ndarray, max_holes: int
) -> QuickFigure | tuple[np.ndarray, np.ndarray, np.ndarray, TracedLoops | None] | None:
    """The corridors, loops and, when they alone make it, the figure of a mask, in one native call.

    Parameters
    ----------
    mask : numpy.ndarray
        (H, W) uint8 mask, 1 = black, C-contiguous.
    max_holes : int
        The loops are traced only when at most this many corridors are holes (else the holes are filled first).

    Returns
    -------
    QuickFigure, tuple or None
        None on the pure path. A :class:`QuickFigure` when the loops are certified, every hole has an owner,
        some loop is an outer one, and no path that kept a loop lost pixels of zero width (those need exact
        counts against the figure). Otherwise ``(bs, ws, table, loops)``: the corridors as
        :func:`~medialedit.core.raster.lattice.mask_corridor_table` gives them and their :class:`TracedLoops`,
        or None for ``loops`` when more than ``max_holes`` corridors are holes.
    """
    if _native.core is None:
        return None
    bs, ws, table, found, quick = _native.core.trace_mask(mask, int(max_holes))
    if quick is not None:
        wkb, dropped, filled, outers, holes = quick
        return QuickFigure(shapely.from_wkb(wkb), dropped, filled, outers, holes)
    return bs, ws, table, None if found is None else _native_loops(found)
