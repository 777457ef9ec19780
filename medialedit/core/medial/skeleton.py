"""The exact skeleton (medial axis) of a polygonal figure with its radial function, as an array-based graph.

``build_skeleton(figure)`` takes the segment Voronoi diagram of the figure's sites (:mod:`medialedit.core.medial.voronoi`),
keeps its primary edges inside the figure, merges the chains through degree-2 Voronoi vertices into graph edges
and samples them: straight pieces by their two ends, parabolic pieces (a vertex against a side) from their focus
and directrix so that no chord strays more than 0.05 px from the arc. Every sample carries its exact radius, the
distance to its generating sites. Coordinates are pixels, x = column, y = row.

Graph nodes: Voronoi vertices whose circle touches the boundary at three or more points, and the ends (radius 0,
at the convex corners). A graph edge runs from node u to node v through its pieces (Voronoi edges), each piece
with its two generating sites, (left, right) as seen going from u to v in (x, y) numbers.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from medialedit.core.errors import SkeletonError
from medialedit.core.medial.graph import chains, incidence
from medialedit.core.medial.parabola import project_on_arc, sample_arcs
from medialedit.core.medial.voronoi import _point_segment_distance, voronoi_diagram

#: Largest distance (px) between a parabolic arc and the chords of its samples.
CHORD_TOLERANCE = 0.05
# The sampling aims a little below the promise, for the rounding of the last digits.
_SAMPLE_TOLERANCE = 0.04
# Spacing (px) of the helper points along chords in the nearest-point search tree.
_TREE_SPACING = 2.0


@dataclass(frozen=True, eq=False)
class SkeletonPoint:
    """A point of the skeleton: a node, or a point inside an edge.

    ``x, y`` in pixels, ``r`` the radius of its maximal circle, ``node`` the node number when it is a node,
    ``edge`` and ``piece`` when it lies inside an edge, ``distance`` from the query point, ``tangents`` (K, 2)
    the points where its circle touches the boundary (feet of the perpendiculars onto ``sites``).
    """

    x: float
    y: float
    r: float
    node: int | None
    edge: int | None
    piece: int | None
    distance: float
    tangents: np.ndarray
    sites: tuple[int, ...]

    @property
    def xy(self) -> np.ndarray:
        """The point as an array (x, y)."""
        return np.array([self.x, self.y])

    def _key(self) -> tuple:
        return (self.node, self.edge, self.x, self.y)

    def __eq__(self, other: object) -> bool:
        """The same place of the skeleton: the same vertex, or the same point inside the same edge."""
        return isinstance(other, SkeletonPoint) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())


@dataclass(frozen=True, eq=False)
class Side:
    """A direction to leave a skeleton point: along ``edge`` towards node ``towards``.

    ``sites`` are the two sites generating the piece at the point on that side, ordered (left, right) as seen
    travelling in this direction in (x, y) numbers (on screen, with y down, left and right swap); ``tangents``
    are the feet of the perpendiculars from the point onto them, in the same order. ``forward`` is True when
    the direction follows the edge's samples (from u to v); it tells the two directions of a loop edge apart.
    """

    edge: int
    towards: int
    sites: tuple[int, int]
    tangents: np.ndarray
    forward: bool = True

    def _key(self) -> tuple:
        return (int(self.edge), int(self.towards), bool(self.forward))

    def __eq__(self, other: object) -> bool:
        """The same direction along the same edge (a loop edge has two)."""
        return isinstance(other, Side) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())


@dataclass(frozen=True, eq=False)
class Walk:
    """The depth-first walk of method.md step 3.3 (the fragment cut off at a point on one side).

    ``edges``: whole edges of the fragment; ``partial_edge``: the edge the point lies inside, when it does (only
    its part on the side's end belongs to the fragment); ``nodes``: the nodes reached (the point's own node is
    not among them); ``returned``: the walk came back to the point (it lies on a loop around a hole).
    """

    edges: np.ndarray
    partial_edge: int | None
    nodes: np.ndarray
    returned: bool


@dataclass(frozen=True, eq=False)
class Skeleton:
    """The full skeleton of a figure (see the module docstring and docs/architecture.md). Immutable.

    Arrays (pixels): ``nodes (N, 2)``, ``node_radius (N,)``, ``node_degree (N,)`` (a loop edge counts twice),
    ``edge_nodes (E, 2)``, ``edge_offsets (E + 1,)`` into ``points (P, 3)`` rows (x, y, r), ``sites (S, 4)``
    rows (x0, y0, x1, y1), ``site_is_point (S,)``, and per piece ``piece_edge (Q,)``, ``piece_sites (Q, 2)``
    (left, right going from u to v), ``piece_curved (Q,)``, ``piece_offsets (Q + 1,)``: piece q starts at
    ``points[piece_offsets[q]]`` and ends at ``points[piece_offsets[q + 1]]`` when another piece of the same edge
    follows, at the edge's last point otherwise (see :meth:`piece_points`). Sites ``0 .. S/2-1`` are the
    figure's sides, ``S/2 + i`` the point site at the start of side ``i``.

    ``figure`` is the figure exactly as it went into the Voronoi stage: the input itself for integer vertices,
    otherwise the input snapped to the 1/1024 px grid (and made valid again), within 1/1448 px of it.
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
        return len(self.nodes)

    @property
    def n_edges(self) -> int:
        return len(self.edge_nodes)

    def edge_points(self, e: int) -> np.ndarray:
        """(M, 3) samples (x, y, r) of edge e from node u to node v, both included."""
        return self.points[self.edge_offsets[e] : self.edge_offsets[e + 1]]

    def piece_points(self, q: int) -> np.ndarray:
        """(M, 3) samples of piece q from its start to its end (in the edge's direction), both included."""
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
        """(k,) the edges at a node (a loop edge appears twice)."""
        start, items = self._incidence
        return items[start[node] : start[node + 1]]

    def other_end(self, edge: int, node: int) -> int:
        """The node at the other end of ``edge`` from ``node``."""
        u, v = self.edge_nodes[edge]
        if node == u:
            return int(v)
        if node == v:
            return int(u)
        raise ValueError(f"node {node} is not an end of edge {edge}")

    def sites_of(self, edges) -> np.ndarray:
        """(k,) sorted numbers of the sites that generate any piece of the given edges."""
        edges = np.asarray(edges, dtype=np.int64).ravel()
        mask = np.zeros(self.n_edges, dtype=bool)
        mask[edges] = True
        return np.unique(self.piece_sites[mask[self.piece_edge]])

    def components(self) -> np.ndarray:
        """(N,) the connected component of each node, numbered from 0."""
        n = self.n_nodes
        u, v = self.edge_nodes[:, 0], self.edge_nodes[:, 1]
        graph = coo_matrix((np.ones(len(u)), (u, v)), shape=(n, n))
        return connected_components(graph, directed=False)[1]

    def cycle_count(self) -> int:
        """Number of independent cycles of the graph: E - N + (number of components)."""
        comps = self.components()
        c = int(comps.max()) + 1 if len(comps) else 0
        return self.n_edges - self.n_nodes + c

    # ------------------------------------------------------------------------------------------ sites
    def feet(self, xy: np.ndarray, sites) -> np.ndarray:
        """(k, 2) feet of the perpendiculars from the point xy onto the given sites (a point site: itself)."""
        s = self.sites[np.asarray(sites, dtype=np.int64)]
        a = s[:, 0:2]
        ab = s[:, 2:4] - a
        ll = (ab * ab).sum(axis=1)
        t = np.where(ll > 0, ((xy - a) * ab).sum(axis=1) / np.where(ll > 0, ll, 1.0), 0.0)
        return a + np.clip(t, 0.0, 1.0)[:, None] * ab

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
        """The sites the node's circle touches (those of the pieces at the node)."""
        ps = [p for p, _ in self._node_pieces(node)]
        return tuple(int(s) for s in np.unique(self.piece_sites[ps]))

    def node_point(self, node: int, distance: float = 0.0) -> SkeletonPoint:
        """The skeleton point of a node."""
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
    def _chord_tree(self) -> tuple[cKDTree, np.ndarray, np.ndarray]:
        """Helper points along every chord (at most ``_TREE_SPACING`` apart), their chord, the chords' starts."""
        P = len(self.points)
        edge_of_point = np.repeat(np.arange(self.n_edges), np.diff(self.edge_offsets))
        i = np.arange(P - 1)
        starts = i[edge_of_point[:-1] == edge_of_point[1:]]
        a = self.points[starts, :2]
        b = self.points[starts + 1, :2]
        m = np.maximum(1, np.ceil(np.hypot(*(b - a).T) / _TREE_SPACING).astype(np.int64))
        chord = np.repeat(np.arange(len(starts)), m + 1)
        k = np.arange(len(chord)) - np.repeat(np.cumsum(m + 1) - (m + 1), m + 1)
        t = (k / m[chord])[:, None]
        xy = a[chord] * (1 - t) + b[chord] * t
        return cKDTree(xy), chord, starts

    def nearest_point(self, x: float, y: float, *, snap: float = 0.0) -> SkeletonPoint:
        """The skeleton point nearest to (x, y) (pixels).

        A node when one lies within ``snap`` pixels of the query, otherwise the exact nearest point of the
        skeleton (on the true straight or parabolic piece), which is a node only when that is the nearest.
        """
        q = np.array([float(x), float(y)])
        dn, kn = self._node_tree.query(q)
        if snap > 0 and dn <= snap:
            return self.node_point(int(kn), dn)
        tree, chord, starts = self._chord_tree
        if len(starts) == 0:
            return self.node_point(int(kn), dn)
        d0, _ = tree.query(q)
        near = np.unique(chord[tree.query_ball_point(q, d0 + 0.5 * _TREE_SPACING + 1e-9)])
        a = self.points[starts[near], :2]
        b = self.points[starts[near] + 1, :2]
        ab = b - a
        ll = (ab * ab).sum(axis=1)
        t = np.clip(((q - a) * ab).sum(axis=1) / np.where(ll > 0, ll, 1.0), 0.0, 1.0)
        dc = np.hypot(*(a + t[:, None] * ab - q).T)
        cand = near[dc <= dc.min() + 2 * CHORD_TOLERANCE + 1e-9]
        pieces = np.unique(np.searchsorted(self.piece_offsets, starts[cand], side="right") - 1)
        best = None
        for p in pieces.tolist():
            pt, tp = self._project_on_piece(p, q)
            d = float(np.hypot(*(pt - q)))
            if best is None or d < best[0]:
                best = (d, p, pt, tp)
        d, p, pt, tp = best
        e = int(self.piece_edge[p])
        offs = self._edge_pieces
        if dn <= d:
            return self.node_point(int(kn), dn)
        if tp == 0.0 and p == offs[e]:
            return self.node_point(int(self.edge_nodes[e, 0]), d)
        if tp == 1.0 and p == offs[e + 1] - 1:
            return self.node_point(int(self.edge_nodes[e, 1]), d)
        sites = tuple(int(s) for s in self.piece_sites[p])
        r = self._radius_at(p, pt)
        return SkeletonPoint(
            x=float(pt[0]), y=float(pt[1]), r=r, node=None, edge=e, piece=int(p), distance=d,
            tangents=self.feet(pt, sites), sites=sites,
        )

    def _piece_ends(self, p: int) -> tuple[np.ndarray, np.ndarray]:
        pts = self.piece_points(p)
        return pts[0, :2], pts[-1, :2]

    def _project_on_piece(self, p: int, q: np.ndarray) -> tuple[np.ndarray, float]:
        """The point of piece p nearest to q and its parameter in [0, 1] (0 = the piece's start)."""
        p0, p1 = self._piece_ends(p)
        if self.piece_curved[p]:
            focus, seg = self._focus_and_directrix(p)
            return project_on_arc(q, p0, p1, focus, seg[0:2], seg[2:4])
        ab = p1 - p0
        ll = float(ab @ ab)
        t = 0.0 if ll == 0 else float(np.clip((q - p0) @ ab / ll, 0.0, 1.0))
        return (p0 if t == 0.0 else p1 if t == 1.0 else p0 + t * ab), t

    def _focus_and_directrix(self, p: int) -> tuple[np.ndarray, np.ndarray]:
        s0, s1 = self.piece_sites[p]
        if self.site_is_point[s0]:
            return self.sites[s0, 0:2], self.sites[s1]
        return self.sites[s1, 0:2], self.sites[s0]

    def _radius_at(self, p: int, xy: np.ndarray) -> float:
        """Exact radius at a point of piece p: its distance to the generating sites (the point site if any)."""
        s0, s1 = self.piece_sites[p]
        s = s1 if self.site_is_point[s1] and not self.site_is_point[s0] else s0
        return float(_point_segment_distance(xy[None], self.sites[s][None])[0])

    def sides(self, point: SkeletonPoint) -> list[Side]:
        """The directions one can leave ``point`` in: one per edge end at a node, two inside an edge."""
        xy = point.xy
        out = []
        if point.node is not None:
            for p, forward in self._node_pieces(point.node):
                e = int(self.piece_edge[p])
                sites = self._oriented_sites(p, forward)
                towards = int(self.edge_nodes[e, 1] if forward else self.edge_nodes[e, 0])
                out.append(Side(e, towards, sites, self.feet(xy, sites), forward))
            return out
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
        """Depth-first walk from the far end of ``side`` with ``point`` blocked (method.md step 3.3)."""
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
        seen_edges = {e}
        seen_nodes = {far}
        stack = [far]
        returned = False
        start, items = self._incidence
        en = self.edge_nodes
        while stack:
            n = stack.pop()
            for f in items[start[n] : start[n + 1]].tolist():
                if f in seen_edges:
                    continue
                seen_edges.add(f)
                m = int(en[f, 1] if en[f, 0] == n else en[f, 0])
                if m == blocked:
                    returned = True
                    continue
                if m not in seen_nodes:
                    seen_nodes.add(m)
                    stack.append(m)
        if partial is not None:
            seen_edges.discard(e)
        return Walk(
            edges=np.array(sorted(seen_edges), dtype=np.int64),
            partial_edge=partial,
            nodes=np.array(sorted(seen_nodes), dtype=np.int64),
            returned=returned,
        )

    def check(self) -> None:
        """Raise :class:`SkeletonError` when an invariant does not hold (see :func:`_checks.check_skeleton`)."""
        from medialedit.core.medial.checks import check_skeleton

        check_skeleton(self)


def build_skeleton(figure) -> Skeleton:
    """The full (never pruned) skeleton of a figure.

    Parameters
    ----------
    figure : shapely Polygon or MultiPolygon in pixels (x = column, y = row); several components and holes are
        fine.

    Raises
    ------
    FigureError : an unusable figure (empty, NaN, coordinates too large).
    SkeletonError : input or diagram that fails the exact checks even after repair (never a wrong skeleton).
    """
    import time

    t0 = time.perf_counter()
    dg = voronoi_diagram(figure)
    t1 = time.perf_counter()
    inp = dg.input
    sc = inp.scale
    sites = inp.sites()
    site_is_point = np.arange(len(sites)) >= inp.n
    vertices, dpieces = _split_boundary_vertices(dg.vertices, dg.pieces, dg.piece_sites, sites)
    ch = chains(len(vertices), dpieces)
    order, flip = ch.piece_order, ch.piece_flip
    Q = len(order)
    ends = dpieces[order]
    ends = np.where(flip[:, None], ends[:, ::-1], ends)
    psites = dg.piece_sites[order]
    psites = np.where(flip[:, None], psites[:, ::-1], psites)  # (left, right) as seen from u to v
    curved = dg.curved[order]
    p0 = vertices[ends[:, 0]]
    p1 = vertices[ends[:, 1]]

    # samples of every piece, piece after piece: straight ones by their ends, arcs from focus and directrix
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
    sample_piece = np.repeat(np.arange(Q), counts)
    r = _point_segment_distance(xy, sites[radius_site[sample_piece]])

    # drop each non-first piece's start: it is the previous piece's end
    E = len(ch.edge_nodes)
    piece_edge = np.repeat(np.arange(E), np.diff(ch.edge_piece_offsets))
    is_first = np.zeros(Q, dtype=bool)
    is_first[ch.edge_piece_offsets[:-1]] = True
    keep = np.ones(len(xy), dtype=bool)
    keep[first[~is_first]] = False
    new_index = np.cumsum(keep) - 1
    piece_offsets = np.append(new_index[first], int(keep.sum()))
    points = np.column_stack([xy[keep], r[keep]]) / sc
    edge_offsets = np.append(piece_offsets[ch.edge_piece_offsets[:-1]], len(points))

    edge_nodes = ch.edge_nodes.copy()
    N = len(ch.node_vertex)
    nodes = vertices[ch.node_vertex] / sc
    node_radius = np.zeros(N)
    node_radius[edge_nodes[:, 0]] = points[edge_offsets[:-1], 2]
    node_radius[edge_nodes[:, 1]] = points[edge_offsets[1:] - 1, 2]
    # one radius per node, the same in every edge that ends there
    points[edge_offsets[:-1], 2] = node_radius[edge_nodes[:, 0]]
    points[edge_offsets[1:] - 1, 2] = node_radius[edge_nodes[:, 1]]
    node_degree = np.bincount(edge_nodes.ravel(), minlength=N)
    t2 = time.perf_counter()
    arrays = dict(
        nodes=nodes, node_radius=node_radius, node_degree=node_degree, edge_nodes=edge_nodes,
        edge_offsets=edge_offsets, points=points, sites=sites / sc, site_is_point=site_is_point,
        piece_edge=piece_edge, piece_sites=psites, piece_offsets=piece_offsets, piece_curved=curved,
    )
    for a in arrays.values():
        a.setflags(write=False)
    if N == 0 or E == 0:
        raise SkeletonError("the figure has no skeleton")
    return Skeleton(
        figure=inp.figure, scale=sc, timings={"voronoi": t1 - t0, "graph": t2 - t1}, **arrays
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
    r = _point_segment_distance(vertices[inc_vertex], sites[piece_sites[inc_piece, 0]])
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
