"""The first queries of a skeleton's nearest-point search go without the k-d tree (``medial.nearest``).

:func:`~medialedit.core.medial.nearest._near_chords` answers the first
:data:`~medialedit.core.medial.nearest.BRUTE_QUERIES` queries of a skeleton by looking at every chord; it must find
exactly the chords that the tree's rule finds (a helper point within ``d0 + TREE_SPACING / 2``, ``d0`` the distance
to the nearest helper point), which is written here with the tree itself as the oracle, and so
:func:`~medialedit.core.medial.nearest.nearest_point` must give the very same point either way. Queries: random
points, lattice points, samples, chord midpoints and points near samples, where ties and boundaries are likeliest.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from medialedit.core.edit import EditDocument
from medialedit.core.medial import build_skeleton
from medialedit.core.medial import nearest as nearest_module
from medialedit.core.medial.nearest import BRUTE_QUERIES, TREE_SPACING, _near_chords
from tests.core._skeletons import random_skeleton

HAND = Path(__file__).resolve().parents[3] / "examples" / "hand.png"


def _tree_rule(sk, q: np.ndarray) -> np.ndarray:
    """The chords the tree finds for q: those with a helper point within d0 + TREE_SPACING / 2."""
    tree, chord, _ = sk._chord_tree
    d0, _ = tree.query(q)
    return np.unique(chord[tree.query_ball_point(q, d0 + 0.5 * TREE_SPACING + 1e-9)])


def _brute(sk, q: np.ndarray) -> np.ndarray:
    """``_near_chords`` on its brute-force path, whatever the skeleton has been asked before."""
    saved = {k: sk.__dict__.pop(k) for k in ("_chord_tree", "_brute_queries") if k in sk.__dict__}
    try:
        return _near_chords(sk, q)
    finally:
        sk.__dict__.pop("_brute_queries", None)
        sk.__dict__.update(saved)


def _queries(sk, rng: np.random.Generator, n: int) -> np.ndarray:
    x0, y0 = sk.points[:, :2].min(axis=0) - 6
    x1, y1 = sk.points[:, :2].max(axis=0) + 6
    pts = sk.points[:, :2]
    pick = rng.integers(len(pts), size=n)
    mids = 0.5 * (pts[:-1] + pts[1:])
    return np.vstack([
        rng.uniform([x0, y0], [x1, y1], (n, 2)),
        np.round(rng.uniform([x0, y0], [x1, y1], (n, 2))),
        pts[pick],
        mids[rng.integers(len(mids), size=n)],
        pts[pick] + rng.normal(0.0, 1.0, (n, 2)),
        np.round(pts[pick] * 2) / 2,
    ])


@pytest.fixture(scope="module")
def hand():
    return EditDocument.from_image(HAND).skeleton


def test_the_brute_force_finds_the_trees_chords_on_the_hand(hand):
    rng = np.random.default_rng(7)
    for q in _queries(hand, rng, 150):
        assert np.array_equal(_brute(hand, q), _tree_rule(hand, q)), q.tolist()


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(8, 30), st.integers(8, 30))
def test_the_brute_force_finds_the_trees_chords(seed, h, w):
    rng = np.random.default_rng(seed)
    sk = random_skeleton(rng, h, w, 0.65)
    assume(len(sk.points) > 1)
    for q in _queries(sk, rng, 12):
        assert np.array_equal(_brute(sk, q), _tree_rule(sk, q)), q.tolist()


def _fields(p):
    return (p.x, p.y, p.r, p.node, p.edge, p.piece, p.distance, np.asarray(p.tangents).tobytes(), tuple(p.sites))


def test_nearest_point_is_the_same_with_and_without_the_tree(hand):
    rng = np.random.default_rng(11)
    for q in _queries(hand, rng, 40):
        for snap in (0.0, 4.0):
            fresh = build_skeleton(hand.figure)  # no query yet: the brute-force path
            treed = build_skeleton(hand.figure)
            _ = treed._chord_tree
            assert "_chord_tree" not in fresh.__dict__
            got = fresh.nearest_point(float(q[0]), float(q[1]), snap=snap)
            assert _fields(got) == _fields(treed.nearest_point(float(q[0]), float(q[1]), snap=snap)), q.tolist()


def test_the_tree_is_made_only_when_queries_keep_coming(hand, monkeypatch):
    sk = build_skeleton(hand.figure)
    made = []
    real = nearest_module.cKDTree

    def counting(*args, **kwargs):
        made.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(nearest_module, "cKDTree", counting)
    far = sk.points[:, :2].max(axis=0) + 50.0  # no node within the snap radius: the chords are searched
    for k in range(BRUTE_QUERIES):
        sk.nearest_point(float(far[0]) + k, float(far[1]), snap=4.0)
        assert not made and "_chord_tree" not in sk.__dict__
    sk.nearest_point(float(far[0]), float(far[1]) + 1.0)
    assert made == [1] and "_chord_tree" in sk.__dict__
    sk.nearest_point(float(far[0]), float(far[1]) + 2.0)
    assert made == [1]
