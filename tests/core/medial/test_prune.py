"""Pruning: textbook shapes, the Hausdorff bound checked with shapely, and the skeleton left untouched."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from medialedit.core.medial import build_skeleton, prune, reconstruct
from medialedit.core.raster import trace_boundary
from tests.core import _masks


def test_rectangle_prunes_to_its_middle_segment():
    sk = build_skeleton(shapely.box(0, 0, 10, 4))
    keep = prune(sk, 1.5)
    assert keep.sum() == 1
    pts = sk.edge_points(int(np.flatnonzero(keep)[0]))
    np.testing.assert_allclose(sorted(pts[[0, -1], 0]), [2, 8])
    # corner branches protrude 2 sqrt(2) - 2 = 0.83 px beyond the circle at their inner node
    assert prune(sk, 0.8).all()
    assert prune(sk, 0.0).all()


@pytest.mark.parametrize("figure", ["exact", "integer"])
def test_fine_polygon_disc_prunes_to_a_point_like_core(figure):
    R = 40.0
    disc = shapely.Point(100.3, 80.6).buffer(R, quad_segs=64)
    if figure == "integer":
        disc = shapely.set_precision(disc, 1.0)
    sk = build_skeleton(disc)
    keep = prune(sk, 1.5)
    assert 1 <= keep.sum() < 0.05 * sk.n_edges
    kept = np.vstack([sk.edge_points(e) for e in np.flatnonzero(keep)])
    # every kept point is near the centre and carries (almost) the full radius
    assert np.hypot(kept[:, 0] - 100.3, kept[:, 1] - 80.6).max() < 0.1 * R
    assert kept[:, 2].min() > 0.9 * R


def test_prune_never_changes_the_skeleton():
    sk = build_skeleton(shapely.box(0, 0, 30, 8).union(shapely.box(12, 0, 16, 40)))
    before = {k: v.copy() for k, v in vars(sk).items() if isinstance(v, np.ndarray)}
    prune(sk, 3.0)
    for k, v in before.items():
        np.testing.assert_array_equal(getattr(sk, k), v)


def test_loops_are_never_cut():
    fig = shapely.box(0, 0, 40, 40).difference(shapely.box(10, 10, 30, 30))
    sk = build_skeleton(fig)
    keep = prune(sk, 100.0)
    kept_edges = sk.edge_nodes[keep]
    # the kept graph still has the loop: E - N + C over the kept part
    nodes = np.unique(kept_edges)
    assert len(kept_edges) - len(nodes) + 1 == 1


def _hausdorff_bound_holds(mask, eps):
    fig = trace_boundary(mask).figure
    sk = build_skeleton(fig)
    keep = prune(sk, eps)
    full = reconstruct(sk)
    pruned = reconstruct(sk, keep)
    # the pruned union lies in the full one, and no farther than eps from it (polygon tolerance 0.05 px)
    assert shapely.hausdorff_distance(full, pruned) < eps + 0.05
    assert pruned.difference(full).area < 1e-3 * full.area
    return keep


def test_horse_pruning_bound():
    from skimage import data

    mask = ~data.horse().astype(bool)
    keep = _hausdorff_bound_holds(mask, 1.5)
    assert 0 < keep.sum() < len(keep)


@given(st.integers(0, 2**32 - 1), st.floats(0.5, 6.0))
def test_random_masks_pruning_bound(seed, eps):
    rng = np.random.default_rng(seed)
    mask = _masks.clean_mask(rng.random((10, 10)) < 0.55, 4)
    if mask.sum() < 20:
        return
    try:
        _hausdorff_bound_holds(mask, eps)
    except Exception as err:  # a figure of no width: nothing to prune
        from medialedit.core.errors import FigureError

        if not isinstance(err, FigureError):
            raise
