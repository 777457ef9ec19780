"""The invariants of a :class:`~medialedit.core.medial.skeleton.Skeleton`, checked on demand (tests, soak runs)."""

from __future__ import annotations

from typing import TYPE_CHECKING, NoReturn

import numpy as np
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from medialedit.core.errors import SkeletonError
from medialedit.core.shape import point_segment_distance, project_on_segments

if TYPE_CHECKING:
    from medialedit.core.medial.skeleton import Skeleton

#: Relative tolerance of radii against the distances to their sites (and of equidistance).
RADIUS_RTOL = 1e-6


def _fail(message: str) -> NoReturn:
    raise SkeletonError(f"skeleton check failed: {message}")


def check_skeleton(sk: Skeleton) -> None:
    """Raise SkeletonError unless the skeleton's arrays are consistent and its geometry is right.

    Checks: array shapes and offsets; each edge runs from its node u to its node v; degrees; every sample's
    radius equals its distance to both sites of its piece and to the whole boundary (relative ``RADIUS_RTOL``,
    absolute 1e-6 px); piece sites are (left, right) of the piece's direction; every sample lies in the figure;
    nodes of degree >= 3 touch >= 3 sites, all at the same distance; independent cycles = holes in each
    component, and one component per part of the figure.

    Parameters
    ----------
    sk : Skeleton
        The skeleton to check.

    Raises
    ------
    SkeletonError
        Naming the first check that fails.
    """
    _check_arrays(sk)
    _check_radii(sk)
    _check_sides(sk)
    _check_inside(sk)
    _check_branch_nodes(sk)
    _check_cycles(sk)


def _check_arrays(sk: Skeleton) -> None:
    """Shapes, offsets and orders of the arrays; edges run from their node u to their node v; degrees."""
    N, E, P = len(sk.nodes), len(sk.edge_nodes), len(sk.points)
    Q = len(sk.piece_edge)
    if sk.edge_offsets.shape != (E + 1,) or sk.piece_offsets.shape != (Q + 1,):
        _fail("offset arrays have wrong lengths")
    if sk.edge_offsets[0] != 0 or sk.edge_offsets[-1] != P or np.any(np.diff(sk.edge_offsets) < 2):
        _fail("edge offsets are not increasing by at least two samples")
    if np.any(np.diff(sk.piece_offsets) < 1) or np.any(np.diff(sk.piece_edge) < 0):
        _fail("pieces are not in edge order")
    if not np.all(np.isfinite(sk.points)) or np.any(sk.points[:, 2] < 0):
        _fail("a sample is not finite or has a negative radius")
    u, v = sk.edge_nodes[:, 0], sk.edge_nodes[:, 1]
    first, last = sk.points[sk.edge_offsets[:-1]], sk.points[sk.edge_offsets[1:] - 1]
    if (
        np.any(first[:, :2] != sk.nodes[u]) or np.any(last[:, :2] != sk.nodes[v])
        or np.any(first[:, 2] != sk.node_radius[u]) or np.any(last[:, 2] != sk.node_radius[v])
    ):
        _fail("an edge does not run from its node u to its node v")
    if np.any(np.bincount(sk.edge_nodes.ravel(), minlength=N) != sk.node_degree):
        _fail("node degrees do not match the edges")


def _check_radii(sk: Skeleton) -> None:
    """Every sample's radius against both sites of its piece (a joint between pieces is checked with both),
    and against the whole boundary: no site is nearer than the generating ones."""
    sample_piece = np.repeat(np.arange(len(sk.piece_edge)), np.diff(sk.piece_offsets))
    xy = sk.points[:, :2]
    r = sk.points[:, 2]
    tol = RADIUS_RTOL * np.maximum(r, 1.0)
    for k in (0, 1):
        s = sk.sites[sk.piece_sites[sample_piece, k]]
        d = point_segment_distance(xy, s[:, 0:2], s[:, 2:4])
        bad = np.abs(d - r) > tol
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            _fail(f"radius {r[i]:.9g} at ({xy[i, 0]:.3f}, {xy[i, 1]:.3f}) but distance to a site {d[i]:.9g}")
    a, b = sk.sites[~sk.site_is_point, 0:2], sk.sites[~sk.site_is_point, 2:4]
    tree = shapely.STRtree(shapely.linestrings(np.stack([a, b], axis=1)))
    _, nearest = tree.query_nearest(shapely.points(xy), return_distance=True, all_matches=False)
    bad = np.abs(nearest - r) > tol
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        _fail(f"radius {r[i]:.9g} at ({xy[i, 0]:.3f}, {xy[i, 1]:.3f}) but the boundary is {nearest[i]:.9g} away")


def _check_sides(sk: Skeleton) -> None:
    """Piece sites are (left, right) of the direction from u to v: tested at the middle of each piece's first
    chord."""
    xy = sk.points[:, :2]
    first_chord = sk.piece_offsets[:-1]
    p0, p1 = xy[first_chord], xy[first_chord + 1]
    mid, d = 0.5 * (p0 + p1), p1 - p0
    for k, sign in ((0, 1.0), (1, -1.0)):
        s = sk.sites[sk.piece_sites[:, k]]
        foot, _ = project_on_segments(mid, s[:, 0:2], s[:, 2:4])
        side = d[:, 0] * (foot[:, 1] - mid[:, 1]) - d[:, 1] * (foot[:, 0] - mid[:, 0])
        if np.any(sign * side < -1e-9 * np.maximum(1.0, np.abs(mid).max())):
            _fail("a piece's sites are not (left, right) of its direction")


def _check_inside(sk: Skeleton) -> None:
    """Every sample lies in the figure (or within 1e-6 px of it)."""
    xy = sk.points[:, :2]
    inside = shapely.intersects_xy(sk.figure, xy[:, 0], xy[:, 1])
    if not inside.all():
        d = shapely.distance(sk.figure, shapely.points(xy[~inside]))
        if np.any(d > 1e-6):
            _fail("a skeleton point lies outside the figure")


def _check_branch_nodes(sk: Skeleton) -> None:
    """Nodes of degree >= 3 touch >= 3 sites, all at the same distance."""
    for node in np.flatnonzero(sk.node_degree >= 3).tolist():
        sites = sk.node_sites(node)
        if len(sites) < 3:
            _fail(f"node {node} of degree {sk.node_degree[node]} touches only {len(sites)} sites")
        s = sk.sites[list(sites)]
        d = point_segment_distance(sk.nodes[node], s[:, 0:2], s[:, 2:4])
        if np.ptp(d) > RADIUS_RTOL * max(1.0, d.max()):
            _fail(f"node {node} is not equidistant from its sites")


def _check_cycles(sk: Skeleton) -> None:
    """One component per part of the figure, and as many independent cycles in each as its part has holes."""
    comps = sk.components()
    parts = list(shapely.get_parts(sk.figure))
    u = sk.edge_nodes[:, 0]
    edges_per = np.bincount(comps[u], minlength=comps.max() + 1)
    nodes_per = np.bincount(comps, minlength=comps.max() + 1)
    # the component's widest circle centre picks its part of the figure (one tree query for all components)
    n_comp = int(comps.max()) + 1
    order = np.lexsort((-sk.node_radius, comps))
    first_of = np.flatnonzero(np.r_[True, np.diff(comps[order]) != 0])
    best = order[first_of]
    tree = shapely.STRtree(parts)
    c_idx, p_idx = tree.query(shapely.points(sk.nodes[best]), predicate="intersects")
    part_of = np.full(n_comp, -1)
    part_of[c_idx[::-1]] = p_idx[::-1]  # the first part hit, as the loop over parts did
    loops: dict[int, int] = {}
    for c in range(n_comp):
        if part_of[c] < 0:
            _fail(f"component {c} lies in no part of the figure")
        k = int(part_of[c])
        if k not in loops:
            loops[k] = _loops(parts[k])
        cycles = edges_per[c] - nodes_per[c] + 1
        if cycles != loops[k]:
            _fail(f"component {c} has {cycles} independent cycles but its part has {loops[k]} holes")
    if comps.max() + 1 != len(parts):
        _fail(f"{comps.max() + 1} skeleton components for {len(parts)} parts of the figure")


def _loops(part) -> int:
    """Holes of the part's interior: its rings grouped where they touch, minus one (a hole touching the exterior
    at a point, or holes touching each other, make no separate loop)."""
    rings = [part.exterior, *part.interiors]
    if len(rings) == 1:
        return 0
    i, j = shapely.STRtree(rings).query(rings, predicate="intersects")
    n = len(rings)
    groups = connected_components(coo_matrix((np.ones(len(i)), (i, j)), shape=(n, n)), directed=False)[0]
    return int(groups) - 1
