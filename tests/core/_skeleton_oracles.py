"""Independent oracles for the skeleton tests: shapely distances, scipy's point Voronoi diagram, IoU."""

from __future__ import annotations

import numpy as np
import shapely
from scipy.spatial import Voronoi, cKDTree


def check_radii(sk, figure, rtol: float = 1e-6) -> None:
    """Every skeleton point (nodes and samples) lies in the figure and its radius is its boundary distance."""
    xy = np.vstack([sk.points[:, :2], sk.nodes])
    r = np.concatenate([sk.points[:, 2], sk.node_radius])
    inside = shapely.intersects_xy(figure, xy[:, 0], xy[:, 1])
    if not inside.all():
        assert np.all(shapely.distance(figure, shapely.points(xy[~inside])) < 1e-9)
    d = shapely.distance(figure.boundary, shapely.points(xy))
    np.testing.assert_allclose(r, d, rtol=rtol, atol=1e-9)


def check_branch_nodes(sk) -> None:
    """Nodes of degree >= 3 are equidistant from >= 3 distinct sites."""
    for node in np.flatnonzero(sk.node_degree >= 3):
        sites = sk.node_sites(int(node))
        assert len(sites) >= 3
        feet = sk.feet(sk.nodes[node], sites)
        d = np.hypot(*(feet - sk.nodes[node]).T)
        np.testing.assert_allclose(d, sk.node_radius[node], rtol=1e-6, atol=1e-9)


def iou(a, b) -> float:
    union = shapely.union(a, b).area
    return shapely.intersection(a, b).area / union if union else 1.0


def dense_boundary(figure, spacing: float) -> np.ndarray:
    """Points along every ring of the figure, at most ``spacing`` apart, all vertices included, and
    geometrically denser towards every vertex (down to 1e-4 px from it): near a reflex vertex that is almost
    in line with a side, the medial axis is a steep parabola whose approximate vertices would otherwise be
    far apart."""
    out = []
    near = 3.0 * 0.9 ** np.arange(90)  # 3 px down to ~2e-4 px
    for part in shapely.get_parts(figure):
        for ring in [part.exterior, *part.interiors]:
            c = np.asarray(ring.coords)
            a, b = c[:-1], c[1:]
            length = np.hypot(*(b - a).T)
            n = np.maximum(1, np.ceil(length / spacing).astype(int))
            for k in range(len(a)):
                t = np.arange(n[k]) / n[k]
                d = near[near < 0.5 * length[k]] / length[k]
                t = np.concatenate([t, d, 1.0 - d])
                out.append(a[k] + t[:, None] * (b[k] - a[k]))
    return np.unique(np.vstack(out), axis=0)


def approximate_medial_axis(figure, spacing: float = 0.1) -> tuple[np.ndarray, np.ndarray]:
    """Voronoi vertices of dense boundary samples inside the figure, with their radii (nearest sample)."""
    pts = dense_boundary(figure, spacing)
    vor = Voronoi(pts)
    v = vor.vertices
    v = v[shapely.contains_xy(figure, v[:, 0], v[:, 1])]
    r, _ = cKDTree(pts).query(v)
    return v, r


def check_against_point_voronoi(sk, figure, spacing: float = 0.1, tol: float = 1.0) -> None:
    """Every exact skeleton point lies within ``tol`` px of the approximate medial axis, radius within tol."""
    v, r = approximate_medial_axis(figure, spacing)
    tree = cKDTree(v)
    xy = sk.points[:, :2]
    # the nearest approximate vertices within tol: one of them must match the radius too
    near = tree.query_ball_point(xy, tol)
    for i, cand in enumerate(near):
        ok = sk.points[i, 2] < tol and shapely.distance(figure.boundary, shapely.Point(xy[i])) < tol
        if not ok:
            assert cand, f"skeleton point {xy[i]} is farther than {tol} px from the approximate axis"
            assert np.min(np.abs(r[cand] - sk.points[i, 2])) <= tol


def interior_loops(figure) -> int:
    """Independent cycles of the figure's interior: per part, its rings grouped where they touch (shapely),
    minus one. A hole touching the exterior at a point makes no loop; holes touching each other make one."""
    total = 0
    for part in shapely.get_parts(figure):
        rings = [part.exterior, *part.interiors]
        group = list(range(len(rings)))

        def find(k: int, group: list[int] = group) -> int:
            while group[k] != k:
                k = group[k]
            return k

        for i in range(len(rings)):
            for j in range(i + 1, len(rings)):
                if rings[i].intersects(rings[j]):
                    group[find(i)] = find(j)
        total += len({find(k) for k in range(len(rings))}) - 1
    return total
