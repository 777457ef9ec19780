"""A chain of joints cut in one pass (``medialedit.core.deform.chain``), checked against an analytic bent bar.

The oracle: a vertical bar (columns 100-140, rows 20-420) cut at rows 120, 220 and 320 is the union of its
straight pieces and its joints' disks, each piece placed by the composite of the turns before it, made here
from independent screen rotations (outer joint first) and shapely's own circles. The preview
(``figure_at``), the result and the single rotations from the far end must all give that figure; angles of
(90, -90) make a pure translation of the pieces beyond the second joint (the composite of the turns is the
identity matrix plus an offset).
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import shapely
from shapely.geometry import Point, box

from medialedit.core.deform import DISK_CHORD_ERROR, ChainCut, Joint, cut_chain, resolve_joint
from medialedit.core.deform.chain import _clean
from medialedit.core.deform.joint import corner_message, loop_message
from medialedit.core.errors import DeformationError
from medialedit.core.medial import build_skeleton
from medialedit.core.shape import figure_from_points
from tests.core.deform._deform import screen_rotate

X0, X1, TOP, BOTTOM = 100, 140, 20, 420  # the vertical bar: centre line x = 120, half width 20
ROWS = (120.0, 220.0, 320.0)  # the joints, each turning the part below it
HALF = 20.0


@pytest.fixture
def vertical():  # function scope: each test makes its own cut (mutmut maps a cut to the tests that make it)
    figure = figure_from_points([(X0, TOP), (X1, TOP), (X1, BOTTOM), (X0, BOTTOM)])
    sk = build_skeleton(figure)
    joints = [resolve_joint(sk, 120.0, y, 120.0, 400.0) for y in ROWS]
    return figure, sk, cut_chain(sk, joints)


def composite(points: np.ndarray, angles, upto: int) -> np.ndarray:
    """G_upto applied to points: the turns at J_upto-1, ..., J_0, the outer one first."""
    out = np.asarray(points, dtype=float)
    for i in range(upto - 1, -1, -1):
        out = screen_rotate(out, np.array([120.0, ROWS[i]]), angles[i])
    return out


def moved(geom, angles, upto: int):
    return shapely.transform(geom, lambda pts: composite(pts, angles, upto))


def oracle(angles) -> shapely.Geometry:
    """The bar bent at the three joints: the straight pieces and the disks, each in its place."""
    edges = (TOP, *ROWS, BOTTOM)
    parts = []
    for m in range(len(edges) - 1):
        parts.append(moved(box(X0, edges[m], X1, edges[m + 1]), angles, m))
        if m < len(ROWS):
            parts.append(moved(Point(120.0, ROWS[m]).buffer(HALF, quad_segs=256), angles, m))
    return shapely.union_all(parts)


def assert_same(geom, expected, tol: float = 6.0) -> None:
    """The two figures differ by less than ``tol`` px^2 (the disks' chord error, the thinning)."""
    diff = shapely.symmetric_difference(geom, expected).area
    assert diff < tol, diff


ANGLES = [(0.0, 0.0, 0.0), (20.0, -35.0, 50.0), (90.0, -90.0, 0.0), (-30.0, 0.0, 45.0)]


@pytest.mark.parametrize("angles", ANGLES)
def test_preview_and_result_are_the_analytic_bent_bar(vertical, angles):
    figure, _, chain = vertical
    expected = oracle(angles)
    assert_same(chain.figure_at(angles), expected)
    assert_same(chain.result(list(angles)), expected)
    assert_same(chain.figure_at(np.asarray(angles)), expected)
    if not any(angles):
        assert_same(chain.figure_at(angles), figure, tol=4.0)


def test_a_pure_translation_of_the_far_pieces_moves_them(vertical):
    """(90, -90) leaves the pieces beyond J_1 translated, not turned: the tip's bottom corners land where the two
    turns take them (an offset of (100, -100) for these rows), and the preview holds them."""
    _, _, chain = vertical
    angles = (90.0, -90.0, 0.0)
    m, t = chain.frames(angles)[2]
    assert np.array_equal(m, np.eye(2)) and np.any(t)  # the case this test is for
    corners = np.array([[X0, BOTTOM], [X1, BOTTOM]], dtype=float)
    landed = composite(corners, angles, 3)
    assert np.allclose(landed - corners, [[100.0, -100.0]] * 2, atol=1e-9)
    for geom in (chain.figure_at(angles), chain.result(angles)):
        assert max(shapely.distance(shapely.points(landed), geom.boundary)) < 1e-6
        assert not geom.covers(Point(120.0, 410.0))  # the tip left its old place


def test_the_pieces_and_their_directions(vertical):
    figure, _, chain = vertical
    assert chain.size == 3
    assert np.allclose(chain.centres, [[120.0, y] for y in ROWS])
    assert np.allclose(chain.radii, HALF)
    assert np.allclose(chain.directions, [[0.0, 1.0]] * 3)  # down the bar, into the part beyond each joint
    for disk, y in zip(chain.disks, ROWS, strict=True):
        assert math.isclose(disk.area, math.pi * HALF**2, rel_tol=2 * DISK_CHORD_ERROR / HALF)
        assert disk.centroid.distance(Point(120.0, y)) < 1e-6
    assert_same(chain.rest, box(X0, TOP, X1, ROWS[0]), tol=1e-6)
    assert_same(chain.moving, box(X0, ROWS[0], X1, BOTTOM), tol=1e-6)
    assert_same(chain.links[0], box(X0, ROWS[0], X1, ROWS[1]), tol=1e-6)
    assert_same(chain.links[1], box(X0, ROWS[1], X1, ROWS[2]), tol=1e-6)
    assert_same(chain.tip, box(X0, ROWS[2], X1, BOTTOM), tol=1e-6)
    tangents = np.sort(chain.tangents[:, :, 0], axis=1)
    assert np.allclose(tangents, [[X0, X1]] * 3) and np.allclose(chain.tangents[:, :, 1], np.array(ROWS)[:, None])


def test_singles_from_the_far_end_are_the_same_motion(vertical):
    """J_2 first, J_0 last; each cut is of the figure as the turns before it left it."""
    _, _, chain = vertical
    angles = (20.0, -35.0, 50.0)
    singles = chain.singles(angles)
    assert [a for _, a in singles] == [50.0, -35.0, 20.0]
    assert len(singles) == 3
    for step, (cut, a) in enumerate(singles):
        i = 2 - step
        done = (0.0,) * (i + 1) + tuple(angles[i + 1 :])  # the joints beyond J_i have turned
        turned = (0.0,) * i + tuple(angles[i:])
        assert cut.joint == chain.joints[i]
        assert cut.centre == (120.0, ROWS[i]) and cut.radius == HALF
        assert np.allclose(cut.direction, (0.0, 1.0))
        assert cut.disk.centroid.distance(Point(120.0, ROWS[i])) < 1e-6
        assert math.isclose(cut.disk.area, math.pi * HALF**2, rel_tol=2 * DISK_CHORD_ERROR / HALF)
        assert_same(cut.rest, box(X0, TOP, X1, ROWS[i]), tol=1e-6)
        assert_same(shapely.union_all([cut.rest, cut.disk, cut.moving]), oracle(done))
        assert_same(cut.figure_at(a), oracle(turned))
    assert chain.pose(angles).singles()[0][1] == 50.0


def test_angles_are_checked(vertical):
    _, _, chain = vertical
    got = chain.check_angles([1, 2, 3])
    assert got.dtype == np.float64 and got.tolist() == [1.0, 2.0, 3.0]
    with pytest.raises(DeformationError, match=re.escape("a chain of 3 joints needs 3 angles, got 2")):
        chain.check_angles([1.0, 2.0])
    with pytest.raises(DeformationError, match=re.escape("the angles must be finite numbers, got nan")):
        chain.figure_at([1.0, math.nan, 2.0])
    with pytest.raises(DeformationError, match="the angles must be finite"):
        chain.singles([1.0, 2.0, math.inf])
    pose = chain.pose(np.array([1, 2, 3]))
    assert pose.angles == (1.0, 2.0, 3.0) and all(type(v) is float for v in pose.angles)
    assert pose.centre == (120.0, ROWS[0]) and pose.radius == HALF


BAR = [(20, 100), (420, 100), (420, 140), (20, 140)]


def test_refusals_of_the_later_joints():
    sk = build_skeleton(figure_from_points(BAR))
    first = resolve_joint(sk, 120, 120, 400, 120)
    with pytest.raises(DeformationError, match="^a chain needs at least one joint$"):
        cut_chain(sk, [])
    corner = sk.nearest_point(419.7, 100.3)
    for side in sk.sides(corner):
        with pytest.raises(DeformationError, match=re.escape(corner_message(419.7, 100.3, corner.r))):
            cut_chain(sk, [first, Joint(corner, side)])
    behind = resolve_joint(sk, 120, 120, 400, 120)
    ahead = resolve_joint(sk, 220, 120, 400, 120)
    with pytest.raises(DeformationError, match=r"^the chain cannot be cut at \(120\.0, 120\.0\): the cut at"):
        cut_chain(sk, [ahead, behind])
    holed = shapely.Polygon(
        [(20, 80), (420, 80), (420, 160), (20, 160)], [[(200, 110), (240, 110), (240, 130), (200, 130)]]
    )
    sh = build_skeleton(holed)
    start = resolve_joint(sh, 100, 120, 400, 120)
    on_loop = sh.nearest_point(220, 95)
    for side in sh.sides(on_loop):
        with pytest.raises(DeformationError, match=re.escape(loop_message(220.0, 95.0))):
            cut_chain(sh, [start, Joint(on_loop, side)])


def test_a_chain_of_one_joint_is_the_single_cut(vertical):
    _, sk, _ = vertical
    one = cut_chain(sk, [resolve_joint(sk, 120.0, 220.0, 120.0, 400.0)])
    assert isinstance(one, ChainCut) and one.size == 1 and one.links == ()
    expected = shapely.union_all([
        box(X0, TOP, X1, 220), Point(120, 220).buffer(HALF, quad_segs=256),
        shapely.transform(box(X0, 220, X1, BOTTOM), lambda p: screen_rotate(p, np.array([120.0, 220.0]), 40.0)),
    ])
    assert_same(one.figure_at([40.0]), expected)
    assert_same(one.result([40.0]), expected)
    ((cut, a),) = one.singles([40.0])
    assert a == 40.0
    assert_same(cut.figure_at(40.0), expected)


def test_a_piece_that_crosses_itself_by_a_hair_is_cleaned():
    """Vertices within the repeat tolerance (1e-6 px) are one: a bow-tie 1e-7 px wide on a square's side goes
    (the square is what is left); a piece that stays invalid is made valid and keeps its polygonal part."""
    e = 1e-7
    hair = shapely.Polygon([(0, 0), (10, 0), (10, 10), (0, 10), (0, 5 + e), (e, 5 - e), (e, 5 + e), (0, 5 - e)])
    assert not hair.is_valid
    clean = _clean(hair)
    assert clean.is_valid and clean.geom_type == "Polygon" and not clean.interiors
    assert len(clean.exterior.coords) == 6 and math.isclose(clean.area, 100.0, abs_tol=1e-6)
    bow = shapely.Polygon([(0, 0), (10, 10), (10, 0), (0, 10)])
    fixed = _clean(bow)
    assert fixed.is_valid and fixed.geom_type == "MultiPolygon" and math.isclose(fixed.area, 50.0)
    assert _clean(box(0, 0, 3, 4)).equals(box(0, 0, 3, 4))
