"""The exact skeleton (medial axis) of a polygonal figure with its radial function, as an array-based graph.

``build_skeleton(figure)`` takes the segment Voronoi diagram of the figure's sites
(:mod:`medialedit.core.medial.voronoi`), keeps its primary edges inside the figure, merges the chains through
degree-2 Voronoi vertices into graph edges and samples them: straight pieces by their two ends, parabolic pieces
(a vertex against a side) from their focus and directrix so that no chord strays more than 0.05 px from the arc
(:data:`~medialedit.core.medial.parabola.CHORD_TOLERANCE`). The point-and-direction values live in
:mod:`medialedit.core.medial.points`, the nearest-point search in :mod:`medialedit.core.medial.nearest`.
Every sample carries its exact radius, the distance to its generating sites. Coordinates are pixels, x = column,
y = row.

Graph nodes: Voronoi vertices whose circle touches the boundary at three or more points, and the ends (radius 0,
at the convex corners). A graph edge runs from node u to node v through its pieces (Voronoi edges), each piece
with its two generating sites, (left, right) as seen going from u to v in (x, y) numbers.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from medialedit import _native
from medialedit.core.errors import SkeletonError
from medialedit.core.medial.checks import check_skeleton
from medialedit.core.medial.graph import Chains, chains, incidence
from medialedit.core.medial.nearest import ChordTree, chord_tree, nearest_point
from medialedit.core.medial.parabola import sample_arcs
from medialedit.core.medial.points import Side, SkeletonPoint, Walk
from medialedit.core.medial.voronoi import voronoi_diagram
from medialedit.core.shape import Figure, point_segment_distance, project_on_segments

# The sampling aims a little below the promise, for the rounding of the last digits.
_SAMPLE_TOLERANCE = 0.04
#: Nodes a walk visits depth-first before it switches to one connected-components pass.
_WALK_DEPTH_FIRST = 48


@dataclass(frozen=True, eq=False)
class Skeleton:
    """The full skeleton of a figure (see the module docstring and docs/architecture.md). Immutable.

    Made by :func:`build_skeleton`. All coordinates are pixels.

    Parameters
    ----------
    figure : Polygon or MultiPolygon
        The figure exactly as it went into the Voronoi stage: the input itself for integer vertices,
        otherwise the input snapped to the 1/1024 px grid (and made valid again), within 1/1448 px of it.
    nodes : ndarray (N, 2)
        The graph's nodes.
    node_radius : ndarray (N,)
        The radius of each node's maximal circle.
    node_degree : ndarray (N,) int
        Edges at each node (a loop edge counts twice).
    edge_nodes : ndarray (E, 2) int
        The nodes (u, v) of each edge.
    edge_offsets : ndarray (E + 1,) int
        Edge e's samples are ``points[edge_offsets[e]:edge_offsets[e + 1]]``, from u to v, both included.
    points : ndarray (P, 3)
        The samples (x, y, r) of all edges.
    sites : ndarray (S, 4)
        Rows (x0, y0, x1, y1) of the boundary sites: ``0 .. S/2-1`` are the figure's segments, ``S/2 + i`` the
        point site at the start of segment ``i``.
    site_is_point : ndarray (S,) bool
        Which sites are points.
    piece_edge : ndarray (Q,) int
        The edge of each piece (pieces are sorted by edge).
    piece_sites : ndarray (Q, 2) int
        The two sites of each piece, (left, right) going from u to v.
    piece_offsets : ndarray (Q + 1,) int
        Piece q starts at ``points[piece_offsets[q]]`` and ends at ``points[piece_offsets[q + 1]]`` when
        another piece of the same edge follows, at the edge's last point otherwise (see :meth:`piece_points`).
    piece_curved : ndarray (Q,) bool
        Which pieces are parabolic.
    scale : float, default 1.0
        The scale of the Voronoi stage's integer input (1 or 1024).
    timings : dict, optional
        Seconds spent in each part of :func:`build_skeleton`, for reports.
    """

    figure: shapely.Polygon | shapely.MultiPolygon
    nodes: np.ndarray
    node_radius: np.ndarray
    node_degree: np.ndarray
    edge_nodes: np.ndarray
    edge_offsets: np.ndarray
    points: np.ndarray
    sites: np.ndarray
    site_is_point: np.ndarray
    piece_edge: np.ndarray
    piece_sites: np.ndarray
    piece_offsets: np.ndarray
    piece_curved: np.ndarray
    scale: float = 1.0
    timings: dict = field(default_factory=dict, compare=False)

    # ------------------------------------------------------------------------------------------ basics
    @property
    def n_nodes(self) -> int:
        """The number of nodes N."""
        return len(self.nodes)

    @property
    def n_edges(self) -> int:
        """The number of edges E."""
        return len(self.edge_nodes)

    def edge_points(self, e: int) -> np.ndarray:
        """The samples of edge ``e`` from node u to node v, both included.

        Parameters
        ----------
        e : int
            The edge.

        Returns
        -------
        ndarray (M, 3)
            Rows (x, y, r), a view into :attr:`points`.
        """
        return self.points[self.edge_offsets[e] : self.edge_offsets[e + 1]]

    def piece_points(self, q: int) -> np.ndarray:
        """The samples of piece ``q`` from its start to its end (in the edge's direction), both included.

        Parameters
        ----------
        q : int
            The piece.

        Returns
        -------
        ndarray (M, 3)
            Rows (x, y, r).
        """
        e = self.piece_edge[q]
        stop = min(self.piece_offsets[q + 1] + 1, self.edge_offsets[e + 1])
        return self.points[self.piece_offsets[q] : stop]

    @cached_property
    def _edge_pieces(self) -> np.ndarray:
        """(E + 1,) offsets: edge e's pieces are ``edge_pieces[e]:edge_pieces[e+1]`` (pieces are edge-sorted)."""
        return np.searchsorted(self.piece_edge, np.arange(self.n_edges + 1))

    @cached_property
    def _incidence(self) -> tuple[np.ndarray, np.ndarray]:
        return incidence(self.n_nodes, self.edge_nodes[:, 0], self.edge_nodes[:, 1])

    def edges_at(self, node: int) -> np.ndarray:
        """The edges at a node (a loop edge appears twice).

        Parameters
        ----------
        node : int
            The node.

        Returns
        -------
        ndarray (k,) int
            The edge numbers.
        """
        start, items = self._incidence
        return items[start[node] : start[node + 1]]

    def other_end(self, edge: int, node: int) -> int:
        """The node at the other end of ``edge`` from ``node``.

        Parameters
        ----------
        edge : int
            The edge.
        node : int
            One of its ends.

        Returns
        -------
        int
            The other end (``node`` itself for a loop edge).

        Raises
        ------
        ValueError
            When ``node`` is not an end of ``edge``.
        """
        u, v = self.edge_nodes[edge]
        if node == u:
            return int(v)
        if node == v:
            return int(u)
        raise ValueError(f"node {node} is not an end of edge {edge}")

    def sites_of(self, edges: np.ndarray | Sequence[int]) -> np.ndarray:
        """The sites that generate any piece of the given edges.

        Parameters
        ----------
        edges : array_like of int
            Edge numbers.

        Returns
        -------
        ndarray (k,) int
            The site numbers, sorted.
        """
        edges = np.asarray(edges, dtype=np.int64).ravel()
        mask = np.zeros(self.n_edges, dtype=bool)
        mask[edges] = True
        return np.unique(self.piece_sites[mask[self.piece_edge]])

    def components(self) -> np.ndarray:
        """The connected component of each node.

        Returns
        -------
        ndarray (N,) int
            Component labels, numbered from 0.
        """
        n = self.n_nodes
        u, v = self.edge_nodes[:, 0], self.edge_nodes[:, 1]
        graph = coo_matrix((np.ones(len(u)), (u, v)), shape=(n, n))
        return connected_components(graph, directed=False)[1]

    def cycle_count(self) -> int:
        """The number of independent cycles of the graph: E - N + (number of components).

        Returns
        -------
        int
            One per hole of the figure, for a correct skeleton.
        """
        comps = self.components()
        c = int(comps.max()) + 1 if len(comps) else 0
        return self.n_edges - self.n_nodes + c

    # ------------------------------------------------------------------------------------------ sites
    def feet(self, xy: np.ndarray, sites: Sequence[int] | np.ndarray) -> np.ndarray:
        """The feet of the perpendiculars from a point onto the given sites (a point site: itself).

        Parameters
        ----------
        xy : ndarray (2,)
            The point.
        sites : array_like of int
            Site numbers.

        Returns
        -------
        ndarray (k, 2)
            One foot per site, in the order given.
        """
        s = self.sites[np.asarray(sites, dtype=np.int64)]
        return project_on_segments(xy, s[:, 0:2], s[:, 2:4])[0]

    def _node_pieces(self, node: int) -> list[tuple[int, bool]]:
        """(piece, leaves forward) of the pieces at a node: an edge's first piece if it starts there, its last
        if it ends there."""
        out = []
        offs = self._edge_pieces
        for e in np.unique(self.edges_at(node)).tolist():
            u, v = self.edge_nodes[e]
            if u == node:
                out.append((int(offs[e]), True))
            if v == node:
                out.append((int(offs[e + 1] - 1), False))
        return out

    def node_sites(self, node: int) -> tuple[int, ...]:
        """The sites the node's circle touches (those of the pieces at the node).

        Parameters
        ----------
        node : int
            The node.

        Returns
        -------
        tuple of int
            The site numbers, sorted.
        """
        ps = [p for p, _ in self._node_pieces(node)]
        return tuple(int(s) for s in np.unique(self.piece_sites[ps]))

    def node_point(self, node: int, distance: float = 0.0) -> SkeletonPoint:
        """The skeleton point of a node.

        Parameters
        ----------
        node : int
            The node.
        distance : float, default 0.0
            Recorded as the point's distance from a query.

        Returns
        -------
        SkeletonPoint
            The node as a point, with its tangent points.
        """
        xy = self.nodes[node]
        sites = self.node_sites(node)
        return SkeletonPoint(
            x=float(xy[0]), y=float(xy[1]), r=float(self.node_radius[node]), node=int(node), edge=None,
            piece=None, distance=float(distance), tangents=self.feet(xy, sites), sites=sites,
        )

    # ------------------------------------------------------------------------------------------ queries
    @cached_property
    def _node_tree(self) -> cKDTree:
        return cKDTree(self.nodes)

    @cached_property
    def _chord_tree(self) -> ChordTree:
        return chord_tree(self.points, self.edge_offsets)

    def nearest_point(self, x: float, y: float, *, snap: float = 0.0) -> SkeletonPoint:
        """The skeleton point nearest to (x, y) (pixels).

        A node when one lies within ``snap`` pixels of the query, otherwise the exact nearest point of the
        skeleton (on the true straight or parabolic piece), which is a node only when that is the nearest.
        The search itself is :func:`medialedit.core.medial.nearest.nearest_point`.

        Parameters
        ----------
        x, y : float
            The query point, in pixels.
        snap : float, default 0.0
            A node within this distance wins.

        Returns
        -------
        SkeletonPoint
            The point, with its distance from (x, y).
        """
        return nearest_point(self, x, y, snap=snap)

    def sides(self, point: SkeletonPoint) -> list[Side]:
        """The directions one can leave ``point`` in: one per edge end at a node, two inside an edge.

        Parameters
        ----------
        point : SkeletonPoint
            A point of this skeleton.

        Returns
        -------
        list of Side
            At a node, in the order of its pieces; inside an edge, towards v first.
        """
        xy = point.xy
        out = []
        if point.node is not None:
            for p, forward in self._node_pieces(point.node):
                e = int(self.piece_edge[p])
                sites = self._oriented_sites(p, forward)
                towards = int(self.edge_nodes[e, 1] if forward else self.edge_nodes[e, 0])
                out.append(Side(e, towards, sites, self.feet(xy, sites), forward))
            return out
        assert point.edge is not None and point.piece is not None  # not a node: a point inside an edge
        e, p = int(point.edge), int(point.piece)
        for forward in (True, False):
            sites = self._oriented_sites(p, forward)
            towards = int(self.edge_nodes[e, 1] if forward else self.edge_nodes[e, 0])
            out.append(Side(e, towards, sites, self.feet(xy, sites), forward))
        return out

    def _oriented_sites(self, p: int, forward: bool) -> tuple[int, int]:
        left, right = (int(s) for s in self.piece_sites[p])
        return (left, right) if forward else (right, left)

    def walk(self, point: SkeletonPoint, side: Side) -> Walk:
        """Depth-first walk from the far end of ``side`` with ``point`` blocked (docs/method.md step 3.3).

        Parameters
        ----------
        point : SkeletonPoint
            The joint.
        side : Side
            One of ``self.sides(point)``.

        Returns
        -------
        Walk
            The fragment's edges and nodes, and whether the walk came back to the point.

        Raises
        ------
        ValueError
            When a point inside an edge is given a side along another edge.
        """
        e = int(side.edge)
        u, v = (int(k) for k in self.edge_nodes[e])
        far = int(side.towards)
        if point.node is not None:
            blocked = int(point.node)
            partial = None
        else:
            if point.edge != e:
                raise ValueError("the side does not belong to the point's edge")
            blocked = u if side.forward else v
            partial = e
        if u == v:  # a loop edge: leaving along it comes straight back
            edges = np.array([] if partial is not None else [e], dtype=np.int64)
            return Walk(edges=edges, partial_edge=partial, nodes=np.array([u]), returned=True)
        walked = self._walk_depth_first(e, far, blocked)
        seen, returned = walked if walked is not None else self._walk_components(e, far, blocked)
        edges = seen[self.edge_nodes[:, 0]] | seen[self.edge_nodes[:, 1]]
        edges[e] = partial is None
        return Walk(
            edges=np.flatnonzero(edges).astype(np.int64),
            partial_edge=partial,
            nodes=np.flatnonzero(seen).astype(np.int64),
            returned=returned,
        )

    def _walk_depth_first(self, e: int, far: int, blocked: int) -> tuple[np.ndarray, bool] | None:
        """(nodes reached, came back) of a depth-first walk from ``far`` that never enters ``blocked`` nor
        takes edge ``e``; None once it has reached :data:`_WALK_DEPTH_FIRST` nodes (a large fragment: the
        components pass is then faster, and gives the same)."""
        start, items = self._incidence
        en = self.edge_nodes
        seen = np.zeros(self.n_nodes, dtype=bool)
        seen[far] = True
        taken = {e}
        stack, count, returned = [far], 1, False
        while stack:
            n = stack.pop()
            for f in items[start[n] : start[n + 1]].tolist():
                if f in taken:
                    continue
                taken.add(f)
                m = int(en[f, 1] if en[f, 0] == n else en[f, 0])
                if m == blocked:
                    returned = True
                elif not seen[m]:
                    seen[m] = True
                    stack.append(m)
                    count += 1
                    if count > _WALK_DEPTH_FIRST:
                        return None
        return seen, returned

    def _walk_components(self, e: int, far: int, blocked: int) -> tuple[np.ndarray, bool]:
        """The same as :meth:`_walk_depth_first`, at any size: the nodes reached are the connected component of
        ``far`` once the blocked node's edges are gone, and the walk comes back when an edge other than ``e``
        joins one of them to the blocked node."""
        en = self.edge_nodes
        off = (en[:, 0] != blocked) & (en[:, 1] != blocked)
        n = self.n_nodes
        graph = coo_matrix((np.ones(int(off.sum())), (en[off, 0], en[off, 1])), shape=(n, n))
        labels = connected_components(graph, directed=False)[1]
        seen = labels == labels[far]
        back = (seen[en[:, 0]] | seen[en[:, 1]]) & ~off
        back[e] = False
        return seen, bool(back.any())

    def check(self) -> None:
        """Raise :class:`SkeletonError` when an invariant does not hold.

        See :func:`~medialedit.core.medial.checks.check_skeleton` for the list.

        Raises
        ------
        SkeletonError
            Naming the first invariant that fails.
        """
        check_skeleton(self)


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
