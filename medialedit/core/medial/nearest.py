"""The nearest point of a skeleton to a query point: exact, on the true straight or parabolic pieces.

A k-d tree over helper points along every chord between consecutive samples (at most ``TREE_SPACING`` apart)
finds the chords that can hold the nearest point; the pieces owning them are then projected on exactly (a
straight piece by clamped projection, an arc by solving its cubic, see
:func:`medialedit.core.medial.parabola.project_on_arc`). Chords stray at most ``CHORD_TOLERANCE`` from their
arcs, which bounds how far the candidates may be from the best chord.

Making the tree costs as much as a few hundred queries, and most skeletons are asked only once or twice (an
edit's joint on the skeleton before it): the first :data:`BRUTE_QUERIES` queries of a skeleton find the same
chords without it (:func:`_near_chords`: the nearest helper point of a chord is one of the two around the
query's projection on it), and the tree is made only when queries keep coming (the editor's hover).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from scipy.spatial import cKDTree

from medialedit.core.medial.parabola import CHORD_TOLERANCE, project_on_arc
from medialedit.core.medial.points import SkeletonPoint
from medialedit.core.shape import point_segment_distance, project_on_segments

if TYPE_CHECKING:
    from medialedit.core.medial.skeleton import Skeleton

#: Spacing (px) of the helper points along chords in the nearest-point search tree.
TREE_SPACING = 2.0
#: Queries of a skeleton answered without the tree (the tree is made for the next one).
BRUTE_QUERIES = 3


class ChordTree(NamedTuple):
    """Helper points along every chord of a skeleton, for nearest-chord queries.

    Parameters
    ----------
    tree : cKDTree
        The helper points.
    chord : (H,) int64 array
        The chord of each helper point (an index into ``starts``).
    starts : (C,) int64 array
        The first sample (an index into ``Skeleton.points``) of each chord; the chord ends at the next sample.
    """

    tree: cKDTree
    chord: np.ndarray
    starts: np.ndarray


def chord_starts(points: np.ndarray, edge_offsets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The chords between consecutive samples of the same edge, and how many parts their helper points cut them in.

    Parameters
    ----------
    points : (P, 3) array
        The skeleton's samples (x, y, r), edge after edge.
    edge_offsets : (E + 1,) int array
        Edge e's samples are ``points[edge_offsets[e]:edge_offsets[e + 1]]``.

    Returns
    -------
    starts : (C,) int64 array
        The first sample of each chord; the chord ends at the next sample.
    parts : (C,) int64 array
        Its helper points are ``a + (b - a) k / parts`` for k = 0 .. parts (at most ``TREE_SPACING`` apart).
    """
    n_edges = len(edge_offsets) - 1
    edge_of_point = np.repeat(np.arange(n_edges), np.diff(edge_offsets))
    i = np.arange(len(points) - 1)
    starts = i[edge_of_point[:-1] == edge_of_point[1:]]
    a = points[starts, :2]
    b = points[starts + 1, :2]
    return starts, np.maximum(1, np.ceil(np.hypot(*(b - a).T) / TREE_SPACING).astype(np.int64))


def chord_tree(points: np.ndarray, edge_offsets: np.ndarray) -> ChordTree:
    """The helper points along the chords between consecutive samples of the same edge.

    Parameters
    ----------
    points : (P, 3) array
        The skeleton's samples (x, y, r), edge after edge.
    edge_offsets : (E + 1,) int array
        Edge e's samples are ``points[edge_offsets[e]:edge_offsets[e + 1]]``.

    Returns
    -------
    ChordTree
        The tree, each helper point's chord and the chords' first samples.
    """
    starts, m = chord_starts(points, edge_offsets)
    a = points[starts, :2]
    b = points[starts + 1, :2]
    chord = np.repeat(np.arange(len(starts)), m + 1)
    k = np.arange(len(chord)) - np.repeat(np.cumsum(m + 1) - (m + 1), m + 1)
    t = (k / m[chord])[:, None]
    xy = a[chord] * (1 - t) + b[chord] * t
    return ChordTree(cKDTree(xy), chord, starts)


def nearest_point(sk: Skeleton, x: float, y: float, *, snap: float = 0.0) -> SkeletonPoint:
    """The skeleton point nearest to (x, y) (pixels); see :meth:`Skeleton.nearest_point`.

    Parameters
    ----------
    sk : Skeleton
        The skeleton to search.
    x, y : float
        The query point.
    snap : float, optional
        A node within this many pixels of the query is returned as it is.

    Returns
    -------
    SkeletonPoint
        A node when one lies within ``snap`` or is the nearest, otherwise the exact nearest point inside an edge.
    """
    q = np.array([float(x), float(y)])
    dn, kn = sk._node_tree.query(q)
    if (snap > 0 and dn <= snap) or len(_chords(sk)[0]) == 0:
        return sk.node_point(int(kn), dn)
    d, p, pt, tp = _nearest_on_pieces(sk, q)
    e = int(sk.piece_edge[p])
    offs = sk._edge_pieces
    if dn <= d:
        return sk.node_point(int(kn), dn)
    if tp == 0.0 and p == offs[e]:
        return sk.node_point(int(sk.edge_nodes[e, 0]), d)
    if tp == 1.0 and p == offs[e + 1] - 1:
        return sk.node_point(int(sk.edge_nodes[e, 1]), d)
    sites = tuple(int(s) for s in sk.piece_sites[p])
    return SkeletonPoint(
        x=float(pt[0]), y=float(pt[1]), r=radius_at(sk, p, pt), node=None, edge=e, piece=int(p), distance=d,
        tangents=sk.feet(pt, sites), sites=sites,
    )


def _chords(sk: Skeleton) -> tuple[np.ndarray, np.ndarray]:
    """:func:`chord_starts` of the skeleton, made once and kept on it."""
    cache = sk.__dict__
    if "_chords" not in cache:
        cache["_chords"] = chord_starts(sk.points, sk.edge_offsets)
    return cache["_chords"]


def _near_chords(sk: Skeleton, q: np.ndarray) -> np.ndarray:
    """The chords with a helper point within ``d0 + TREE_SPACING / 2`` of q, d0 the distance from q to the nearest
    helper point: what the tree finds, without the tree (for the first queries of a skeleton, see the module
    docstring). Helper points lie evenly along a chord, so the nearest one to q is one of the two around q's
    projection on the chord; they are made with the tree's own arithmetic."""
    starts, m = _chords(sk)
    if "_chord_tree" in sk.__dict__ or sk.__dict__.get("_brute_queries", 0) >= BRUTE_QUERIES:
        tree, chord, _ = sk._chord_tree
        d0, _ = tree.query(q)
        return np.unique(chord[tree.query_ball_point(q, d0 + 0.5 * TREE_SPACING + 1e-9)])
    sk.__dict__["_brute_queries"] = sk.__dict__.get("_brute_queries", 0) + 1
    a = sk.points[starts, :2]
    b = sk.points[starts + 1, :2]
    d = b - a
    length2 = d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]
    along = ((q[0] - a[:, 0]) * d[:, 0] + (q[1] - a[:, 1]) * d[:, 1]) / np.where(length2 > 0, length2, 1.0)
    k0 = np.clip(np.floor(np.clip(along, 0.0, 1.0) * m), 0, m)
    nearest2 = np.full(len(starts), np.inf)
    for k in (k0, np.minimum(k0 + 1, m)):
        t = (k / m)[:, None]
        h = a * (1 - t) + b * t
        nearest2 = np.minimum(nearest2, (h[:, 0] - q[0]) ** 2 + (h[:, 1] - q[1]) ** 2)
    r = np.sqrt(nearest2.min()) + 0.5 * TREE_SPACING + 1e-9
    return np.flatnonzero(nearest2 <= r * r)


def _nearest_on_pieces(sk: Skeleton, q: np.ndarray) -> tuple[float, int, np.ndarray, float]:
    """(distance, piece, point, parameter) of the nearest point of the pieces whose chords come near q."""
    starts, _ = _chords(sk)
    near = _near_chords(sk, q)
    a = sk.points[starts[near], :2]
    b = sk.points[starts[near] + 1, :2]
    dc = point_segment_distance(q, a, b)
    cand = near[dc <= dc.min() + 2 * CHORD_TOLERANCE + 1e-9]
    pieces = np.unique(np.searchsorted(sk.piece_offsets, starts[cand], side="right") - 1)
    best: tuple[float, int, np.ndarray, float] | None = None
    for p in pieces.tolist():
        pt, tp = project_on_piece(sk, p, q)
        d = float(np.hypot(*(pt - q)))
        if best is None or d < best[0]:
            best = (d, p, pt, tp)
    assert best is not None  # the nearest chord is always a candidate
    return best


def project_on_piece(sk: Skeleton, p: int, q: np.ndarray) -> tuple[np.ndarray, float]:
    """The point of piece p nearest to q and its parameter in [0, 1] (0 = the piece's start).

    Parameters
    ----------
    sk : Skeleton
        The skeleton holding the piece.
    p : int
        The piece.
    q : (2,) array
        The query point.

    Returns
    -------
    point : (2,) array
        The nearest point of the true piece (straight, or the parabolic arc).
    t : float
        Its parameter: 0 at the piece's start, 1 at its end (local x along the directrix for an arc).
    """
    pts = sk.piece_points(p)
    p0, p1 = pts[0, :2], pts[-1, :2]
    if sk.piece_curved[p]:
        focus, seg = _focus_and_directrix(sk, p)
        return project_on_arc(q, p0, p1, focus, seg[0:2], seg[2:4])
    foot, t = project_on_segments(q, p0, p1)
    tf = float(t)
    return (p0 if tf == 0.0 else p1 if tf == 1.0 else foot), tf


def _focus_and_directrix(sk: Skeleton, p: int) -> tuple[np.ndarray, np.ndarray]:
    s0, s1 = sk.piece_sites[p]
    if sk.site_is_point[s0]:
        return sk.sites[s0, 0:2], sk.sites[s1]
    return sk.sites[s1, 0:2], sk.sites[s0]


def radius_at(sk: Skeleton, p: int, xy: np.ndarray) -> float:
    """Exact radius at a point of piece p: its distance to the generating sites (the point site if any).

    Parameters
    ----------
    sk : Skeleton
        The skeleton holding the piece.
    p : int
        The piece.
    xy : (2,) array
        A point of the piece.

    Returns
    -------
    float
        The radius of the maximal circle at ``xy``.
    """
    s0, s1 = sk.piece_sites[p]
    s = s1 if sk.site_is_point[s1] and not sk.site_is_point[s0] else s0
    return float(point_segment_distance(xy, sk.sites[s, 0:2], sk.sites[s, 2:4]))
