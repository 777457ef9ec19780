"""Raster to polygon: the minimal-perimeter boundary of a figure mask (docs/method.md, step 1).

Pixel centres are the lattice points (x = column, y = row); black = figure (mask True), white = background.
The lattice is triangulated with the diagonal rule of docs/method.md (figure 8-connected, background
4-connected, see :mod:`medialedit.core.raster.lattice`); the two-coloured triangles form one closed corridor per
ring, and in each corridor the closed polyline of minimal length is found by a funnel (string-pulling) pass
that starts and ends at the corridor's extreme point (its topmost, then leftmost black point for an outer
ring, white point for a hole), which is always a vertex of the minimal-perimeter polygon. The vertices are
lattice points, so the figure has integer coordinates.

Parts of zero width make the shortest path run along itself; those stretches are cut off and their pixels
counted in :attr:`Boundary.dropped_pixels`. In the minimal-perimeter polygon these are the 8-connected
components whose pixel centres lie on one line: isolated pixels and free straight one-pixel lines
(horizontal, vertical or diagonal). A one-pixel line or a diagonal link *attached* to a blob keeps a thin
sliver of area, because the white points beside its root are concave vertices of the polygon (two squares
touching at a corner are joined by a neck of width sqrt(2) through the two white corner points). Should a
path touch itself at a point, it is split there into separate rings. Likewise the background components
off the border whose centres lie on one line (a one-pixel pinhole, a straight one-pixel crack) have no
area: they end up inside the figure and are counted in :attr:`Boundary.filled_pixels`. (The tests check
these counts against scipy's labels on random masks.)

A figure keeps at most :data:`MAX_HOLES` holes (background components off the border, 4-connected). Beyond that
the mask is a texture rather than a shape (a sponge, a mesh, noise): every hole costs a ring to trace and sites
for the skeleton, and 10^5 tiny holes took 47 s and 3 GB. So the holes are ranked by their pixel count and all
but the largest :data:`MAX_HOLES` are filled before tracing (ties: the first in reading order stays); their
pixels are counted in :attr:`Boundary.filled_pixels` and their number in :attr:`Boundary.holes_filled`.

Validity: a hole goes to the smallest outer loop that strictly holds a white point of its corridor (that point
lies in the hole's component of the background, which no shortest path of another component's corridor
encloses). When no lattice point lies on two loops or twice on one and no corridor gave two loops (the native
core checks every lattice point of every side), the polygons are valid as they are and GEOS's validity test is
skipped: each loop is a simple ring (a shortest path can meet itself only at lattice points, where its
corridor pinches), every hole lies inside its outer loop and touches nothing, and outer loops meet nowhere, so
no interior is cut and no two polygons overlap (the tests compare with GEOS on random masks). Otherwise
GEOS tests each polygon and a shapely overlay repairs what touches along a segment.

Cost: one pass over the mask finds the two-coloured horizontal edges (one per ring at least); the walk, the
funnel and the loops then touch only the corridors, so they grow with the boundary length, not the area. On the
native core all of it is one call (:func:`~medialedit.core.raster.traced.trace_mask`), which in the common case
(certified loops, at most :data:`MAX_HOLES` holes, nothing of zero width lost beside a loop) also writes the
figure as WKB for GEOS to read in one go; otherwise it hands its corridors and loops to the steps above.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon

from medialedit import _native
from medialedit.core.errors import FigureError
from medialedit.core.raster import lattice as _lattice
from medialedit.core.raster.owners import Loop, owners_by_labels, owners_by_white_points
from medialedit.core.raster.traced import QuickFigure, TracedLoops, trace_mask, traced_loops
from medialedit.core.shape import Figure, clean_ring, polygonal_part

#: The most holes a traced figure keeps; the smallest beyond these are filled (see the module docstring).
MAX_HOLES = 1000


@dataclass(frozen=True)
class Boundary:
    """The traced figure of a mask.

    Parameters
    ----------
    figure : Polygon or MultiPolygon
        Valid, integer vertices in image coordinates, exteriors counter-clockwise and holes clockwise in
        (x, y) numbers, no repeated or collinear vertices.
    dropped_pixels : int
        Figure pixels whose centres the figure does not cover: those of zero-width parts.
    components : int
        Polygons of the figure.
    holes : int
        Holes of the figure, over all its polygons.
    filled_pixels : int, default 0
        Background pixels whose centres lie inside the figure: those of zero-width background parts (a
        one-pixel pinhole, a straight one-pixel crack), which no valid polygon can leave out, and those of the
        holes filled beyond :data:`MAX_HOLES`.
    holes_filled : int, default 0
        Holes filled because the mask had more than :data:`MAX_HOLES` (the smallest ones).
    """

    figure: Figure
    dropped_pixels: int
    components: int
    holes: int
    filled_pixels: int = 0
    holes_filled: int = 0

    @property
    def vertex_count(self) -> int:
        """Vertices over all rings (the closing repeat not counted)."""
        return int(sum(len(r.coords) - 1 for p in shapely.get_parts(self.figure) for r in _rings(p)))


def trace_boundary(mask: np.ndarray, *, max_holes: int = MAX_HOLES) -> Boundary:
    """The minimal-perimeter polygon of a figure mask (docs/method.md, step 1).

    Parameters
    ----------
    mask : ndarray (H, W) bool
        True = figure.
    max_holes : int, default MAX_HOLES
        The most holes kept: of more, the smallest are filled first (see the module docstring).

    Returns
    -------
    Boundary
        The figure (integer vertices) and the pixel counts of the parts of zero width it drops or fills.

    Raises
    ------
    FigureError
        When the mask is not two-dimensional, or when nothing of non-zero width is left (an empty mask, or
        only isolated pixels and thin lines).

    References
    ----------
    .. [1] L. M. Mestetskii, "Continuous morphology of binary images: figures, skeletons, circulars",
       Fizmatlit, 2009 (in Russian): the minimal-perimeter polygon in the boundary corridor of a binary image.
    .. [2] D. T. Lee and F. P. Preparata, "Euclidean shortest paths in the presence of rectilinear barriers",
       Networks 14(3), 1984; J. Hershberger and J. Snoeyink, "Computing minimum length paths of a given
       homotopy class", Computational Geometry 4(2), 1994: the funnel algorithm used in each corridor.
    """
    arr = np.asarray(mask)
    if arr.ndim != 2:
        raise FigureError(f"a figure mask must be two-dimensional, not of shape {arr.shape}")
    max_holes = max(0, int(max_holes))
    pixels = np.ascontiguousarray(arr.astype(bool, copy=False)).view(np.uint8)
    native = trace_mask(pixels, max_holes)
    if isinstance(native, QuickFigure):  # the common case: the certified loops alone make the figure
        return Boundary(
            figure=native.figure, dropped_pixels=native.dropped, components=native.components, holes=native.holes,
            filled_pixels=native.filled,
        )
    if native is None:
        return _stepwise_boundary(pixels, *_lattice.mask_corridor_table(pixels), None, max_holes)
    return _stepwise_boundary(pixels, *native, max_holes)


def _stepwise_boundary(
    pixels: np.ndarray, bflat: np.ndarray, wflat: np.ndarray, table: np.ndarray, traced: TracedLoops | None,
    max_holes: int,
) -> Boundary:
    """:func:`trace_boundary` step by step, from the mask's corridors (and their loops, when traced): holes
    filled beyond ``max_holes``, loops assembled into polygons, and the pixels lost counted exactly."""
    wp = pixels.shape[1] + 2
    holes_filled = hole_pixels = 0
    padded = None  # the padded copy of the mask, made only when holes are filled or labels are needed
    if np.count_nonzero(table[:, 2] == 0) > max_holes:
        padded = _lattice.pad(pixels)
        holes_filled, hole_pixels = _fill_smallest_holes(padded, max_holes)
        (bflat, wflat, table), traced = _lattice.corridor_table(padded), None
    traced, partial, dropped_whole, filled_whole = _corridor_rings(bflat, wflat, wp, table, traced)
    if not (traced.sign > 0).any():
        raise FigureError(
            "the figure has no part of non-zero width (only isolated pixels or one-pixel lines); "
            "upsample the image to keep thin parts"
        )
    if traced.owner is not None:
        figure, repaired = traced.figure(), False
        components, holes = int(np.count_nonzero(traced.sign > 0)), int(np.count_nonzero(traced.sign < 0))
    else:
        shells, hole_loops, split = _loops(traced, table, wflat)
        figure, repaired = _assemble(shells, hole_loops, _lattice.pad(pixels) if padded is None else padded,
                                     split=split)
        parts = shapely.get_parts(figure)
        components, holes = len(parts), int(shapely.get_num_interior_rings(parts).sum())
    if repaired:
        # An overlay joined or cut rings: count over every corridor point.
        dropped, filled = _count_exact(figure, bflat, wflat, [(0, len(bflat), None)], wp)
    else:
        dropped, filled = _count_exact(figure, bflat, wflat, partial, wp)
        dropped += _count_unique(bflat, dropped_whole)
        filled += _count_unique(wflat, filled_whole)
    return Boundary(
        figure=figure,
        dropped_pixels=dropped,
        components=components,
        holes=holes,
        filled_pixels=filled + hole_pixels,
        holes_filled=holes_filled,
    )


def _fill_smallest_holes(padded: np.ndarray, keep: int) -> tuple[int, int]:
    """Fill, in place, all but the ``keep`` largest holes of the padded mask (4-connected background components
    off the border; ties: the first in reading order stays); (holes filled, pixels filled)."""
    from scipy import ndimage  # imported when used: it costs a tenth of a second
    labels, n = ndimage.label(padded == 0)
    sizes = np.bincount(labels.ravel(), minlength=n + 1)
    ids = np.arange(1, n + 1)
    ids = ids[ids != labels[0, 0]]  # the padding joins everything on the border into one component
    order = ids[np.lexsort((ids, -sizes[ids]))]
    fill = np.zeros(n + 1, dtype=bool)
    fill[order[keep:]] = True
    padded[fill[labels]] = 1
    return int(len(order) - min(keep, len(order))), int(sizes[fill].sum())




def _corridor_rings(
    bflat: np.ndarray, wflat: np.ndarray, wp: int, table: np.ndarray, traced: TracedLoops | None = None
) -> tuple[TracedLoops, list[tuple[int, int, list]], tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """The shortest closed path of every corridor, as loops of area (:class:`TracedLoops`; ``traced`` when
    given), and (portal ranges of corridors that lost something and where, (starts, ends) of the portal ranges
    of outer corridors without any area, the same of hole corridors without any area)."""
    first, end, outer = table[:, 0], table[:, 1], table[:, 2] != 0
    if traced is None:
        wy, wx = np.divmod(wflat[first], wp)
        white = np.empty((len(table), 2), dtype=np.int64)
        white[:, 0], white[:, 1] = wx - 1, wy - 1
        traced = traced_loops(_lattice.closed_paths(bflat, wflat, wp, table), white)
    k = len(table)
    # Nothing of area: a zero-width component (all its pixels dropped) or a zero-width hole (all filled).
    empty = np.bincount(traced.path, minlength=k) == 0
    dropped_whole = (first[empty & outer], end[empty & outer])
    filled_whole = (first[empty & ~outer], end[empty & ~outer])
    partial: list[tuple[int, int, list]] = []
    keep = ~empty[traced.box_path]
    if keep.any():
        box_path, boxes = traced.box_path[keep], traced.boxes[keep].tolist()
        cuts = np.flatnonzero(np.diff(box_path)) + 1
        starts = np.concatenate(([0], cuts)).tolist()
        stops = np.concatenate((cuts, [len(box_path)])).tolist()
        for a, b, c in zip(starts, stops, box_path[starts].tolist(), strict=True):
            partial.append((int(first[c]), int(end[c]), [tuple(x) for x in boxes[a:b]]))
    return traced, partial, dropped_whole, filled_whole


def _loops(traced: TracedLoops, table: np.ndarray, wflat: np.ndarray) -> tuple[list[Loop], list[Loop], bool]:
    """(outer loops, hole loops, whether some corridor gave more than one loop), each loop with the black point
    of its corridor and a white one."""
    shells: list[Loop] = []
    holes: list[Loop] = []
    for i, (c, sign) in enumerate(zip(traced.path.tolist(), traced.sign.tolist(), strict=True)):
        (shells if sign > 0 else holes).append((traced.loop(i), int(table[c, 3]), int(wflat[table[c, 0]])))
    split = bool(np.any(np.diff(traced.path) == 0))
    return shells, holes, split


def _assemble(
    shells: list[Loop],
    holes: list[Loop],
    padded: np.ndarray,
    *,
    split: bool,
) -> tuple[Figure, bool]:
    """Polygons from outer loops (counter-clockwise) and hole loops (clockwise), and whether a shapely
    overlay had to repair them.

    A hole belongs to the 8-connected component of the black points on its corridor; within a component
    with several outer loops (it touches itself at a point), to the smallest one that contains it.

    """
    members: list[list[np.ndarray]] = [[] for _ in shells]
    if holes and len(shells) == 1:
        members[0] = [loop for loop, _, _ in holes]
    elif holes:
        owners = None if split else owners_by_white_points(shells, holes, padded.shape[1])
        if owners is None:
            owners = owners_by_labels(shells, holes, padded)
        for (loop, _, _), owner in zip(holes, owners, strict=True):
            if owner >= 0:
                members[owner].append(loop)
    polys = _polygons(shells, members)
    repaired = False
    parts = []
    for i, valid in enumerate(shapely.is_valid(polys).tolist()):
        if valid:
            parts.append(polys[i])
            continue
        # A hole touching its outer ring or another hole along a segment (a zero-width link):
        # the difference cuts the figure there.
        outer = Polygon(shells[i][0])
        fixed = outer.difference(shapely.union_all([Polygon(hl) for hl in members[i]]))
        parts.extend(p for p in shapely.get_parts(polygonal_part(fixed)) if not p.is_empty)
        repaired = True
    result: Figure = parts[0] if len(parts) == 1 else shapely.multipolygons(parts)
    if not result.is_valid:
        result = shapely.union_all(parts)
        repaired = True
    if repaired:
        result = _tidy(result)
    return result, repaired


def _polygons(shells: list[Loop], members: list[list[np.ndarray]]) -> np.ndarray:
    """All polygons (shell, its holes) at once, as an array of shapely Polygons."""
    rings: list[np.ndarray] = []
    owner: list[int] = []
    for i, ((shell, _, _), member) in enumerate(zip(shells, members, strict=True)):
        rings.append(shell)
        rings.extend(member)
        owner.extend([i] * (1 + len(member)))
    sizes = [len(r) for r in rings]
    ring_geoms = shapely.linearrings(
        np.concatenate(rings).astype(np.float64), indices=np.repeat(np.arange(len(rings)), sizes)
    )
    return shapely.polygons(ring_geoms, indices=np.asarray(owner, dtype=np.int64))


def _tidy(geom: Figure) -> Figure:
    """Orientation and collinear vertices after a shapely overlay (the vertices stay lattice points)."""
    parts = []
    for part in shapely.get_parts(polygonal_part(geom)):
        if part.is_empty:
            continue
        ext = _clean_coords(part.exterior.coords)
        if len(ext) < 3:
            continue
        ints = [r for r in (_clean_coords(i.coords) for i in part.interiors) if len(r) >= 3]
        parts.append(Polygon(ext, ints))
    if not parts:
        raise FigureError("the figure has no part of non-zero width; upsample the image to keep thin parts")
    out = parts[0] if len(parts) == 1 else MultiPolygon(parts)
    return shapely.orient_polygons(out)


def _clean_coords(coords) -> np.ndarray:
    """A ring of an overlay's output back on the lattice: rounded to integers, then cleaned."""
    return clean_ring(np.rint(np.asarray(coords)[:-1, :2]).astype(np.int64))


def _count_exact(
    figure: Figure, bflat: np.ndarray, wflat: np.ndarray, ranges: Sequence[tuple[int, int, list | None]], wp: int
) -> tuple[int, int]:
    """(black points the closed figure does not cover, white points inside its open interior) among the
    points of the portals in ``ranges`` that lie in the range's boxes (all of them for ``None``).

    Points off every corridor need no check: a black one is a corner of an all-black triangle, which lies
    inside the figure, a white one of an all-white triangle outside. Nor do points of a corridor away from
    the places where its path lost something of zero width."""
    if not ranges:
        return 0, 0
    bxs, bys = _unique_xy(_gather(bflat, ranges, wp), wp)
    wxs, wys = _unique_xy(_gather(wflat, ranges, wp), wp)
    if len(bxs) + len(wxs) > 256:  # preparing (an index of the rings) pays off only for many points
        shapely.prepare(figure)
    dropped = len(bxs) - int(np.count_nonzero(shapely.intersects_xy(figure, bxs, bys)))
    filled = int(np.count_nonzero(shapely.contains_xy(figure, wxs, wys)))
    return dropped, filled


def _gather(flat: np.ndarray, ranges: Sequence[tuple[int, int, list | None]], wp: int) -> np.ndarray:
    """The flat points of the ranges, each limited to its boxes (image coordinates, closed)."""
    chunks = []
    for first, end, boxes in ranges:
        pts = flat[first:end]
        if boxes is not None and len(boxes) <= 64:
            ys, xs = np.divmod(pts, wp)
            xs = xs - 1
            ys = ys - 1
            keep = np.zeros(len(pts), dtype=bool)
            for x0, y0, x1, y1 in boxes:
                keep |= (xs >= x0) & (xs <= x1) & (ys >= y0) & (ys <= y1)
            pts = pts[keep]
        chunks.append(pts)
    return np.concatenate(chunks)


def _count_unique(flat: np.ndarray, ranges: tuple[np.ndarray, np.ndarray]) -> int:
    """Distinct points of ``flat`` over the portal ranges ``starts[i]:ends[i]``."""
    lo, hi = ranges
    if _native.core is not None:
        return int(_native.core.distinct(flat, lo, hi))
    sizes = hi - lo
    if not sizes.sum():
        return 0
    idx = np.arange(int(sizes.sum())) - np.repeat(np.cumsum(sizes) - sizes - lo, sizes)
    points = flat[idx]
    base = int(points.min())
    span = int(points.max()) - base + 1
    if span > 64 * len(points):  # scattered: sorting is cheaper than a bitmap of the span
        return int(len(np.unique(points)))
    marks = np.zeros(span, dtype=bool)
    marks[points - base] = True
    return int(np.count_nonzero(marks))


def _unique_xy(flat: np.ndarray, wp: int) -> tuple[np.ndarray, np.ndarray]:
    """Distinct padded flat points as image (x, y) float arrays."""
    ys, xs = np.divmod(np.unique(flat), wp)
    return xs.astype(float) - 1.0, ys.astype(float) - 1.0


def _rings(poly: Polygon) -> list:
    return [poly.exterior, *poly.interiors]
