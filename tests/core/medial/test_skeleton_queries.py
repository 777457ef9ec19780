"""The skeleton's graph queries (medialedit.core.medial.skeleton): the other end of an edge, the sites of a set of
edges, a node as a point with its tangent points.

Written for the mutation run of docs/testing.md. Oracles: the edge table read by hand, brute-force loops over the
pieces, and shapely distances from the tangent points to the figure's outline.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from medialedit.core.medial import build_skeleton
from medialedit.core.shape import figure_from_points

L_SHAPE = [(0, 0), (40, 0), (40, 60), (100, 60), (100, 100), (0, 100)]


@pytest.fixture(scope="module")
def ell():
    figure = figure_from_points(L_SHAPE)
    return figure, build_skeleton(figure)


def test_the_other_end_of_every_edge(ell):
    _, sk = ell
    for e, (u, v) in enumerate(np.asarray(sk.edge_nodes)):
        assert sk.other_end(e, int(u)) == int(v) and sk.other_end(e, int(v)) == int(u)
        assert isinstance(sk.other_end(e, int(u)), int)
        stranger = next(k for k in range(sk.n_nodes) if k not in (u, v))
        with pytest.raises(ValueError, match=rf"^node {stranger} is not an end of edge {e}$"):
            sk.other_end(e, stranger)


def test_the_sites_of_edges_are_those_of_their_pieces(ell):
    _, sk = ell
    piece_edge, piece_sites = np.asarray(sk.piece_edge), np.asarray(sk.piece_sites)
    for edges in ([0], [1, 3], list(range(sk.n_edges)), [], np.array([[2], [0]])):
        flat = np.asarray(edges, dtype=int).ravel()
        expected = sorted({int(s) for q in range(len(piece_edge)) if piece_edge[q] in flat for s in piece_sites[q]})
        got = sk.sites_of(edges)
        assert got.tolist() == expected
    assert sk.sites_of(np.array([0.0, 2.0])).tolist() == sk.sites_of([0, 2]).tolist()


def test_a_node_as_a_point_carries_its_sites_and_their_feet(ell):
    figure, sk = ell
    outline = figure.boundary
    for node in range(sk.n_nodes):
        p = sk.node_point(node, distance=2.5)
        assert (p.x, p.y) == tuple(float(c) for c in sk.nodes[node]) and p.node == node and p.edge is None
        assert p.r == float(sk.node_radius[node]) and p.distance == 2.5
        assert p.sites == sk.node_sites(node) and len(p.sites) >= 1
        feet = np.asarray(p.tangents, dtype=float).reshape(-1, 2)
        assert len(feet) == len(p.sites)
        # each foot lies on the outline, at the inscribed radius from the node
        assert np.all(shapely.distance(outline, shapely.points(feet)) < 1e-9)
        assert np.allclose(np.hypot(*(feet - sk.nodes[node]).T), p.r, atol=1e-9)
