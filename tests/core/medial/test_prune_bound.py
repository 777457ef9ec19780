"""Pruning at the edges of its rule (medialedit.core.medial.prune): the bound behind a fork of branches, small
tolerances, the protrusion of circles, and the mask's type.

Written for the mutation run of docs/testing.md. Oracles: shapely's Hausdorff distance between the full and the
pruned union of circles (the documented bound), and the protrusion of circles computed by hand.
"""

from __future__ import annotations

import sys

import numpy as np
import pytest
import shapely

from medialedit.core.medial import build_skeleton, prune, reconstruct
from medialedit.core.shape import figure_from_points

# a bar ending in a hand of three short fingers: branches are removed into a node that is pruned in turn
HAND = [(0, 40), (100, 40), (104, 36), (106, 38), (102, 44), (108, 46), (108, 50), (102, 52), (106, 58), (104, 60),
        (100, 60), (0, 60)]


@pytest.fixture(scope="module")
def hand():
    return build_skeleton(figure_from_points(HAND))


@pytest.mark.parametrize("eps", [0.8, 2.0, 4.0, 8.0, 15.0])
def test_the_bound_holds_behind_a_fork_of_branches(hand, eps):
    keep = prune(hand, eps)
    full = reconstruct(hand)
    # the pruned union is within eps of the full one (its polygons carry a chord error of 0.05 px)
    assert shapely.hausdorff_distance(full, reconstruct(hand, keep)) < eps + 0.05
    assert 0 < keep.sum() < len(keep)


def test_a_tolerance_under_one_pixel_still_prunes(hand):
    keep = prune(hand, 0.8)
    assert keep.dtype == bool and keep.shape == (hand.n_edges,)
    assert not keep.all()
    assert keep.sum() >= prune(hand, 2.0).sum() >= prune(hand, 8.0).sum()


@pytest.mark.parametrize("eps", [0.0, -1.0])
def test_no_tolerance_keeps_every_edge_as_a_bool_mask(hand, eps):
    keep = prune(hand, eps)
    assert keep.dtype == bool and keep.shape == (hand.n_edges,) and keep.all()


def test_the_protrusion_of_circles_beyond_a_circle():
    protrusion = sys.modules["medialedit.core.medial.prune"]._protrusion
    centre = np.array([10.0, 10.0])
    # a circle of radius 2 whose centre is 3 from the big circle's (radius 4): it reaches 1 beyond
    assert protrusion(np.array([[13.0, 10.0, 2.0]]), centre, 4.0) == pytest.approx(1.0)
    assert protrusion(np.array([[10.0, 13.0, 1.5], [13.0, 10.0, 2.0]]), centre, 4.0) == pytest.approx(1.0)
    # half a pixel beyond; and circles inside never count negative
    assert protrusion(np.array([[10.0, 6.5, 1.0]]), centre, 4.0) == pytest.approx(0.5)
    assert protrusion(np.array([[10.0, 10.0, 1.0], [11.0, 10.0, 1.0]]), centre, 4.0) == 0.0
