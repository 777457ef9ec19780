"""Value identity of skeleton points and sides (medialedit.core.medial.points): equal by value, different when
any part of the value differs, usable as dictionary keys.

Written for the mutation run of docs/testing.md.
"""

from __future__ import annotations

import numpy as np

from medialedit.core.medial import Side, SkeletonPoint


def _point(x=1.0, y=2.0, r=3.0, node=None, edge=4, piece=5):
    return SkeletonPoint(x, y, r, node, edge, piece, 0.0, np.zeros((2, 2)), (0, 1))


def test_points_are_equal_by_value_and_differ_by_place():
    a, b = _point(), _point()
    assert a == b and hash(a) == hash(b) and {a: 1}[b] == 1
    for other in (_point(x=1.5), _point(y=2.5), _point(node=7, edge=None, piece=None), _point(edge=6)):
        assert a != other
    assert a != (1.0, 2.0) and not (a == "a point")


def test_sides_differ_by_their_direction_along_a_loop_edge():
    t = np.zeros((2, 2))
    forward, backward = Side(3, 2, (0, 1), t, True), Side(3, 2, (0, 1), t, False)
    assert forward != backward
    assert forward == Side(3, 2, (0, 1), t.copy(), True) and hash(forward) == hash(Side(3, 2, (0, 1), t, True))
    assert len({forward, backward}) == 2
