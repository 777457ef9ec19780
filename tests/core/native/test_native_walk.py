"""``Skeleton.walk`` (a connected-components pass since issue 13's speed-up) against the depth-first walk it
replaced, kept here as the oracle: identical walks from every side of every node and of points inside edges."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from medialedit.core.medial import build_skeleton
from medialedit.core.raster import trace_boundary
from tests.core._skeletons import random_skeleton
from tests.core.native._images import image_mask


def _dfs_walk(sk, point, side):
    """The former walk: depth-first from the far end, the blocked node never entered."""
    e = int(side.edge)
    u, v = (int(k) for k in sk.edge_nodes[e])
    far = int(side.towards)
    blocked, partial = (int(point.node), None) if point.node is not None else ((u if side.forward else v), e)
    if u == v:
        return (np.array([] if partial is not None else [e], dtype=np.int64), partial, np.array([u]), True)
    seen_edges, seen_nodes, stack, returned = {e}, {far}, [far], False
    en = sk.edge_nodes
    while stack:
        n = stack.pop()
        for f in sk.edges_at(n).tolist():
            if f in seen_edges:
                continue
            seen_edges.add(f)
            m = int(en[f, 1] if en[f, 0] == n else en[f, 0])
            if m == blocked:
                returned = True
            elif m not in seen_nodes:
                seen_nodes.add(m)
                stack.append(m)
    if partial is not None:
        seen_edges.discard(e)
    return np.array(sorted(seen_edges), dtype=np.int64), partial, np.array(sorted(seen_nodes)), returned


def _check_all_walks(sk) -> int:
    count = 0
    points = [sk.node_point(k) for k in range(sk.n_nodes)]
    for e in range(0, sk.n_edges, 3):  # points inside edges: the middle sample of every third edge
        pts = sk.edge_points(e)
        if len(pts) > 2:
            points.append(sk.nearest_point(*pts[len(pts) // 2, :2]))
    for point in points:
        for side in sk.sides(point):
            got = sk.walk(point, side)
            edges, partial, nodes, returned = _dfs_walk(sk, point, side)
            assert np.array_equal(got.edges, edges) and got.edges.dtype == np.int64
            assert got.partial_edge == partial and got.returned == returned
            assert np.array_equal(got.nodes, nodes)
            count += 1
    return count


@pytest.mark.parametrize("name", ["horse", "coins"])
def test_walks_on_real_images_are_the_depth_first_walks(name):
    assert _check_all_walks(build_skeleton(trace_boundary(image_mask(name)).figure)) > 100


@given(st.integers(0, 2**32 - 1), st.integers(4, 30), st.integers(4, 30), st.floats(0.3, 0.8))
def test_walks_on_random_masks_are_the_depth_first_walks(seed, h, w, density):
    """Random masks have holes (loops: walks that come back) and several components."""
    _check_all_walks(random_skeleton(np.random.default_rng(seed), h, w, density))
