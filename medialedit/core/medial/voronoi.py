"""The segment Voronoi diagram of a figure, through ``pyvoronoi`` (Boost.Polygon), checked before and after.

Boost builds the exact Voronoi diagram of integer points and segments, but trusts its input: segments may meet
only at shared endpoints, no endpoint may lie inside another segment, no segment may be of zero length or
repeated. One bad spot can corrupt the diagram far from it. So this module

1. prepares the input (:func:`prepare_input`): a figure whose vertices are all integers goes in as it is
   (scale 1); any other figure is multiplied by ``2**SCALE_BITS`` (= 1024, i.e. a 1/1024 px grid) and rounded;
   when the rounded copy of a valid figure is not valid, or its segments fail the checks of step 2, it is
   rounded and made valid again with ``shapely.set_precision`` (which repairs what rounding breaks) instead;
   then repeated and collinear
   vertices are removed with exact integer tests, and a side that a vertex of another ring touches (a hole
   touching the exterior at a point, as valid polygons allow) is split there. Scaled coordinates must stay
   below ``2**30`` in magnitude (inside 32-bit integers with a margin that keeps every orientation test exact
   in int64); beyond that the figure is refused with :class:`~medialedit.core.errors.FigureError`;
2. checks the segments exactly (:func:`segment_problems`): candidate pairs from a shapely ``STRtree`` on their
   bounding boxes, then integer orientation tests in int64 (pyvoronoi's own validators only compare bounding
   boxes and flag parallel axis-aligned segments falsely). An integer figure that fails is repaired once by the
   rounding path above; input that still fails is refused with
   :class:`~medialedit.core.errors.SkeletonError`. (Steps 1 and 2 live in :mod:`medialedit.core.medial.segments`.)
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

from medialedit import _native
from medialedit.core.errors import SkeletonError
from medialedit.core.medial.segments import SegmentInput, prepare_input
from medialedit.core.shape import Figure, point_segment_distance

# Boost's source categories of cells (pyvoronoi's numbering).
_START_POINT = 1
_END_POINT = 2


@dataclass(frozen=True)
class Diagram:
    """The kept part of the Voronoi diagram (primary finite edges inside the figure), in scaled coordinates.

    Parameters
    ----------
    input : SegmentInput
        The checked segments it was built from.
    vertices : (V, 2) float64 ndarray
        The Voronoi vertices (only those used by kept pieces, renumbered).
    pieces : (Q, 2) int64 ndarray
        The vertex numbers (start, end) of each kept Voronoi edge.
    piece_sites : (Q, 2) int64 ndarray
        The site numbers (left, right): the site whose cell lies on the left of the piece going from start to
        end (in (x, y) numbers), then the one on the right.
    curved : (Q,) bool ndarray
        True for a parabolic piece (a point site against a segment site).
    bare_counts : (int, int, int)
        (vertices, edges, cells) of the raw Boost output, for reports.
    """

    input: SegmentInput
    vertices: np.ndarray
    pieces: np.ndarray
    piece_sites: np.ndarray
    curved: np.ndarray
    bare_counts: tuple[int, int, int]


# ----------------------------------------------------------------------------------------------------------
# Construction and read-back


def run_boost(a: np.ndarray, b: np.ndarray):
    """Construct the Boost diagram of segments a[i] -> b[i] and read it back as numpy arrays.

    On the native core (:mod:`medialedit._native`) one C++ call does both; otherwise pyvoronoi constructs the
    same diagram (the same Boost.Polygon algorithm, so the same arrays, bit for bit: the tests compare them)
    and :func:`_read_back` converts its Python objects.

    Parameters
    ----------
    a, b : numpy.ndarray
        (n, 2) int64 start and end points of the checked segments (scaled units).

    Returns
    -------
    tuple
        ``(vxy, edges, flags, cells)``: (V, 2) float64 vertices; (H, 4) int64 rows (start, end, cell, twin)
        with -1 for infinity; (H, 2) bool (is_primary, is_linear); (C, 3) int64 rows (site, source_category,
        contains_point), categories in pyvoronoi's numbering (1 = a segment's start point, 2 = its end point).
    """
    if _native.core is not None:
        vxy, edges, flags, cells, _ = _native.core.voronoi(a, b)
        return vxy, edges, flags, cells
    return run_pyvoronoi(a, b)


def run_pyvoronoi(a: np.ndarray, b: np.ndarray):
    """The diagram of :func:`run_boost` on the pure path: pyvoronoi, whatever core is in use.

    Parameters
    ----------
    a, b : numpy.ndarray
        (n, 2) int64 start and end points of the checked segments (scaled units).

    Returns
    -------
    tuple
        ``(vxy, edges, flags, cells)`` as :func:`run_boost` gives them.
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

    A point p has local coordinates x = (p - origin) . d, y = (p - origin) . n, and lies on the parabola when
    y = (x^2 + h^2) / (2 h).

    Parameters
    ----------
    focus : (K, 2) ndarray
        The foci.
    s0, s1 : (K, 2) ndarray
        Two distinct points of each directrix.

    Returns
    -------
    origin : (K, 2) ndarray
        The foot of the focus on the directrix.
    d : (K, 2) ndarray
        The unit direction of the directrix (from s0 to s1).
    n : (K, 2) ndarray
        The unit normal towards the focus.
    h : (K,) ndarray
        The focus's distance from the directrix, h > 0.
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


def voronoi_diagram(figure: Figure) -> Diagram:
    """The checked, kept part of the segment Voronoi diagram of a figure (scaled coordinates).

    Parameters
    ----------
    figure : Figure
        The figure, in pixels.

    Returns
    -------
    Diagram
        The primary finite Voronoi edges inside the figure, with their vertices and sites.

    Raises
    ------
    FigureError
        When the figure cannot be used (see :func:`prepare_input`).
    SkeletonError
        For bad input after repair, or a diagram failing its checks.

    References
    ----------
    .. [1] Boost.Polygon, Voronoi diagram of points and segments (A. Sydorchuk), through ``pyvoronoi``:
       https://www.boost.org/doc/libs/release/libs/polygon/doc/voronoi_main.htm
    """
    inp = prepare_input(figure)
    return diagram_of(inp)


def diagram_of(inp: SegmentInput) -> Diagram:
    """Construct, classify and check the Voronoi diagram of prepared segments.

    On the native core one C++ call constructs the diagram and classifies and checks its kept part with the
    same floating-point steps as :func:`_classify` (so the same arrays, bit for bit); whatever it cannot settle
    for certain (a point too near the boundary for its exact inside test, a failed check) it hands back as the
    raw diagram, and :func:`_classify` decides, and raises, as on the pure path.

    Parameters
    ----------
    inp : SegmentInput
        The prepared, checked segments (:func:`prepare_input`).

    Returns
    -------
    Diagram
        The kept part of the diagram.

    Raises
    ------
    SkeletonError
        For a diagram failing its checks.
    """
    a, b = inp.segments()
    tol = 1e-9 * max(1.0, float(np.abs(a).max()))
    if _native.core is not None:
        ok, *out = _native.core.kept_diagram(a, b, inp.next, tol)
        if ok:
            vertices, pieces, piece_sites, curved, bare, _ = out
            return Diagram(input=inp, vertices=vertices, pieces=pieces, piece_sites=piece_sites, curved=curved,
                           bare_counts=tuple(bare))
        vxy, edges, flags, cells = out[0]
    else:
        vxy, edges, flags, cells = run_boost(a, b)
    return _classify(inp, vxy, edges, flags, cells, tol)


def _classify(inp: SegmentInput, vxy, edges, flags, cells, tol: float) -> Diagram:
    """The kept, checked part of Boost's diagram read back as arrays (see :func:`run_boost`)."""
    n = inp.n
    # one half-edge per pair: Boost stores twins next to each other
    h = np.arange(0, len(edges), 2)
    if len(edges) % 2 or np.any(edges[h, 3] != h + 1):
        raise SkeletonError("the Voronoi diagram is malformed (twin half-edges are not paired)")
    h = h[flags[h, 0]]  # the primary edges
    site_of_cell = _site_of_cell(cells, inp)
    start, end = edges[h, 0], edges[h, 1]
    left = site_of_cell[edges[h, 2]]
    right = site_of_cell[edges[h + 1, 2]]
    curved = ~flags[h, 1]
    finite = (start >= 0) & (end >= 0)
    sites = inp.sites()
    fig_scaled = (
        shapely.affinity.scale(inp.figure, inp.scale, inp.scale, origin=(0, 0)) if inp.scale != 1.0 else inp.figure
    )
    shapely.prepare(fig_scaled)
    _check_infinite(vxy, start[~finite], end[~finite], fig_scaled, tol)
    start, end, left, right, curved = start[finite], end[finite], left[finite], right[finite], curved[finite]
    keep = _inside(vxy[start], vxy[end], left, right, curved, sites, np.arange(2 * n) >= n, fig_scaled)
    start, end, left, right, curved = start[keep], end[keep], left[keep], right[keep], curved[keep]
    used, inverse = np.unique(np.concatenate([start, end]), return_inverse=True)
    diagram = Diagram(
        input=inp,
        vertices=vxy[used],
        pieces=inverse.reshape(2, -1).T.astype(np.int64),
        piece_sites=np.stack([left, right], axis=1).astype(np.int64),
        curved=curved,
        bare_counts=(len(vxy), len(edges), len(cells)),
    )
    _check_diagram(diagram, fig_scaled, sites, tol)
    return diagram


def _site_of_cell(cells: np.ndarray, inp: SegmentInput) -> np.ndarray:
    """Our site number of each Boost cell: the segment, or the point site at the segment's start or end."""
    n = inp.n
    csite = cells[:, 0]
    cat = cells[:, 1]
    return np.where(
        cells[:, 2] == 0,
        csite,
        np.where(cat == _START_POINT, n + csite, n + inp.next[np.clip(csite, 0, n - 1)]),
    )


def _check_infinite(vxy: np.ndarray, start: np.ndarray, end: np.ndarray, fig_scaled, tol: float) -> None:
    """Refuse a diagram with an infinite primary edge (ends ``start``, ``end``, -1 = at infinity) starting
    inside the figure."""
    inf_v = np.where(start >= 0, start, end)
    inf_v = inf_v[inf_v >= 0]
    if not len(inf_v):
        return
    pts = vxy[inf_v]
    inside = shapely.contains_xy(fig_scaled, pts[:, 0], pts[:, 1])
    if inside.any():
        deep = shapely.distance(fig_scaled.boundary, shapely.points(pts[inside])) > 1e3 * tol
        if deep.any():
            raise SkeletonError("the Voronoi diagram is broken: an infinite edge reaches into the figure")


def _inside(p0, p1, left, right, curved, sites, is_point, fig_scaled) -> np.ndarray:
    """Which finite pieces lie inside the figure: on the left of a generating segment (the figure is on the left
    of every side), or, between two point sites, with an interior point inside the figure."""
    mid = _interior_points(p0, p1, sites[left], sites[right], is_point[left], curved)
    seg_site = np.where(~is_point[left], left, right)
    has_seg = ~is_point[seg_site]
    s = sites[seg_site]
    cross = (s[:, 2] - s[:, 0]) * (mid[:, 1] - s[:, 1]) - (s[:, 3] - s[:, 1]) * (mid[:, 0] - s[:, 0])
    keep = np.where(has_seg, cross > 0, False)
    both_points = ~has_seg
    if both_points.any():
        keep[both_points] = shapely.contains_xy(fig_scaled, mid[both_points, 0], mid[both_points, 1])
    return keep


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
    dl = point_segment_distance(v[ends], sites[sl, 0:2], sites[sl, 2:4])
    dr = point_segment_distance(v[ends], sites[sr, 0:2], sites[sr, 2:4])
    bad = np.abs(dl - dr) > tol * 1e3 + 1e-9 * np.maximum(dl, dr)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise SkeletonError(
            f"the Voronoi diagram is broken: a vertex is not equidistant from its sites "
            f"({dl[k]:.6g} vs {dr[k]:.6g})"
        )
