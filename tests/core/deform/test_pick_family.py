"""Selections of one click share their cuts (medialedit.core.deform.pick), also when the click was moved onto the
shown skeleton.

Written for the mutation run of docs/testing.md; the oracle is object identity of the shared cache and a count
of the cuts made.
"""

from __future__ import annotations

import sys

import numpy as np

from medialedit.core.deform import pick

pick_module = sys.modules["medialedit.core.deform.pick"]


def _axis_only(sk):
    shown = np.zeros(sk.n_edges, dtype=bool)
    for e in range(sk.n_edges):
        shown[e] = bool(np.all(sk.edge_points(e)[:, 1] == 60.0))
    return shown


def test_a_moved_click_shares_the_cuts_of_the_selection_made_there_before(tee, monkeypatch):
    _, sk = tee
    shown = _axis_only(sk)
    calls = []
    real = pick_module.cut_fragment

    def counting(skeleton, joint):
        calls.append(joint)
        return real(skeleton, joint)

    monkeypatch.setattr(pick_module, "cut_fragment", counting)
    for target in (None, (120.0, 60.0)):
        first = pick(sk, (176.0, 54.0), shown=shown, target=target)
        assert first.click == (170.0, 60.0) and first.cut is not None
        again = pick(sk, (176.0, 54.0), shown=shown, target=target, previous=first)
        assert again.click == first.click and again.cut_cache is first.cut_cache
        assert again.cut is first.cut
        assert len(calls) == 1  # the same joint and side: the second selection reuses the first one's cut
        calls.clear()
