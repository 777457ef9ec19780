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

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from medialedit.core.medial.checks import check_skeleton
from medialedit.core.medial.graph import incidence
from medialedit.core.medial.nearest import ChordTree, chord_tree, nearest_point
from medialedit.core.medial.points import Side, SkeletonPoint, Walk
from medialedit.core.medial.walk import walk_fragment
from medialedit.core.shape import project_point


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
        return project_point(float(xy[0]), float(xy[1]), self.sites[np.asarray(sites, dtype=np.int64)])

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
        return walk_fragment(self, point, side)

    def check(self) -> None:
        """Raise :class:`SkeletonError` when an invariant does not hold.

        See :func:`~medialedit.core.medial.checks.check_skeleton` for the list.

        Raises
        ------
        SkeletonError
            Naming the first invariant that fails.
        """
        check_skeleton(self)
