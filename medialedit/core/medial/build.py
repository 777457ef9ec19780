"""Building the skeleton of a figure: the kept part of the segment Voronoi diagram merged into graph edges and
sampled (straight pieces by their ends, parabolic pieces to the chord tolerance), natively when the extension
is built. The result is a :class:`~medialedit.core.medial.skeleton.Skeleton`.
"""

from __future__ import annotations

import time

import numpy as np

from medialedit import _native
from medialedit.core.errors import SkeletonError
from medialedit.core.medial.graph import Chains, chains
from medialedit.core.medial.parabola import sample_arcs
from medialedit.core.medial.skeleton import Skeleton
from medialedit.core.medial.voronoi import voronoi_diagram
from medialedit.core.shape import Figure, point_segment_distance

# The sampling aims a little below the promise, for the rounding of the last digits.
_SAMPLE_TOLERANCE = 0.04


def build_skeleton(figure: Figure) -> Skeleton:
    """The full (never pruned) skeleton of a figure (docs/method.md, step 2).

    Parameters
    ----------
    figure : Figure
        A shapely Polygon or MultiPolygon in pixels (x = column, y = row); several components and holes are
        fine.

    Returns
    -------
    Skeleton
        The exact medial axis with its radial function, as an array-based graph.

    Raises
    ------
    FigureError
        For an unusable figure (empty, NaN, coordinates too large).
    SkeletonError
        For input or a diagram that fails the exact checks even after repair (never a wrong skeleton).

    References
    ----------
    .. [1] L. M. Mestetskii, "Continuous morphology of binary images: figures, skeletons, circulars",
       Fizmatlit, 2009 (in Russian): the skeleton and radial function of a polygonal figure.
    .. [2] Boost.Polygon, Voronoi diagram of points and segments (A. Sydorchuk), through ``pyvoronoi``.
    """
    t0 = time.perf_counter()
    dg = voronoi_diagram(figure)
    t1 = time.perf_counter()
    inp = dg.input
    sc = inp.scale
    sites = inp.sites()
    site_is_point = np.arange(len(sites)) >= inp.n
    if _native.core is not None:  # the same steps in one C++ call (the cross-check tests compare both)
        names = ("nodes", "node_radius", "node_degree", "edge_nodes", "edge_offsets", "points", "piece_edge",
                 "piece_offsets", "piece_sites", "piece_curved")
        out = _native.core.skeleton_graph(dg.vertices, dg.pieces, dg.piece_sites, dg.curved, *inp.segments(), sc,
                                          _SAMPLE_TOLERANCE * sc)
        return _skeleton(inp, dict(zip(names, out, strict=True), sites=sites / sc, site_is_point=site_is_point),
                         t1 - t0, time.perf_counter() - t1)
    vertices, dpieces = _split_boundary_vertices(dg.vertices, dg.pieces, dg.piece_sites, sites)
    ch = chains(len(vertices), dpieces)
    order, flip = ch.piece_order, ch.piece_flip
    ends = dpieces[order]
    ends = np.where(flip[:, None], ends[:, ::-1], ends)
    psites = dg.piece_sites[order]
    psites = np.where(flip[:, None], psites[:, ::-1], psites)  # (left, right) as seen from u to v
    curved = dg.curved[order]
    xy, r, first = _sample_pieces(vertices[ends[:, 0]], vertices[ends[:, 1]], psites, curved, sites, site_is_point, sc)
    arrays = _graph_arrays(ch, vertices / sc, xy / sc, r / sc, first)
    arrays.update(sites=sites / sc, site_is_point=site_is_point, piece_sites=psites, piece_curved=curved)
    return _skeleton(inp, arrays, t1 - t0, time.perf_counter() - t1)


def _skeleton(inp, arrays: dict, voronoi_s: float, graph_s: float) -> Skeleton:
    """The skeleton of these arrays, made read-only; an empty graph is refused."""
    for a in arrays.values():
        a.setflags(write=False)
    if len(arrays["nodes"]) == 0 or len(arrays["edge_nodes"]) == 0:
        raise SkeletonError("the figure has no skeleton")
    return Skeleton(figure=inp.figure, scale=inp.scale, timings={"voronoi": voronoi_s, "graph": graph_s}, **arrays)


def _sample_pieces(
    p0: np.ndarray, p1: np.ndarray, psites: np.ndarray, curved: np.ndarray, sites: np.ndarray,
    site_is_point: np.ndarray, sc: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Samples of every piece, piece after piece, and their exact radii (scaled units): straight pieces by their
    ends, arcs from focus and directrix. Returns (xy, r, first): first[q] is piece q's first sample."""
    Q = len(p0)
    counts = np.full(Q, 2, dtype=np.int64)
    c = np.flatnonzero(curved)
    lp = site_is_point[psites[c, 0]]
    focus_site = np.where(lp, psites[c, 0], psites[c, 1])
    seg_site = np.where(lp, psites[c, 1], psites[c, 0])
    ccounts, cxy = sample_arcs(
        p0[c], p1[c], sites[focus_site, 0:2], sites[seg_site, 0:2], sites[seg_site, 2:4], _SAMPLE_TOLERANCE * sc
    )
    counts[c] = ccounts
    first = np.cumsum(counts) - counts
    xy = np.empty((int(counts.sum()), 2))
    xy[first] = p0
    xy[first + counts - 1] = p1
    if len(c):
        k = np.arange(len(cxy)) - np.repeat(np.cumsum(ccounts) - ccounts, ccounts)
        xy[np.repeat(first[c], ccounts) + k] = cxy
    radius_site = psites[:, 0].copy()
    radius_site[c] = focus_site
    s = sites[radius_site[np.repeat(np.arange(Q), counts)]]
    return xy, point_segment_distance(xy, s[:, 0:2], s[:, 2:4]), first


def _graph_arrays(ch: Chains, vertices: np.ndarray, xy: np.ndarray, r: np.ndarray, first: np.ndarray) -> dict:
    """The skeleton's node, edge, sample and piece arrays (pixels) from the chains and the pieces' samples.

    Each non-first piece's start is dropped (it is the previous piece's end), and every node gets one radius,
    the same in every edge that ends there.
    """
    Q = len(first)
    E = len(ch.edge_nodes)
    piece_edge = np.repeat(np.arange(E), np.diff(ch.edge_piece_offsets))
    is_first = np.zeros(Q, dtype=bool)
    is_first[ch.edge_piece_offsets[:-1]] = True
    keep = np.ones(len(xy), dtype=bool)
    keep[first[~is_first]] = False
    new_index = np.cumsum(keep) - 1
    piece_offsets = np.append(new_index[first], int(keep.sum()))
    points = np.column_stack([xy[keep], r[keep]])
    edge_offsets = np.append(piece_offsets[ch.edge_piece_offsets[:-1]], len(points))
    edge_nodes = ch.edge_nodes.copy()
    N = len(ch.node_vertex)
    node_radius = np.zeros(N)
    node_radius[edge_nodes[:, 0]] = points[edge_offsets[:-1], 2]
    node_radius[edge_nodes[:, 1]] = points[edge_offsets[1:] - 1, 2]
    points[edge_offsets[:-1], 2] = node_radius[edge_nodes[:, 0]]
    points[edge_offsets[1:] - 1, 2] = node_radius[edge_nodes[:, 1]]
    return dict(
        nodes=vertices[ch.node_vertex], node_radius=node_radius,
        node_degree=np.bincount(edge_nodes.ravel(), minlength=N), edge_nodes=edge_nodes,
        edge_offsets=edge_offsets, points=points, piece_edge=piece_edge, piece_offsets=piece_offsets,
    )


def _split_boundary_vertices(vertices: np.ndarray, pieces: np.ndarray, piece_sites: np.ndarray, sites: np.ndarray):
    """Give every piece end at a Voronoi vertex of radius 0 (a corner of the boundary) a vertex of its own.

    Where corners of several rings or parts coincide (parts touching at a point, a hole touching the exterior),
    the skeleton must not run through the corner: each piece ending there ends at its own end node.
    """
    Q = len(pieces)
    inc_piece = np.concatenate([np.arange(Q), np.arange(Q)])
    inc_end = np.concatenate([np.zeros(Q, dtype=np.int64), np.ones(Q, dtype=np.int64)])
    inc_vertex = pieces[inc_piece, inc_end]
    s = sites[piece_sites[inc_piece, 0]]
    r = point_segment_distance(vertices[inc_vertex], s[:, 0:2], s[:, 2:4])
    sel = np.flatnonzero(r == 0)
    if not len(sel):
        return vertices, pieces
    sel = sel[np.argsort(inc_vertex[sel], kind="stable")]
    first = np.concatenate([[True], inc_vertex[sel][1:] != inc_vertex[sel][:-1]])
    extra = sel[~first]
    if not len(extra):
        return vertices, pieces
    pieces = pieces.copy()
    pieces[inc_piece[extra], inc_end[extra]] = len(vertices) + np.arange(len(extra))
    return np.vstack([vertices, vertices[inc_vertex[extra]]]), pieces
