"""The cut at the edges of its geometry (medialedit.core.deform.cut): small angles, joints with bad coordinates,
the cached base, thin stubs whose probe falls outside both parts, obtuse and diagonal wedges, holes whose ring
starts anywhere, and the joint disk with the tangent points added.

Written for the mutation run of docs/testing.md. Oracles: shapely boxes and polygons of the analytic pieces,
an independent screen rotation (tests/core/deform/_deform.py), and the circle's own equation.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Point, Polygon, box

from medialedit.core.deform import DISK_CHORD_ERROR, Joint, choose_side, cut_fragment, snap_joint, split_at
from medialedit.core.deform.cut import _disk_through
from medialedit.core.errors import DeformationError
from medialedit.core.shape import disk
from tests.core.deform._deform import screen_rotate

ARM = box(140, 50, 180, 70)  # the part of the tee's arm beyond x = 140


def _arm_cut(tee):
    _, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    return cut_fragment(sk, Joint(p, choose_side(sk, p, 175.0, 60.0)))


@pytest.mark.parametrize("angle", [1.0, -1.0, 0.5])
def test_a_small_angle_turns_the_arm(tee, angle):
    figure, _ = tee
    cut = _arm_cut(tee)
    turned = Polygon(screen_rotate(np.asarray(ARM.exterior.coords), (140.0, 60.0), angle))
    expected = shapely.union_all([figure.difference(ARM), turned, Point(140, 60).buffer(10.0, quad_segs=64)])
    for new in (cut.figure_at(angle), cut.result(angle)):
        # within the disk's chord error along the outline; the arm left unturned would be ~14 px^2 off
        assert new.symmetric_difference(expected).area < 0.5
    assert cut.figure_at(0.0).symmetric_difference(figure).area < 0.5


def test_the_base_is_the_rest_and_the_disk_united_once_and_prepared(tee):
    cut = _arm_cut(tee)
    assert cut._base is not None and shapely.is_prepared(cut._base)
    assert cut._base.symmetric_difference(shapely.union(cut.rest, cut.disk)).area < 1e-9
    # the disk laid back is the regular polygon of the documented chord error
    assert cut.disk.equals_exact(disk((140.0, 60.0), 10.0, chord_error=DISK_CHORD_ERROR), 1e-12)


@pytest.mark.parametrize("field", ["x", "y", "r"])
def test_a_joint_with_a_coordinate_that_is_not_finite_is_refused_in_one_line(tee, field):
    _, sk = tee
    p = snap_joint(sk, 140.0, 60.0)
    side = choose_side(sk, p, 175.0, 60.0)
    bad = dataclasses.replace(p, **{field: math.nan})
    with pytest.raises(DeformationError, match=r"^the joint coordinates must be finite numbers, got nan$"):
        cut_fragment(sk, Joint(bad, side))


# ------------------------------------------------------------------------------ split_at on hand-made cuts

_BODY = box(0, 0, 100, 40)


@pytest.mark.parametrize("swap", [False, True])
def test_a_stub_shorter_than_the_probe_still_moves(swap):
    # a 4 px stub at the right of the body; the claimed radius 10 puts the probe at x = 105, outside both parts
    figure = shapely.union(_BODY, box(100, 15, 104, 25))
    c1, c2 = np.array([100.0, 15.0]), np.array([100.0, 25.0])
    if swap:
        c1, c2 = c2, c1
    moving, rest, b = split_at(figure, (100.0, 20.0), 10.0, c1, c2, np.array([1.0, 0.0]))
    assert moving.symmetric_difference(box(100, 15, 104, 25)).area < 1e-9
    assert rest.symmetric_difference(_BODY).area < 1e-9
    assert b == pytest.approx([1.0, 0.0], abs=1e-12)


def test_a_sub_pixel_stub_is_cut_off():
    # tangent points 0.5 px apart, a moving part of 0.5 px^2: small, but a real cut
    stub = box(100, 19.75, 101, 20.25)
    figure = shapely.union(_BODY, stub)
    moving, rest, _ = split_at(figure, (100.0, 20.0), 0.25, np.array([100.0, 19.75]), np.array([100.0, 20.25]),
                               np.array([1.0, 0.0]))
    assert moving.symmetric_difference(stub).area < 1e-9
    assert rest.symmetric_difference(_BODY).area < 1e-9


@pytest.mark.parametrize("wedge", [100.0, 130.0, 150.0, 170.0])
def test_the_bisector_of_an_obtuse_wedge(wedge):
    # a wedge of the given opening at the origin, radii of length 10 along its sides, opening towards +x
    h = math.radians(wedge / 2)
    c1 = np.array([10 * math.cos(h), -10 * math.sin(h)])
    c2 = np.array([10 * math.cos(h), 10 * math.sin(h)])
    far = 100.0
    figure = Polygon([(-50, -50), (far, -50), (far, 50), (-50, 50)])
    _, _, b = split_at(figure, (0.0, 0.0), 10.0, c1, c2, np.array([1.0, 0.1]))
    # the tangent points lie inside the figure here, so only the bisector is checked
    assert b == pytest.approx([1.0, 0.0], abs=1e-12)


def test_opposite_radii_on_a_diagonal_cut_across_perpendicularly():
    diamond = Polygon([(0, -20), (20, 0), (0, 20), (-20, 0)])
    c1, c2 = np.array([-10.0, -10.0]), np.array([10.0, 10.0])
    moving, rest, b = split_at(diamond, (0.0, 0.0), 10.0 * math.sqrt(2), c1, c2, np.array([1.0, -1.0]))
    assert b == pytest.approx([math.sqrt(0.5), -math.sqrt(0.5)], abs=1e-12)
    assert moving.symmetric_difference(Polygon([(-10, -10), (0, -20), (20, 0), (10, 10)])).area < 1e-9
    moving, _, b = split_at(diamond, (0.0, 0.0), 10.0 * math.sqrt(2), c1, c2, np.array([-1.0, 1.0]))
    assert b == pytest.approx([-math.sqrt(0.5), math.sqrt(0.5)], abs=1e-12)
    assert moving.symmetric_difference(Polygon([(-10, -10), (10, 10), (0, 20), (-20, 0)])).area < 1e-9


_OUTER = [(0, 0), (100, 0), (100, 100), (0, 100)]
_HOLE = [(20, 20), (80, 20), (80, 80), (20, 80), (20, 60), (60, 60), (60, 40), (20, 40)]


@pytest.mark.parametrize("start", range(len(_HOLE)))
@pytest.mark.parametrize("flip", [False, True])
def test_a_peninsula_into_a_hole_is_cut_wherever_the_hole_ring_starts(start, flip):
    hole = _HOLE[start:] + _HOLE[:start]
    figure = Polygon(_OUTER, [hole[::-1] if flip else hole])
    assert figure.is_valid
    c1, c2 = np.array([40.0, 40.0]), np.array([40.0, 60.0])
    for a, b in ((c1, c2), (c2, c1)):
        moving, rest, _ = split_at(figure, (40, 50), 10, a, b, np.array([1.0, 0.0]))
        assert moving.symmetric_difference(box(40, 40, 60, 60)).area < 1e-9
        assert rest.symmetric_difference(figure.difference(box(40, 40, 60, 60))).area < 1e-9


def test_the_base_side_of_a_peninsula_into_a_hole_moves_everything_but_the_tip():
    figure = Polygon(_OUTER, [_HOLE])
    c1, c2 = np.array([40.0, 40.0]), np.array([40.0, 60.0])
    moving, _, _ = split_at(figure, (40, 50), 10, c1, c2, np.array([-1.0, 0.0]))
    assert moving.symmetric_difference(figure.difference(box(40, 40, 60, 60))).area < 1e-9


# ------------------------------------------------------------------------- the disk with the tangent points


@pytest.mark.parametrize("radius", [0.8, 10.0])
def test_the_disk_through_points_has_them_on_the_circle_in_order(radius):
    centre = (3.0, -2.0)
    base = disk(centre, radius, chord_error=DISK_CHORD_ERROR)
    angles = np.radians([7.0, 100.0, 190.0, 300.0])
    # given at various distances (one at the centre itself, which adds nothing)
    scale = np.array([0.5, 1.0, 2.0, 3.0])[:, None]
    pts = np.asarray(centre) + scale * radius * np.column_stack([np.cos(angles), np.sin(angles)])
    pts = np.vstack([pts, [centre]])
    out = _disk_through(base, centre, radius, pts)
    ring = np.asarray(out.exterior.coords)[:-1]
    assert out.is_valid and len(ring) == len(base.exterior.coords) - 1 + len(angles)
    assert out.covers(base)
    d = np.hypot(ring[:, 0] - centre[0], ring[:, 1] - centre[1])
    assert np.allclose(d, radius, atol=1e-9)
    for a in angles:
        on_circle = np.asarray(centre) + radius * np.array([math.cos(a), math.sin(a)])
        assert np.min(np.hypot(*(ring - on_circle).T)) < 1e-9
    # the vertices run around the centre in one direction: a convex polygon, its own hull
    assert out.symmetric_difference(out.convex_hull).area < 1e-9
    assert shapely.get_num_coordinates(out) == len(ring) + 1


def test_the_disk_through_a_vertex_of_the_disk_adds_nothing():
    centre, radius = (0.0, 0.0), 5.0
    base = disk(centre, radius, chord_error=DISK_CHORD_ERROR)
    corner = np.asarray(base.exterior.coords)[3]
    out = _disk_through(base, centre, radius, corner[None, :])
    assert len(out.exterior.coords) == len(base.exterior.coords)
    assert out.symmetric_difference(base).area < 1e-12
