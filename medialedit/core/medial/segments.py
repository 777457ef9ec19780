"""Input of the Voronoi stage: a figure as integer segments, prepared and checked exactly.

See :mod:`medialedit.core.medial.voronoi` for the rules: integer figures go in as they are (scale 1), any other is
multiplied by ``2**SCALE_BITS`` (1024), rounded and made valid again with ``shapely.set_precision``; repeated and
collinear vertices are removed with exact integer tests, sides that another ring's vertex touches are split
there, and the segments are checked exactly (candidate pairs from a shapely ``STRtree``, orientation tests in
int64: exact since every coordinate stays below 2**30 in magnitude).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
import shapely.affinity

from medialedit.core.errors import FigureError, SkeletonError
from medialedit.core.shape import clean_ring

SCALE_BITS = 10
SCALE = float(2**SCALE_BITS)
MAX_SCALED = 2**30 - 1  # |scaled coordinate| limit: inside int32, and int64 cross products stay exact


@dataclass(frozen=True)
class SegmentInput:
    """The figure as checked integer segments.

    Attributes
    ----------
    figure : the figure in input units, exactly the polygon that went in (after rounding, when scaled).
    scale : 1.0 for an integer figure, ``SCALE`` otherwise; scaled = input units * scale.
    vertices : (n, 2) int64 scaled ring vertices, rings one after another.
    next : (n,) int64, index of the following vertex of the same ring (segment i = vertices[i] -> vertices[next[i]]).
    ring : (n,) int64 ring number of each vertex (in the order of ``figure_rings``: each exterior, then its holes).
    polygon : (n,) int64 number of the polygon (component) of each vertex.
    """

    figure: shapely.Polygon | shapely.MultiPolygon
    scale: float
    vertices: np.ndarray
    next: np.ndarray
    ring: np.ndarray
    polygon: np.ndarray

    @property
    def n(self) -> int:
        return len(self.vertices)

    def segments(self) -> tuple[np.ndarray, np.ndarray]:
        """(a, b): the (n, 2) int64 start and end points of the segments."""
        return self.vertices, self.vertices[self.next]

    def sites(self) -> np.ndarray:
        """(2n, 4) float64 scaled sites (x0, y0, x1, y1): segments first, then the point sites."""
        a, b = self.segments()
        seg = np.hstack([a, b])
        pts = np.hstack([a, a])
        return np.vstack([seg, pts]).astype(np.float64)


# ----------------------------------------------------------------------------------------------------------
# Input preparation


def _polygons(figure) -> list[shapely.Polygon]:
    if isinstance(figure, shapely.Polygon):
        return [] if figure.is_empty else [figure]
    if isinstance(figure, shapely.MultiPolygon):
        return [p for p in figure.geoms if not p.is_empty]
    if isinstance(figure, shapely.GeometryCollection):
        return [p for g in figure.geoms for p in _polygons(g)]
    raise FigureError(f"a figure must be a polygon, not a {figure.geom_type}")


def _ring_area2(xy: np.ndarray) -> int:
    """Twice the signed area of an integer ring (exact, Python ints)."""
    x = xy[:, 0].astype(object)
    y = xy[:, 1].astype(object)
    return int((x * np.roll(y, -1) - np.roll(x, -1) * y).sum())


def _from_integer_polygons(polys: list[shapely.Polygon], scale: float) -> SegmentInput:
    """Rings of integer-valued polygons (scaled units) -> SegmentInput; orientation fixed, rings cleaned."""
    verts: list[np.ndarray] = []
    nxt: list[np.ndarray] = []
    ring_ids: list[np.ndarray] = []
    poly_ids: list[np.ndarray] = []
    shapes: list[shapely.Polygon] = []
    start = 0
    ring_no = 0
    for poly in polys:
        rings = [np.asarray(poly.exterior.coords)] + [np.asarray(r.coords) for r in poly.interiors]
        out_rings = []
        for k, coords in enumerate(rings):
            xy = np.rint(coords[:-1, :2]).astype(np.int64)  # shapely rings repeat their first point at the end
            xy = clean_ring(xy)
            if len(xy) < 3:
                if k == 0:
                    break
                continue
            area2 = _ring_area2(xy)
            if area2 == 0:
                if k == 0:
                    break
                continue
            # exterior counter-clockwise (positive area), holes clockwise: the figure on the left of each side
            if (area2 > 0) != (k == 0):
                xy = xy[::-1]
            out_rings.append(xy)
        if not out_rings:
            continue
        for xy in out_rings:
            m = len(xy)
            verts.append(xy)
            nxt.append(start + (np.arange(m) + 1) % m)
            ring_ids.append(np.full(m, ring_no))
            poly_ids.append(np.full(m, len(shapes)))
            start += m
            ring_no += 1
        shapes.append(shapely.Polygon(out_rings[0] / scale, [r / scale for r in out_rings[1:]]))
    if not verts:
        raise FigureError("the figure has no area left after snapping it to the integer grid")
    figure = shapes[0] if len(shapes) == 1 else shapely.MultiPolygon(shapes)
    return SegmentInput(
        figure=figure,
        scale=scale,
        vertices=np.concatenate(verts),
        next=np.concatenate(nxt),
        ring=np.concatenate(ring_ids),
        polygon=np.concatenate(poly_ids),
    )


def _coords_of(polys: list[shapely.Polygon]) -> np.ndarray:
    return shapely.get_coordinates(shapely.MultiPolygon(polys)) if polys else np.zeros((0, 2))


def prepare_input(figure) -> SegmentInput:
    """The figure as checked integer segments (see the module docstring for the scaling rule).

    Parameters
    ----------
    figure : shapely Polygon or MultiPolygon, in pixels (x = column, y = row).

    Raises
    ------
    FigureError : empty, NaN/inf, or coordinates beyond the 32-bit range after scaling.
    SkeletonError : segments that still break Boost's input rules after the repair.
    """
    polys = _polygons(figure)
    if not polys:
        raise FigureError("the figure is empty")
    coords = _coords_of(polys)
    if not np.all(np.isfinite(coords)):
        raise FigureError("the figure has NaN or infinite coordinates")
    integer = bool(np.all(coords == np.rint(coords)))
    if integer and np.abs(coords).max(initial=0) <= MAX_SCALED and all(p.is_valid for p in polys):
        try:
            prepared = _split_at_touches(_from_integer_polygons(polys, 1.0))
            if not segment_problems(*prepared.segments()):
                return prepared
        except FigureError:
            pass
        # a broken integer figure: repair it once on the integer grid, as for the scaled path
        scale = 1.0
    else:
        scale = SCALE
    if np.abs(coords).max(initial=0) * scale > MAX_SCALED:
        limit = MAX_SCALED / scale
        raise FigureError(f"the figure's coordinates exceed {limit:.0f} px, too large for the skeleton")
    geom = shapely.MultiPolygon(polys) if len(polys) > 1 else polys[0]
    geom = shapely.affinity.scale(geom, scale, scale, origin=(0, 0)) if scale != 1.0 else geom
    if not geom.is_valid:
        geom = shapely.make_valid(geom)
    geom = shapely.set_precision(geom, 1.0)  # rounds to the grid and keeps the result valid
    prepared = _split_at_touches(_from_integer_polygons(_polygons(geom), scale))
    problems = segment_problems(*prepared.segments())
    if problems:
        raise SkeletonError(f"the figure's outline is broken even after repair ({problems[0]})")
    return prepared


# ----------------------------------------------------------------------------------------------------------
# Exact input checks


def _orient(ax, ay, bx, by, cx, cy) -> np.ndarray:
    """Sign of the orientation of (a, b, c), exact for int64 inputs below 2**30 in magnitude."""
    return np.sign((bx - ax) * (cy - ay) - (by - ay) * (cx - ax))


def _strictly_inside(ax, ay, bx, by, px, py, o) -> np.ndarray:
    """Point p (collinear with a-b when o == 0) lies strictly between a and b."""
    d1 = (px - ax) * (bx - ax) + (py - ay) * (by - ay)
    d2 = (px - bx) * (ax - bx) + (py - by) * (ay - by)
    return (o == 0) & (d1 > 0) & (d2 > 0)


def _pair_orientations(a: np.ndarray, b: np.ndarray):
    """Candidate pairs (i < j) of segments with overlapping bounding boxes and their four orientations."""
    boxes = shapely.box(
        np.minimum(a[:, 0], b[:, 0]), np.minimum(a[:, 1], b[:, 1]),
        np.maximum(a[:, 0], b[:, 0]), np.maximum(a[:, 1], b[:, 1]),
    )
    i, j = shapely.STRtree(boxes).query(boxes)
    keep = i < j
    i, j = i[keep], j[keep]
    ax, ay, bx, by = a[i, 0], a[i, 1], b[i, 0], b[i, 1]
    cx, cy, dx, dy = a[j, 0], a[j, 1], b[j, 0], b[j, 1]
    o1 = _orient(ax, ay, bx, by, cx, cy)
    o2 = _orient(ax, ay, bx, by, dx, dy)
    o3 = _orient(cx, cy, dx, dy, ax, ay)
    o4 = _orient(cx, cy, dx, dy, bx, by)
    return i, j, o1, o2, o3, o4


def _split_at_touches(inp: SegmentInput) -> SegmentInput:
    """Split sides where a vertex of another ring touches them (a hole touching the exterior at one point, as
    valid polygons allow): Boost wants segments to meet at shared endpoints only. The figure is unchanged."""
    a, b = inp.segments()
    i, j, o1, o2, o3, o4 = _pair_orientations(a, b)
    seg_parts: list[np.ndarray] = []
    pts_parts: list[np.ndarray] = []
    for s_idx, o, p in (
        (i, o1, a[j]), (i, o2, b[j]), (j, o3, a[i]), (j, o4, b[i])
    ):
        inside = _strictly_inside(a[s_idx, 0], a[s_idx, 1], b[s_idx, 0], b[s_idx, 1], p[:, 0], p[:, 1], o)
        seg_parts.append(s_idx[inside])
        pts_parts.append(p[inside])
    seg = np.concatenate(seg_parts)
    if not len(seg):
        return inp
    pts = np.concatenate(pts_parts)
    key, first = np.unique(np.column_stack([seg, pts]), axis=0, return_index=True)
    seg, pts = seg[first], pts[first]
    d = b[seg] - a[seg]
    t = ((pts - a[seg]) * d).sum(axis=1) / (d * d).sum(axis=1)
    n = inp.n
    order_key = np.concatenate([np.arange(n), seg])
    order_t = np.concatenate([np.full(n, -1.0), t])
    order = np.lexsort((order_t, order_key))
    verts = np.concatenate([inp.vertices, pts])[order]
    ring = np.concatenate([inp.ring, inp.ring[seg]])[order]
    polygon = np.concatenate([inp.polygon, inp.polygon[seg]])[order]
    idx = np.arange(len(verts))
    ring_start = np.concatenate([[True], ring[1:] != ring[:-1]])
    ring_end = np.concatenate([ring[1:] != ring[:-1], [True]])
    starts = np.maximum.accumulate(np.where(ring_start, idx, 0))
    nxt = np.where(ring_end, starts, idx + 1)
    return SegmentInput(figure=inp.figure, scale=inp.scale, vertices=verts, next=nxt, ring=ring, polygon=polygon)


def segment_problems(a: np.ndarray, b: np.ndarray, *, limit: int = 5) -> list[str]:
    """Exact checks of integer segments against Boost's input rules; an empty list means all is well.

    Parameters
    ----------
    a, b : (n, 2) integer start and end points (|coordinate| < 2**30).
    limit : at most this many problems are described.

    Returns
    -------
    Descriptions of problems: zero-length or duplicate segments, crossings, an endpoint inside another segment
    (a T junction or a collinear overlap). Segments sharing endpoints are fine, and so are parallel ones.
    """
    a = np.asarray(a, dtype=np.int64)
    b = np.asarray(b, dtype=np.int64)
    problems: list[str] = []
    if len(a) == 0:
        return ["no segments"]
    if np.abs(np.concatenate([a, b])).max() > MAX_SCALED:
        return ["coordinates beyond 2**30"]
    zero = np.flatnonzero(np.all(a == b, axis=1))
    for i in zero[:limit]:
        problems.append(f"zero-length segment at ({a[i, 0]}, {a[i, 1]})")
    lo = np.where((a[:, 0:1] < b[:, 0:1]) | ((a[:, 0:1] == b[:, 0:1]) & (a[:, 1:2] <= b[:, 1:2])), a, b)
    hi = np.where(lo == a, b, a)
    key = np.hstack([lo, hi])
    _, first, counts = np.unique(key, axis=0, return_index=True, return_counts=True)
    for i in first[counts > 1][:limit]:
        problems.append(f"duplicate segment ({a[i, 0]}, {a[i, 1]})-({b[i, 0]}, {b[i, 1]})")
    if problems:
        return problems[:limit]
    i, j, o1, o2, o3, o4 = _pair_orientations(a, b)
    ax, ay, bx, by = a[i, 0], a[i, 1], b[i, 0], b[i, 1]
    cx, cy, dx, dy = a[j, 0], a[j, 1], b[j, 0], b[j, 1]
    crossing = (o1 * o2 < 0) & (o3 * o4 < 0)
    inside = (
        _strictly_inside(ax, ay, bx, by, cx, cy, o1)
        | _strictly_inside(ax, ay, bx, by, dx, dy, o2)
        | _strictly_inside(cx, cy, dx, dy, ax, ay, o3)
        | _strictly_inside(cx, cy, dx, dy, bx, by, o4)
    )
    for k in np.flatnonzero(crossing)[:limit]:
        problems.append(f"segments cross near ({a[i[k], 0]}, {a[i[k], 1]})")
    for k in np.flatnonzero(inside & ~crossing)[: max(0, limit - len(problems))]:
        problems.append(f"a segment end lies inside another segment near ({a[i[k], 0]}, {a[i[k], 1]})")
    return problems
