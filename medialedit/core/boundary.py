"""Raster to polygon: the minimal-perimeter boundary of a figure mask (method.md, step 1).

Pixel centres are the lattice points (x = column, y = row); black = figure (mask True), white = background.
The lattice is triangulated with the diagonal rule of method.md (figure 8-connected, background
4-connected, see :mod:`medialedit.core._lattice`); the two-coloured triangles form one closed corridor per
ring, and in each corridor the closed polyline of minimal length is found by a funnel (string-pulling) pass
that starts and ends at the corridor's extreme point (its topmost, then leftmost black point for an outer
ring, white point for a hole), which is always a vertex of the minimal-perimeter polygon. The vertices are
lattice points, so the figure has integer coordinates.

Parts of zero width (an isolated pixel, a straight one-pixel line, a diagonal link between two blobs) make
the shortest path run along itself; those stretches are cut off, so a diagonal link separates two polygons,
and their pixels are counted in :attr:`Boundary.dropped_pixels`. Zero-width parts of the background (a
one-pixel pinhole, a straight one-pixel crack) collapse the same way; they end up inside the figure and are
counted in :attr:`Boundary.filled_pixels`.

Cost: numpy passes over the mask find the two-coloured horizontal edges (one per ring at least); the Python
walk and funnel then touch only the corridors, so they grow with the boundary length, not the area.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon

from medialedit.core import _lattice
from medialedit.core.errors import FigureError

Figure = Polygon | MultiPolygon


@dataclass(frozen=True)
class Boundary:
    """The traced figure of a mask.

    Attributes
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
    filled_pixels : int
        Background pixels whose centres lie inside the figure: those of zero-width background parts (a
        one-pixel pinhole, a straight one-pixel crack), which no valid polygon can leave out.
    """

    figure: Figure
    dropped_pixels: int
    components: int
    holes: int
    filled_pixels: int = 0

    @property
    def vertex_count(self) -> int:
        """Vertices over all rings (the closing repeat not counted)."""
        return int(sum(len(r.coords) - 1 for p in shapely.get_parts(self.figure) for r in _rings(p)))


def trace_boundary(mask: np.ndarray) -> Boundary:
    """The minimal-perimeter polygon of a figure mask (H, W), True = figure.

    Raises :class:`FigureError` when the mask is not two-dimensional, or when nothing of non-zero width is
    left (an empty mask, or only isolated pixels and thin lines).
    """
    arr = np.asarray(mask)
    if arr.ndim != 2:
        raise FigureError(f"a figure mask must be two-dimensional, not of shape {arr.shape}")
    h, w = arr.shape
    wp = w + 2
    padded = np.zeros((h + 2, wp), dtype=np.uint8)
    padded[1:-1, 1:-1] = arr.astype(bool, copy=False)
    pix = padded.tobytes()

    shells: list[list[tuple[int, int]]] = []
    holes: list[list[tuple[int, int]]] = []
    black_points: list[np.ndarray] = []
    white_points: list[np.ndarray] = []
    seen: set[int] = set()
    # The first unseen two-coloured horizontal edge in raster order of each corridor ends, on its right,
    # at the corridor's extreme point: black for an outer ring, white for a hole.
    for s in _lattice.horizontal_portals(padded).tolist():
        if s in seen:
            continue
        outer = pix[s + 1] == 1
        b, wt = (s + 1, s) if outer else (s, s + 1)
        bs, ws = _lattice.walk_corridor(pix, wp, b, wt, seen)
        bflat = np.asarray(bs)
        wflat = np.asarray(ws)
        black_points.append(bflat)
        white_points.append(wflat)
        by, bx = np.divmod(bflat, wp)  # padded flat index -> padded (row, col); the shift comes later
        wy, wx = np.divmod(wflat, wp)
        path = _lattice.shortest_closed_path(bx.tolist(), by.tolist(), wx.tolist(), wy.tolist(), outer)
        path = [(x - 1, y - 1) for x, y in path]
        for loop in _lattice.split_loops(_lattice.clean_ring(path)):
            loop = _lattice.clean_ring(loop)
            if len(loop) < 3:
                continue
            area2 = _lattice.signed_area2(loop)
            if area2 > 0:
                shells.append(loop)
            elif area2 < 0:
                holes.append(loop)

    if not shells:
        raise FigureError(
            "the figure has no part of non-zero width (only isolated pixels or one-pixel lines); "
            "upsample the image to keep thin parts"
        )
    figure = _assemble(shells, holes)
    shapely.prepare(figure)
    xs, ys = _unique_points(black_points, wp)
    dropped = len(xs) - int(np.count_nonzero(shapely.intersects_xy(figure, xs, ys)))
    xs, ys = _unique_points(white_points, wp)
    filled = int(np.count_nonzero(shapely.contains_xy(figure, xs, ys)))
    parts = shapely.get_parts(figure)
    return Boundary(
        figure=figure,
        dropped_pixels=dropped,
        components=len(parts),
        holes=int(sum(len(p.interiors) for p in parts)),
        filled_pixels=filled,
    )


def _assemble(shells: list[list[tuple[int, int]]], holes: list[list[tuple[int, int]]]) -> Figure:
    """Polygons from outer loops (counter-clockwise) and hole loops (clockwise): each hole goes into the
    smallest outer loop containing it."""
    owner = np.zeros(len(holes), dtype=np.int64)
    if holes and len(shells) > 1:
        shell_polys = np.array([Polygon(s) for s in shells], dtype=object)
        hole_polys = np.array([Polygon(hl) for hl in holes], dtype=object)
        areas = shapely.area(shell_polys)
        hole_idx, shell_idx = shapely.STRtree(shell_polys).query(hole_polys, predicate="within")
        best = np.full(len(holes), np.inf)
        owner[:] = -1
        for hi, si in zip(hole_idx.tolist(), shell_idx.tolist(), strict=True):
            if areas[si] < best[hi]:
                best[hi] = areas[si]
                owner[hi] = si
    members: list[list[list[tuple[int, int]]]] = [[] for _ in shells]
    for hi, si in enumerate(owner.tolist()):
        if si >= 0:  # a hole outside every outer loop cannot arise from a corridor; ignore it if it did
            members[si].append(holes[hi])
    polys = [Polygon(shell, member) for shell, member in zip(shells, members, strict=True)]
    repaired = False
    for i, poly in enumerate(polys):
        if not poly.is_valid:
            # A hole touching its outer ring along a segment (a zero-width link closing a loop): the
            # difference cuts the loop there.
            outer = Polygon(shells[i])
            polys[i] = outer.difference(shapely.union_all([Polygon(hl) for hl in members[i]]))
            repaired = True
    parts = [p for poly in polys for p in shapely.get_parts(poly) if p.geom_type == "Polygon" and not p.is_empty]
    result: Figure = parts[0] if len(parts) == 1 else MultiPolygon(parts)
    if not result.is_valid:
        result = shapely.union_all(parts)
        repaired = True
    if repaired:
        result = _tidy(result)
    return result


def _tidy(geom: Figure) -> Figure:
    """Orientation and collinear vertices after a shapely overlay (the vertices stay lattice points)."""
    parts = []
    for part in shapely.get_parts(geom):
        if part.geom_type != "Polygon" or part.is_empty:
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


def _clean_coords(coords) -> list[tuple[int, int]]:
    ring = [(int(round(x)), int(round(y))) for x, y in list(coords)[:-1]]
    return _lattice.clean_ring(ring)


def _unique_points(chunks: list[np.ndarray], wp: int) -> tuple[np.ndarray, np.ndarray]:
    """The distinct corridor points of one colour as image (x, y) float arrays.

    Only corridor points can be dropped or filled: every other black point is a corner of an all-black
    triangle, which lies inside the figure, and every other white point one of an all-white triangle."""
    flat = np.unique(np.concatenate(chunks))
    ys, xs = np.divmod(flat, wp)
    return xs.astype(float) - 1.0, ys.astype(float) - 1.0


def _rings(poly: Polygon) -> list:
    return [poly.exterior, *poly.interiors]
