"""The result of a cut and its refusals at the edges (medialedit.core.deform.cut): a moving side of zero area is
refused with the joint's place, and the figure a rotation makes is thinned within its tolerance.

Written for the mutation run of docs/testing.md. Oracles: a hand-made degenerate cut, and the plain union of
the rest, the turned part and the disk (built here from the cut's pieces) against which the thinned result is
measured with shapely's Hausdorff distance.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from shapely.geometry import box

from medialedit.core.deform import Joint, choose_side, cut_fragment, snap_joint, split_at
from medialedit.core.deform.cut import _disk_through
from medialedit.core.deform.thinning import THIN_TOLERANCE
from medialedit.core.errors import DeformationError
from medialedit.core.shape import normalize_figure, rotate_geometry, rotate_points


def test_a_cut_whose_moving_side_has_no_area_is_refused_with_its_place():
    # the joint on the square's bottom side, its radii along that side: the side pointing out of the square
    # bounds nothing
    with pytest.raises(DeformationError) as err:
        split_at(box(0, 0, 10, 10), (5.0, 0.0), 1.0, np.array([4.0, 0.0]), np.array([6.0, 0.0]),
                 np.array([0.0, -1.0]))
    assert str(err.value) == "the cut at (5.0, 0.0) cuts nothing off: pick another joint or side"


def test_the_result_is_the_union_thinned_within_the_tolerance(tee):
    _, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    cut = cut_fragment(sk, Joint(p, choose_side(sk, p, 175.0, 60.0)))
    fewer = 0
    for angle in (37.0, 13.3, 90.0):
        moved = rotate_geometry(cut.moving, cut.centre, angle)
        corners = np.vstack([cut.tangents, rotate_points(cut.tangents, cut.centre, angle)])
        full_disk = _disk_through(cut.disk, cut.centre, cut.radius, corners)
        plain = normalize_figure(shapely.union_all([cut.rest, moved, full_disk]))
        new = cut.result(angle)
        assert new.is_valid
        assert shapely.get_num_coordinates(new) <= shapely.get_num_coordinates(plain)
        fewer += shapely.get_num_coordinates(new) < shapely.get_num_coordinates(plain)
        assert shapely.hausdorff_distance(new.boundary, plain.boundary) < THIN_TOLERANCE
    # at some angles the union has vertices that carry no shape: they go
    assert fewer >= 1
