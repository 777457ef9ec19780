"""Input of the Voronoi stage: a figure as integer segments, prepared and checked exactly.

See :mod:`medialedit.core.medial.voronoi` for the rules: integer figures go in as they are (scale 1), any other is
multiplied by ``2**SCALE_BITS`` (1024) and rounded (made valid again with ``shapely.set_precision`` only when the
rounded copy is invalid or its segments fail the checks); repeated and
collinear vertices are removed with exact integer tests, sides that another ring's vertex touches are split
there, and the segments are checked exactly (:mod:`medialedit.core.medial.segment_checks`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
import shapely.affinity

from medialedit import _native
from medialedit.core.errors import FigureError, SkeletonError
from medialedit.core.medial.segment_checks import MAX_SCALED, _pair_orientations, _strictly_inside, segment_problems
from medialedit.core.shape import ring_vertices, rings_kept

SCALE_BITS = 10
SCALE = float(2**SCALE_BITS)


@dataclass(frozen=True)
class SegmentInput:
    """The figure as checked integer segments.

    Parameters
    ----------
    figure : shapely.Polygon or shapely.MultiPolygon
        The figure in input units, exactly the polygon that went in (after rounding, when scaled).
    scale : float
        1.0 for an integer figure, ``SCALE`` otherwise; scaled = input units * scale.
    vertices : (n, 2) int64 ndarray
        The scaled ring vertices, rings one after another.
    next : (n,) int64 ndarray
        The index of the following vertex of the same ring (segment i = vertices[i] -> vertices[next[i]]).
    ring : (n,) int64 ndarray
        The ring number of each vertex (in the order of ``figure_rings``: each exterior, then its holes).
    polygon : (n,) int64 ndarray
        The number of the polygon (component) of each vertex.
    """

    figure: shapely.Polygon | shapely.MultiPolygon
    scale: float
    vertices: np.ndarray
    next: np.ndarray
    ring: np.ndarray
    polygon: np.ndarray

    @property
    def n(self) -> int:
        """The number of vertices (and of segments)."""
        return len(self.vertices)

    def segments(self) -> tuple[np.ndarray, np.ndarray]:
        """(a, b): the start and end points of the segments.

        Returns
        -------
        a, b : (n, 2) int64 ndarrays
            Segment i runs from ``a[i]`` to ``b[i]``.
        """
        return self.vertices, self.vertices[self.next]

    def sites(self) -> np.ndarray:
        """The scaled sites (x0, y0, x1, y1): segments first, then the point sites.

        Returns
        -------
        (2n, 4) float64 ndarray
            Row i < n is segment i; row n + i is the point site at its start (x0 = x1, y0 = y1).
        """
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


def _rings_orientation(pts: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """The sign of the area of every integer ring ``pts[offsets[i]:offsets[i + 1]]``, exactly, all at once.

    The shoelace sum runs in int64 on coordinates relative to each ring's first vertex; a ring whose sum could
    leave int64 (``2 m E**2 >= 2**62`` for m vertices within E of the first) is summed in Python ints instead.
    """
    counts = np.diff(offsets)
    ring_of = np.repeat(np.arange(len(counts)), counts)
    # an empty ring (cleaned away) may start at len(pts): it has no vertex to subtract from
    rel = pts - pts[np.minimum(offsets[:-1], len(pts) - 1)][ring_of] if len(pts) else pts
    nxt = np.arange(len(pts)) + 1
    last = offsets[1:][counts > 0] - 1
    nxt[last] = offsets[:-1][counts > 0]
    term = rel[:, 0] * rel[nxt, 1] - rel[nxt, 0] * rel[:, 1]
    total = np.concatenate(([0], np.cumsum(term)))  # wraps modulo 2**64; differences are exact when they fit
    area2 = total[offsets[1:]] - total[offsets[:-1]]
    extent = np.zeros(len(counts))
    np.maximum.at(extent, ring_of, np.abs(rel).max(axis=1, initial=0).astype(np.float64))
    for k in np.flatnonzero(2.0 * counts * extent * extent >= 2.0**62).tolist():
        area2[k] = np.sign(_ring_area2(pts[offsets[k] : offsets[k + 1]]))
    return np.sign(area2)


def _from_integer_polygons(polys: list[shapely.Polygon], scale: float) -> SegmentInput:
    """Rings of integer-valued polygons (scaled units) -> SegmentInput; orientation fixed, rings cleaned.

    All rings at once: cleaned with :func:`~medialedit.core.shape.rings_kept`; a ring left with fewer than three
    vertices or no area is dropped, and with its exterior the whole polygon; exteriors end up counter-clockwise
    in (x, y) numbers and holes clockwise (a reversed ring keeps its first vertex last).
    """
    rings, ring_poly, xy, ring_of, sizes = ring_vertices(np.asarray(polys, dtype=object))
    pts = np.rint(xy).astype(np.int64)
    offsets = np.concatenate(([0], np.cumsum(sizes)))
    kept = np.flatnonzero(rings_kept(pts, offsets))
    ring_of = ring_of[kept]
    pts = pts[kept]
    counts = np.bincount(ring_of, minlength=len(rings))
    offsets = np.concatenate(([0], np.cumsum(counts)))
    area2 = _rings_orientation(pts, offsets)
    exterior = np.concatenate(([True], ring_poly[1:] != ring_poly[:-1])) if len(rings) else np.zeros(0, bool)
    usable = (counts >= 3) & (area2 != 0)
    poly_ok = np.zeros(len(polys), dtype=bool)
    poly_ok[ring_poly[exterior]] = usable[exterior]
    ring_ok = usable & poly_ok[ring_poly]
    if not ring_ok.any():
        raise FigureError("the figure has no area left after snapping it to the integer grid")
    flip = (area2 > 0) != exterior
    local = np.arange(len(pts)) - offsets[ring_of]
    source = np.where(flip[ring_of], offsets[ring_of] + counts[ring_of] - 1 - local, np.arange(len(pts)))
    take = np.flatnonzero(ring_ok[ring_of])
    verts = pts[source[take]]
    ring_old = ring_of[take]
    ring_new = (np.cumsum(ring_ok) - 1)[ring_old]
    poly_new = (np.cumsum(poly_ok) - 1)[ring_poly[ring_old]]
    m = counts[ring_old]
    start = np.arange(len(verts)) - local[take]
    nxt = start + (local[take] + 1) % m
    ring_geoms = shapely.linearrings(verts / scale, indices=ring_new)
    shapes = shapely.polygons(ring_geoms, indices=(np.cumsum(poly_ok) - 1)[ring_poly[ring_ok]])
    figure = shapes[0] if len(shapes) == 1 else shapely.multipolygons(shapes)
    return SegmentInput(
        figure=figure, scale=scale, vertices=verts, next=nxt.astype(np.int64), ring=ring_new.astype(np.int64),
        polygon=poly_new.astype(np.int64),
    )


def _native_input(polys: list[shapely.Polygon], scale: float, coords: np.ndarray | None = None) -> SegmentInput | None:
    """:func:`_from_integer_polygons` and :func:`_split_and_check` in one native call, when the native core is
    built and the result needs neither a split nor a repair (the common case); None otherwise (the Python steps
    then run and decide). ``coords`` are the polygons' coordinates (:func:`_coords_of`) when known."""
    if _native.core is None:
        return None
    rings, ring_poly = shapely.get_rings(np.asarray(polys, dtype=object), return_index=True)
    sizes = shapely.get_num_coordinates(rings)
    if coords is None:
        coords = shapely.get_coordinates(rings)
    status, *out = _native.core.integer_input(coords, sizes, ring_poly)
    if status != 0:
        return None
    verts, nxt, ring, polygon, ring_polygon = out
    shapes = shapely.polygons(shapely.linearrings(verts / scale, indices=ring), indices=ring_polygon)
    figure = shapes[0] if len(shapes) == 1 else shapely.multipolygons(shapes)
    return SegmentInput(figure=figure, scale=scale, vertices=verts, next=nxt, ring=ring, polygon=polygon)


def _coords_of(polys: list[shapely.Polygon]) -> np.ndarray:
    return shapely.get_coordinates(np.asarray(polys, dtype=object)) if polys else np.zeros((0, 2))


def prepare_input(figure) -> SegmentInput:
    """The figure as checked integer segments (see the module docstring for the scaling rule).

    Parameters
    ----------
    figure : shapely.Polygon or shapely.MultiPolygon
        The figure, in pixels (x = column, y = row).

    Returns
    -------
    SegmentInput
        The checked integer segments.

    Raises
    ------
    FigureError
        Empty, NaN/inf, or coordinates beyond the 32-bit range after scaling.
    SkeletonError
        Segments that still break Boost's input rules after the repair.
    """
    polys = _polygons(figure)
    if not polys:
        raise FigureError("the figure is empty")
    coords = _coords_of(polys)
    if not np.all(np.isfinite(coords)):
        raise FigureError("the figure has NaN or infinite coordinates")
    integer = bool(np.all(coords == np.rint(coords)))
    valid = bool(shapely.is_valid(polys).all())
    if integer and np.abs(coords).max(initial=0) <= MAX_SCALED and valid:
        prepared = _integer_input(polys, coords)
        if prepared is not None:
            return prepared
        # a broken integer figure: repair it once on the integer grid, as for the scaled path
        scale = 1.0
    else:
        scale = SCALE
    if np.abs(coords).max(initial=0) * scale > MAX_SCALED:
        limit = MAX_SCALED / scale
        raise FigureError(f"the figure's coordinates exceed {limit:.0f} px, too large for the skeleton")
    geom = shapely.MultiPolygon(polys) if len(polys) > 1 else polys[0]
    if scale != 1.0 and valid:
        prepared = _rounded_input(geom, scale)
        if prepared is not None:
            return prepared
    return _snapped_input(geom, scale)


def _integer_input(polys: list[shapely.Polygon], coords: np.ndarray) -> SegmentInput | None:
    """A valid integer figure's input as it is (scale 1), or None when it needs the repair of the scaled path."""
    fast = _native_input(polys, 1.0, coords)
    if fast is not None:
        return fast
    try:
        prepared, problems = _split_and_check(_from_integer_polygons(polys, 1.0))
    except FigureError:
        return None
    return None if problems else prepared


def _rounded_input(geom, scale: float) -> SegmentInput | None:
    """A valid figure's input from its coordinates times ``scale``, rounded, when that copy is valid and its
    segments pass the checks; None otherwise. GEOS's snap rounding (``set_precision``, 0.8 ms at 1200 vertices:
    it nodes every ring) is needed only then."""
    rounded = shapely.transform(geom, lambda xy: np.rint(xy * scale))
    if not rounded.is_valid:
        return None
    fast = _native_input(_polygons(rounded), scale)
    if fast is not None:
        return fast
    prepared, problems = _split_and_check(_from_integer_polygons(_polygons(rounded), scale))
    return None if problems else prepared


def _snapped_input(geom, scale: float) -> SegmentInput:
    """The input of ``geom`` times ``scale``, repaired and snapped to the integer grid by GEOS."""
    geom = shapely.affinity.scale(geom, scale, scale, origin=(0, 0)) if scale != 1.0 else geom
    if not geom.is_valid:
        geom = shapely.make_valid(geom)
    geom = shapely.set_precision(geom, 1.0)  # rounds to the grid and keeps the result valid
    prepared, problems = _split_and_check(_from_integer_polygons(_polygons(geom), scale))
    if problems:
        raise SkeletonError(f"the figure's outline is broken even after repair ({problems[0]})")
    return prepared


# ----------------------------------------------------------------------------------------------------------
# Exact input checks


def _split_and_check(inp: SegmentInput) -> tuple[SegmentInput, list[str]]:
    """:func:`_split_at_touches`, then :func:`segment_problems` of the result; the candidate pairs and their
    orientations are found once when nothing needs splitting (the common case)."""
    a, b = inp.segments()
    if len(a) == 0:
        return inp, ["no segments"]
    pairs = _pair_orientations(a, b)
    split = _split_at_touches(inp, pairs)
    if split is inp:  # no segment end lies inside another one: that test need not run again
        return inp, segment_problems(a, b, pairs=pairs, ends_inside=False)
    return split, segment_problems(*split.segments())


def _split_at_touches(inp: SegmentInput, pairs: tuple | None = None) -> SegmentInput:
    """Split sides where a vertex of another ring touches them (a hole touching the exterior at one point, as
    valid polygons allow): Boost wants segments to meet at shared endpoints only. The figure is unchanged; the
    input itself comes back when nothing is split. ``pairs`` are :func:`_pair_orientations` of its segments."""
    a, b = inp.segments()
    i, j, o1, o2, o3, o4 = _pair_orientations(a, b) if pairs is None else pairs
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
