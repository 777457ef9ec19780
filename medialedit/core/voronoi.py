"""The segment Voronoi diagram of a figure, through ``pyvoronoi`` (Boost.Polygon), checked before and after.

Boost builds the exact Voronoi diagram of integer points and segments, but trusts its input: segments may meet
only at shared endpoints, no endpoint may lie inside another segment, no segment may be of zero length or
repeated. One bad spot can corrupt the diagram far from it. So this module

1. prepares the input (:func:`prepare_input`): a figure whose vertices are all integers goes in as it is
   (scale 1); any other figure is multiplied by ``2**SCALE_BITS`` (= 1024, i.e. a 1/1024 px grid), rounded and
   made valid again (``shapely.set_precision``, which repairs what rounding breaks), then repeated and collinear
   vertices are removed with exact integer tests. Scaled coordinates must stay below ``2**30`` in magnitude
   (inside 32-bit integers with a margin that keeps every orientation test exact in int64); beyond that the
   figure is refused with :class:`~medialedit.core.errors.FigureError`;
2. checks the segments exactly (:func:`segment_problems`): candidate pairs from a shapely ``STRtree`` on their
   bounding boxes, then integer orientation tests in int64 (pyvoronoi's own validators only compare bounding
   boxes and flag parallel axis-aligned segments falsely). An integer figure that fails is repaired once by the
   rounding path above; input that still fails is refused with
   :class:`~medialedit.core.errors.SkeletonError`;
3. constructs the diagram, reads its vertices, edges and cells back into numpy arrays, keeps the primary finite
   edges inside the figure (secondary edges, between a segment and its own endpoint, and infinite edges are
   dropped), and checks the result (:func:`_check_diagram`): every kept vertex finite, inside the figure (or on
   its boundary) and equidistant from the two sites of every kept edge at it; no infinite edge reaching into the
   figure. **Rule:** there is no silent retry; a diagram failing these checks is refused with
   ``SkeletonError`` (it has never been seen on checked input).

All coordinates here are *scaled* (input units times ``scale``) unless said otherwise; ``scale`` is 1 or 1024, a
power of two, so dividing by it is exact.

Sites: segment ``i`` runs from vertex ``i`` to vertex ``next[i]`` of its ring (rings oriented so that the
figure lies on the left of every segment: exteriors counter-clockwise in (x, y) numbers, holes clockwise).
Site numbers: ``0 .. n-1`` are the segments, ``n + i`` is the point site at vertex ``i``.
"""

from __future__ import annotations

from dataclasses import dataclass
from operator import attrgetter

import numpy as np
import pyvoronoi
import shapely
import shapely.affinity

from medialedit.core.errors import FigureError, SkeletonError

SCALE_BITS = 10
SCALE = float(2**SCALE_BITS)
MAX_SCALED = 2**30 - 1  # |scaled coordinate| limit: inside int32, and int64 cross products stay exact

# Boost's source categories of cells (pyvoronoi's numbering).
_START_POINT = 1
_END_POINT = 2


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


@dataclass(frozen=True)
class Diagram:
    """The kept part of the Voronoi diagram (primary finite edges inside the figure), in scaled coordinates.

    Attributes
    ----------
    input : the checked segments it was built from.
    vertices : (V, 2) float64 Voronoi vertices (only those used by kept pieces, renumbered).
    pieces : (Q, 2) int64 vertex numbers (start, end) of each kept Voronoi edge.
    piece_sites : (Q, 2) int64 site numbers (left, right): the site whose cell lies on the left of the piece
        going from start to end (in (x, y) numbers), then the one on the right.
    curved : (Q,) bool, True for a parabolic piece (a point site against a segment site).
    bare_counts : (vertices, edges, cells) of the raw Boost output, for reports.
    """

    input: SegmentInput
    vertices: np.ndarray
    pieces: np.ndarray
    piece_sites: np.ndarray
    curved: np.ndarray
    bare_counts: tuple[int, int, int]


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


def _clean_ring(xy: np.ndarray) -> np.ndarray:
    """Drop the closing point, repeated and collinear vertices of an integer ring (exact int64 tests)."""
    xy = xy[:-1] if len(xy) > 1 and np.array_equal(xy[0], xy[-1]) else xy
    for _ in range(len(xy) + 1):
        if len(xy) < 3:
            return xy[:0]
        prev = np.roll(xy, 1, axis=0)
        nxt = np.roll(xy, -1, axis=0)
        same = np.all(xy == prev, axis=1)
        u = xy - prev
        w = nxt - xy
        cross = u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0]
        drop = same | (cross == 0)
        if not drop.any():
            return xy
        if drop.all():
            return xy[:0]
        xy = xy[~drop]
    return xy


def _ring_area2(xy: np.ndarray) -> int:
    """Twice the signed area of an integer ring (exact, Python ints)."""
    x = xy[:, 0].astype(object)
    y = xy[:, 1].astype(object)
    return int((x * np.roll(y, -1) - np.roll(x, -1) * y).sum())


def _from_integer_polygons(polys: list[shapely.Polygon], scale: float) -> SegmentInput:
    """Rings of integer-valued polygons (scaled units) -> SegmentInput; orientation fixed, rings cleaned."""
    verts, nxt, ring_ids, poly_ids, shapes = [], [], [], [], []
    start = 0
    ring_no = 0
    for poly in polys:
        rings = [np.asarray(poly.exterior.coords)] + [np.asarray(r.coords) for r in poly.interiors]
        out_rings = []
        for k, coords in enumerate(rings):
            xy = _clean_ring(np.rint(coords[:, :2]).astype(np.int64))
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
    seg, pts = [], []
    for s_idx, o, p in (
        (i, o1, a[j]), (i, o2, b[j]), (j, o3, a[i]), (j, o4, b[i])
    ):
        inside = _strictly_inside(a[s_idx, 0], a[s_idx, 1], b[s_idx, 0], b[s_idx, 1], p[:, 0], p[:, 1], o)
        seg.append(s_idx[inside])
        pts.append(p[inside])
    seg = np.concatenate(seg)
    if not len(seg):
        return inp
    pts = np.concatenate(pts)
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


# ----------------------------------------------------------------------------------------------------------
# Construction and read-back


def run_boost(a: np.ndarray, b: np.ndarray):
    """Construct the Boost diagram of segments a[i] -> b[i] and read it back as numpy arrays.

    Returns
    -------
    vxy : (V, 2) float64 vertices; edges : (H, 4) int64 rows (start, end, cell, twin) with -1 for infinity;
    flags : (H, 2) bool (is_primary, is_linear); cells : (C, 3) int64 rows (site, source_category,
    contains_point).
    """
    pv = pyvoronoi.Pyvoronoi(1)
    for s in np.hstack([a, b]).reshape(-1, 2, 2).tolist():
        pv.AddSegment(s)
    pv.Construct()
    V = pv.GetVertices()
    E = pv.GetEdges()
    C = pv.GetCells()
    return _read_back(V, E, C)


def _read_back(V, E, C):
    """Boost's output objects as arrays; twins are stored next to each other, so the odd half-edges give only
    their cells (checked by the caller through the twin numbers of a sample)."""
    vxy = np.array(list(map(attrgetter("X", "Y"), V)), dtype=np.float64).reshape(-1, 2)
    n = len(E)
    ev, od = E[0::2], E[1::2]
    h = len(ev)
    edges = np.full((n, 4), -1, dtype=np.int64)
    edges[0::2, 0] = np.fromiter(map(attrgetter("start"), ev), np.int64, h)
    edges[0::2, 1] = np.fromiter(map(attrgetter("end"), ev), np.int64, h)
    edges[0::2, 2] = np.fromiter(map(attrgetter("cell"), ev), np.int64, h)
    edges[1::2, 2] = np.fromiter(map(attrgetter("cell"), od), np.int64, len(od))
    edges[0::2, 3] = np.fromiter(map(attrgetter("twin"), ev), np.int64, h)
    edges[1::2, 0] = edges[0::2, 1][: len(od)]
    edges[1::2, 1] = edges[0::2, 0][: len(od)]
    edges[1::2, 3] = np.arange(0, 2 * len(od), 2)
    flags = np.zeros((n, 2), dtype=bool)
    flags[0::2, 0] = np.fromiter(map(attrgetter("is_primary"), ev), bool, h)
    flags[0::2, 1] = np.fromiter(map(attrgetter("is_linear"), ev), bool, h)
    flags[1::2] = flags[0::2][: len(od)]
    cells = np.array(list(map(attrgetter("site", "source_category", "contains_point"), C)), dtype=np.int64)
    return vxy, edges, flags, cells.reshape(-1, 3)


def parabola_frame(focus: np.ndarray, s0: np.ndarray, s1: np.ndarray):
    """Local frames of parabolas with focus ``focus`` and directrix line s0-s1 (arrays of rows).

    Returns (origin, d, n, h): the foot of the focus on the directrix, the unit direction of the directrix,
    the unit normal towards the focus, and the focus's distance h > 0. A point p has local coordinates
    x = (p - origin) . d, y = (p - origin) . n, and lies on the parabola when y = (x^2 + h^2) / (2 h).
    """
    d = s1 - s0
    d = d / np.hypot(d[:, 0], d[:, 1])[:, None]
    n = np.stack([-d[:, 1], d[:, 0]], axis=1)
    rel = focus - s0
    h = rel[:, 0] * n[:, 0] + rel[:, 1] * n[:, 1]
    flip = h < 0
    n[flip] = -n[flip]
    h = np.abs(h)
    t = rel[:, 0] * d[:, 0] + rel[:, 1] * d[:, 1]
    origin = s0 + t[:, None] * d
    return origin, d, n, h


def _point_segment_distance(p: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Distances from points p (k, 2) to sites s (k, 4) (clamped projection; point sites work too)."""
    a = s[:, 0:2]
    ab = s[:, 2:4] - a
    ap = p - a
    ll = ab[:, 0] ** 2 + ab[:, 1] ** 2
    t = np.where(ll > 0, (ap[:, 0] * ab[:, 0] + ap[:, 1] * ab[:, 1]) / np.where(ll > 0, ll, 1.0), 0.0)
    t = np.clip(t, 0.0, 1.0)
    foot = a + t[:, None] * ab
    return np.hypot(p[:, 0] - foot[:, 0], p[:, 1] - foot[:, 1])


def voronoi_diagram(figure) -> Diagram:
    """The checked, kept part of the segment Voronoi diagram of a figure (scaled coordinates).

    Raises
    ------
    FigureError : the figure cannot be used (see :func:`prepare_input`).
    SkeletonError : bad input after repair, or a diagram failing its checks.
    """
    inp = prepare_input(figure)
    return diagram_of(inp)


def diagram_of(inp: SegmentInput) -> Diagram:
    """Construct, classify and check the Voronoi diagram of prepared segments."""
    n = inp.n
    a, b = inp.segments()
    vxy, edges, flags, cells = run_boost(a, b)
    # cell -> our site number
    csite = cells[:, 0]
    cat = cells[:, 1]
    site_of_cell = np.where(
        cells[:, 2] == 0,
        csite,
        np.where(cat == _START_POINT, n + csite, n + inp.next[np.clip(csite, 0, n - 1)]),
    )
    # one half-edge per pair: Boost stores twins next to each other
    h = np.arange(0, len(edges), 2)
    if len(edges) % 2 or np.any(edges[h, 3] != h + 1):
        raise SkeletonError("the Voronoi diagram is malformed (twin half-edges are not paired)")
    primary = flags[h, 0]
    h = h[primary]
    start, end = edges[h, 0], edges[h, 1]
    left = site_of_cell[edges[h, 2]]
    right = site_of_cell[edges[h + 1, 2]]
    curved = ~flags[h, 1]
    finite = (start >= 0) & (end >= 0)
    sites = inp.sites()
    is_point = np.arange(2 * n) >= n
    fig_scaled = (
        shapely.affinity.scale(inp.figure, inp.scale, inp.scale, origin=(0, 0)) if inp.scale != 1.0 else inp.figure
    )
    shapely.prepare(fig_scaled)
    tol = 1e-9 * max(1.0, float(np.abs(a).max()))

    # an infinite primary edge must not start inside the figure
    inf_v = np.where(start >= 0, start, end)[~finite]
    inf_v = inf_v[inf_v >= 0]
    if len(inf_v):
        pts = vxy[inf_v]
        inside = shapely.contains_xy(fig_scaled, pts[:, 0], pts[:, 1])
        if inside.any():
            deep = shapely.distance(fig_scaled.boundary, shapely.points(pts[inside])) > 1e3 * tol
            if deep.any():
                raise SkeletonError("the Voronoi diagram is broken: an infinite edge reaches into the figure")

    start, end, left, right, curved = start[finite], end[finite], left[finite], right[finite], curved[finite]
    mid = _interior_points(vxy[start], vxy[end], sites[left], sites[right], is_point[left], curved)
    # inside: the piece lies on the left of a generating segment (the figure is on the left of every side)
    seg_site = np.where(~is_point[left], left, right)
    has_seg = ~is_point[seg_site]
    s = sites[seg_site]
    cross = (s[:, 2] - s[:, 0]) * (mid[:, 1] - s[:, 1]) - (s[:, 3] - s[:, 1]) * (mid[:, 0] - s[:, 0])
    keep = np.where(has_seg, cross > 0, False)
    both_points = ~has_seg
    if both_points.any():
        keep[both_points] = shapely.contains_xy(fig_scaled, mid[both_points, 0], mid[both_points, 1])
    start, end, left, right, curved = start[keep], end[keep], left[keep], right[keep], curved[keep]
    used, inverse = np.unique(np.concatenate([start, end]), return_inverse=True)
    pieces = inverse.reshape(2, -1).T.astype(np.int64)
    verts = vxy[used]
    piece_sites = np.stack([left, right], axis=1).astype(np.int64)
    diagram = Diagram(
        input=inp,
        vertices=verts,
        pieces=pieces,
        piece_sites=piece_sites,
        curved=curved,
        bare_counts=(len(vxy), len(edges), len(cells)),
    )
    _check_diagram(diagram, fig_scaled, sites, tol)
    return diagram


def _interior_points(p0, p1, s_left, s_right, left_is_point, curved) -> np.ndarray:
    """A point strictly inside each piece: the midpoint of a straight one, the arc's middle of a parabola."""
    mid = 0.5 * (p0 + p1)
    if curved.any():
        c = np.flatnonzero(curved)
        lp = left_is_point[c]
        focus = np.where(lp[:, None], s_left[c, 0:2], s_right[c, 0:2])
        seg = np.where(lp[:, None], s_right[c], s_left[c])
        origin, d, nn, hh = parabola_frame(focus, seg[:, 0:2], seg[:, 2:4])
        xa = ((p0[c] - origin) * d).sum(axis=1)
        xb = ((p1[c] - origin) * d).sum(axis=1)
        x = 0.5 * (xa + xb)
        y = (x * x + hh * hh) / (2 * hh)
        mid[c] = origin + x[:, None] * d + y[:, None] * nn
    return mid


def _check_diagram(diagram: Diagram, fig_scaled, sites: np.ndarray, tol: float) -> None:
    """Refuse a broken diagram: non-finite or outside vertices, or vertices not equidistant from their sites."""
    v = diagram.vertices
    if not np.all(np.isfinite(v)):
        raise SkeletonError("the Voronoi diagram is broken: a kept vertex is not finite")
    if len(v) == 0:
        raise SkeletonError("the Voronoi diagram has no edge inside the figure")
    inside = shapely.intersects_xy(fig_scaled, v[:, 0], v[:, 1])
    if not inside.all():
        d = shapely.distance(fig_scaled, shapely.points(v[~inside]))
        if np.any(d > 1e3 * tol):
            raise SkeletonError("the Voronoi diagram is broken: a skeleton vertex lies outside the figure")
    q = diagram.pieces
    ends = np.concatenate([q[:, 0], q[:, 1]])
    sl = np.concatenate([diagram.piece_sites[:, 0]] * 2)
    sr = np.concatenate([diagram.piece_sites[:, 1]] * 2)
    dl = _point_segment_distance(v[ends], sites[sl])
    dr = _point_segment_distance(v[ends], sites[sr])
    bad = np.abs(dl - dr) > tol * 1e3 + 1e-9 * np.maximum(dl, dr)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise SkeletonError(
            f"the Voronoi diagram is broken: a vertex is not equidistant from its sites "
            f"({dl[k]:.6g} vs {dr[k]:.6g})"
        )
