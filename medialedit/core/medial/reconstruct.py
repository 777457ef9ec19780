"""The figure rebuilt from the skeleton's circles: the union of the maximal circles along the (chosen) edges.

Along a chord between two consecutive samples (c1, r1), (c2, r2) the union of the circles is the convex hull of
the two end circles when the radius varies linearly along it, which holds exactly for straight pieces between
two sides; that hull is built analytically here (its straight sides exactly on the common tangents, its arcs
inscribed to within ``CHORD_ERROR``). A parabolic piece (all its circles pass through its focus) is
resampled more densely than the skeleton's drawing samples, so that the hull of two consecutive circles fills
the notch their union leaves at the focus by less than 2 * ``CHORD_ERROR``. A straight piece between two point sites
(two reflex vertices) has all its circles through both points; their union is the union of the two end
circles, which are used as they are (a hull would bulge past the two vertices).

Coordinates are pixels, x = column, y = row.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry
from skimage.draw import polygon as draw_polygon

from medialedit.core.medial.parabola import sample_arcs
from medialedit.core.shape import normalize_figure

if TYPE_CHECKING:
    from medialedit.core.medial.skeleton import Skeleton

#: Largest gap between a circle and its polygon (px).
CHORD_ERROR = 0.02


def _step(r: np.ndarray) -> np.ndarray:
    """Angle step keeping chords of a circle of radius r within CHORD_ERROR of it."""
    ratio = np.clip(1.0 - CHORD_ERROR / np.maximum(r, 1e-12), -1.0, 1.0)
    return np.maximum(2.0 * np.arccos(ratio), 1e-3)


def _arcs(centre, r, a0, span):
    """Points of arcs (vectorized): centre (k, 2), r (k,), start angle a0 and span (k,). Returns counts, xy."""
    m = np.maximum(1, np.ceil(np.abs(span) / _step(r)).astype(np.int64))
    m = np.where(r > 0, m, 0)  # a circle of radius 0 is one point
    counts = m + 1
    arc = np.repeat(np.arange(len(r)), counts)
    k = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    ang = a0[arc] + span[arc] * (k / np.maximum(m[arc], 1))
    xy = centre[arc] + r[arc, None] * np.column_stack([np.cos(ang), np.sin(ang)])
    return counts, xy


def _circle_polygons(c: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Polygons of circles (inscribed within CHORD_ERROR)."""
    keep = r > CHORD_ERROR
    c, r = c[keep], r[keep]
    if not len(r):
        return np.array([], dtype=object)
    counts, xy = _arcs(c, r, np.zeros(len(r)), np.full(len(r), 2 * np.pi))
    rings = shapely.linearrings(xy, indices=np.repeat(np.arange(len(r)), counts))
    return shapely.polygons(rings)


def _hull_polygons(c1, r1, c2, r2) -> np.ndarray:
    """Convex hulls of pairs of circles, built from their common outer tangents."""
    dxy = c2 - c1
    D = np.hypot(dxy[:, 0], dxy[:, 1])
    nested = D <= np.abs(r1 - r2) + 1e-12
    out = []
    if nested.any():  # one circle holds the other: the bigger one
        big = r1[nested] >= r2[nested]
        out.append(_circle_polygons(np.where(big[:, None], c1[nested], c2[nested]), np.maximum(r1, r2)[nested]))
    k = ~nested
    c1, r1, c2, r2, dxy, D = c1[k], r1[k], c2[k], r2[k], dxy[k], D[k]
    if len(D):
        beta = np.arctan2(dxy[:, 1], dxy[:, 0])
        gamma = np.arccos(np.clip((r1 - r2) / D, -1.0, 1.0))
        # the front arc of circle 2 (towards c2's side), then the back arc of circle 1
        n2, xy2 = _arcs(c2, r2, beta - gamma, 2 * gamma)
        n1, xy1 = _arcs(c1, r1, beta + gamma, 2 * np.pi - 2 * gamma)
        idx = np.arange(len(D))
        xy = np.concatenate([xy2, xy1])
        owner = np.concatenate([np.repeat(idx, n2), np.repeat(idx, n1)])
        order = np.argsort(owner, kind="stable")
        counts = n1 + n2
        good = counts >= 3
        rings = shapely.linearrings(xy[order], indices=owner[order])
        polys = shapely.polygons(rings)[good]
        out.append(polys)
    return np.concatenate(out) if out else np.array([], dtype=object)


def circle_pieces(skeleton, edges=None) -> np.ndarray:
    """The polygons whose union is the union of the circles along the chosen edges (all edges by default).

    Parameters
    ----------
    skeleton : Skeleton
        The skeleton.
    edges : ndarray or sequence of int, optional
        None (all edges), an (E,) bool mask or edge numbers.

    Returns
    -------
    ndarray of shapely.Polygon
        The pieces: hulls of consecutive circles and single circles, as polygons in pixels.

    Raises
    ------
    ValueError
        For a bool mask of the wrong length.
    """
    E = skeleton.n_edges
    mask = np.ones(E, dtype=bool) if edges is None else _edge_mask(edges, E)
    pts = skeleton.points
    P = len(pts)
    edge_of = np.repeat(np.arange(E), np.diff(skeleton.edge_offsets))
    i = np.arange(P - 1)
    chord = i[(edge_of[:-1] == edge_of[1:]) & mask[edge_of[:-1]]]
    piece = np.searchsorted(skeleton.piece_offsets, chord, side="right") - 1
    ps = skeleton.piece_sites[piece]
    both_points = skeleton.site_is_point[ps[:, 0]] & skeleton.site_is_point[ps[:, 1]]
    curved = skeleton.piece_curved[piece]
    h = chord[~both_points & ~curved]
    polys = [_hull_polygons(pts[h, :2], pts[h, 2], pts[h + 1, :2], pts[h + 1, 2])]
    pp = chord[both_points]
    if len(pp):
        ends = np.unique(np.concatenate([pp, pp + 1]))
        polys.append(_circle_polygons(pts[ends, :2], pts[ends, 2]))
    arcs = np.unique(piece[curved])
    if len(arcs):
        polys.append(_arc_hulls(skeleton, arcs))
    return np.concatenate(polys)


def _arc_hulls(skeleton, arcs: np.ndarray) -> np.ndarray:
    """Hulls of consecutive circles along parabolic pieces, resampled so that each hull fills the notch at
    the focus by less than 2 * CHORD_ERROR (see :func:`medialedit.core.medial.parabola.chord_counts`)."""
    pts = skeleton.points
    starts = skeleton.piece_offsets[arcs]
    last_of_edge = skeleton.edge_offsets[skeleton.piece_edge[arcs] + 1] - 1
    stops = np.minimum(skeleton.piece_offsets[arcs + 1], last_of_edge)
    ps = skeleton.piece_sites[arcs]
    first_is_point = skeleton.site_is_point[ps[:, 0]]
    focus = skeleton.sites[np.where(first_is_point, ps[:, 0], ps[:, 1]), 0:2]
    seg = skeleton.sites[np.where(first_is_point, ps[:, 1], ps[:, 0])]
    counts, xy = sample_arcs(pts[starts, :2], pts[stops, :2], focus, seg[:, 0:2], seg[:, 2:4],
                             2 * CHORD_ERROR, hull=True)
    owner = np.repeat(np.arange(len(arcs)), counts)
    r = np.hypot(*(xy - focus[owner]).T)
    k = np.flatnonzero(owner[:-1] == owner[1:])
    return _hull_polygons(xy[k], r[k], xy[k + 1], r[k + 1])


def _edge_mask(edges, E: int) -> np.ndarray:
    edges = np.asarray(edges)
    if edges.dtype == bool:
        if edges.shape != (E,):
            raise ValueError(f"an edge mask must have {E} entries")
        return edges
    mask = np.zeros(E, dtype=bool)
    mask[edges.astype(np.int64)] = True
    return mask


def reconstruct(skeleton: Skeleton, edges: np.ndarray | Sequence[int] | None = None) -> BaseGeometry:
    """The union of the circles along the skeleton, as a figure (pixels).

    Parameters
    ----------
    skeleton : Skeleton
        The skeleton.
    edges : ndarray or sequence of int, optional
        None (all edges), an (E,) bool mask (such as :func:`medialedit.core.medial.prune.prune`'s) or edge
        numbers.

    Returns
    -------
    BaseGeometry
        The figure; an empty Polygon when no edge is chosen (or only circles of radius 0).

    References
    ----------
    .. [1] L. M. Mestetskii, "Continuous morphology of binary images: figures, skeletons, circulars",
       Fizmatlit, 2009 (in Russian): a figure is the union of its maximal inscribed circles.
    """
    polys = circle_pieces(skeleton, edges)
    if not len(polys):
        return shapely.Polygon()
    union = shapely.union_all(polys)
    if union.is_empty or union.area == 0:
        return shapely.Polygon()
    return normalize_figure(union)


def reconstruct_raster(skeleton, shape: tuple[int, int], edges=None) -> np.ndarray:
    """The union of circles as a raster: (H, W) bool, True where a pixel centre lies in the closed union.

    Pixel (row r, column c) is the point (x=c, y=r). Centres on the union's boundary count as inside (the
    union is grown by 1e-3 px to make that robust against the polygon's rounding).

    Parameters
    ----------
    skeleton : Skeleton
        The skeleton.
    shape : (int, int)
        The raster's (H, W).
    edges : ndarray or sequence of int, optional
        None (all edges), an (E,) bool mask or edge numbers, as for :func:`reconstruct`.

    Returns
    -------
    (H, W) bool ndarray
        True where the pixel centre lies in the closed union of the circles.
    """
    H, W = int(shape[0]), int(shape[1])
    out = np.zeros((H, W), dtype=bool)
    geom = reconstruct(skeleton, edges)
    if geom.is_empty:
        return out
    geom = geom.buffer(1e-3, quad_segs=2)
    for part in shapely.get_parts(geom):
        xy = np.asarray(part.exterior.coords)
        rr, cc = draw_polygon(xy[:, 1], xy[:, 0], shape=(H, W))
        fill = np.zeros((H, W), dtype=bool)
        fill[rr, cc] = True
        for hole in part.interiors:
            hxy = np.asarray(hole.coords)
            rr, cc = draw_polygon(hxy[:, 1], hxy[:, 0], shape=(H, W))
            fill[rr, cc] = False
        out |= fill
    return out
