"""Bending along a limb (``medialedit.core.deform.bend``): the link count at its exact thresholds, the range of
the angle and of k, the shortest links, the snap radius of both clicks, and the preview against the result, on a
bar (rows 100-140, columns 20-420: the centre line y = 120, radius 20)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import shapely

from medialedit.core.deform import MAX_BEND, MIN_LINKS, bend_links, cut_bend
from medialedit.core.deform.bend import MAX_LINKS, MAX_TURN
from medialedit.core.deform.stretch import Stretch
from medialedit.core.errors import DeformationError, SkeletonError
from medialedit.core.medial import build_skeleton
from medialedit.core.shape import figure_from_points

BAR = [(20, 100), (420, 100), (420, 140), (20, 140)]
J, E = (120.0, 120.0), (320.0, 120.0)


@pytest.fixture(scope="module")
def bar_sk():
    return build_skeleton(figure_from_points(BAR))


def test_the_link_count_at_exact_multiples_of_the_largest_turn():
    assert (MIN_LINKS, MAX_TURN, MAX_LINKS, MAX_BEND) == (8, 5.0, 256, 360.0)
    assert bend_links(60.0) == 12 and bend_links(-60.0) == 12  # 60 / 5 exactly: no extra link
    assert bend_links(60.5) == 13
    assert bend_links(360.0) == 72 and bend_links(40.0) == 8 and bend_links(1.0) == 8
    assert bend_links(0.0) == MIN_LINKS
    assert bend_links(5000.0) == MAX_LINKS


def test_the_angle_range_is_inclusive(bar_sk):
    cut = cut_bend(bar_sk, *J, *E)
    full = cut.angles(360.0)
    assert math.isclose(full.sum(), 360.0) and math.isclose(cut.angles(-360.0).sum(), -360.0)
    with pytest.raises(DeformationError, match=re.escape("a bend turns at most 360 degrees either way, got 360.5")):
        cut.angles(360.5)
    with pytest.raises(DeformationError, match="at most 360"):
        cut.figure_at(-400.0)


def test_the_preview_is_the_result_up_to_the_disks_corners(bar_sk):
    cut = cut_bend(bar_sk, *J, *E)
    for a in (30.0, -75.0):
        preview, result = cut.figure_at(a), cut.result(a)
        assert shapely.symmetric_difference(preview, result).area < 5.0  # of 16000 px^2
        assert not preview.equals(figure_from_points(BAR))
    assert shapely.symmetric_difference(cut.figure_at(0.0), figure_from_points(BAR)).area < 1.0


def test_the_stretch_of_a_bend(bar_sk):
    cut = cut_bend(bar_sk, *J, *E, 10)
    assert isinstance(cut.stretch, Stretch)
    assert math.isclose(cut.stretch.length, 200.0) and np.allclose(cut.stretch.xy[[0, -1]], [J, E])
    assert cut.k == 10 and len(cut.chain.joints) == 11
    assert np.allclose(cut.chain.centres, np.column_stack([np.linspace(120.0, 320.0, 11), np.full(11, 120.0)]))


def test_links_of_one_pixel_are_the_shortest(bar_sk):
    """A stretch of 10 px: 10 links of 1 px are cut, 11 are refused, 6 (1.7 px) are fine."""
    end = (J[0] + 10.0, J[1])
    assert cut_bend(bar_sk, *J, *end, 10).k == 10
    assert cut_bend(bar_sk, *J, *end, 6).k == 6
    message = re.escape(
        "the stretch from the joint to the end point is 10.0 px long: too short for 11 links of at least 1 px; "
        "pick an end point further along"
    )
    with pytest.raises(DeformationError, match=message):
        cut_bend(bar_sk, *J, *end, 11)


def test_the_number_of_links(bar_sk):
    assert cut_bend(bar_sk, *J, *E, 1).k == 1
    assert cut_bend(bar_sk, *J, *E, np.int64(3)).k == 3
    long_end = (390.0, 120.0)  # 270 px: room for the most links
    assert cut_bend(bar_sk, *J, *long_end, MAX_LINKS).k == MAX_LINKS
    for k in (0, -2, MAX_LINKS + 1, 2.5, True, "8"):
        with pytest.raises(DeformationError, match=re.escape(f"a bend has 1 to 256 links, got {k!r}")):
            cut_bend(bar_sk, *J, *E, k)


def test_the_snap_radius_names_both_clicks(bar_sk):
    """24.5 px from the centre line (radius 20): beyond the default 4 px, within an explicit 5."""
    with pytest.raises(SkeletonError):
        cut_bend(bar_sk, J[0], 144.5, *E)
    with pytest.raises(SkeletonError):
        cut_bend(bar_sk, *J, E[0], 144.5)
    wide = cut_bend(bar_sk, J[0], 144.5, E[0], 144.5, snap=5.0)
    assert np.allclose(wide.chain.centres[[0, -1]], [J, E], atol=1e-9)
