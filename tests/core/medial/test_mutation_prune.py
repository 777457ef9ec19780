"""Pruning's default (medialedit.core.medial.prune), pinned down for the mutation run of docs/testing.md."""

from __future__ import annotations

import numpy as np
import shapely

from medialedit.core.medial import build_skeleton, prune


def test_the_default_tolerance_is_one_and_a_half_pixels():
    # a 40 x 10 bar: its four corner branches cost between 2 and 2.5 px each, so 1.5 px keeps them all
    sk = build_skeleton(shapely.box(0, 0, 40, 10))
    shown = prune(sk)
    assert shown.dtype == bool and shown.all() and len(shown) == sk.n_edges == 5
    assert np.array_equal(shown, prune(sk, 1.5)) and prune(sk, 2.5).sum() == 1
