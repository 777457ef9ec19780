"""The whole chain under hypothesis: random masks and random polygons -> boundary -> skeleton -> one rotation.

Oracles are shapely's own set operations and analytic rotations, not the code under test: the cut's two parts
tile the old figure, the new figure is exactly the rest, the turned part and the disk, and the new skeleton
passes its checks. Runs with the ``ci`` profile by default; ``HYPOTHESIS_PROFILE=long`` for the long one.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy import ndimage

from medialedit.core.deform import cut_fragment, resolve_joint
from medialedit.core.deform.thinning import THIN_TOLERANCE
from medialedit.core.errors import FigureError, MedialEditError
from medialedit.core.medial import build_skeleton
from medialedit.core.raster import trace_boundary
from medialedit.core.shape import figure_from_points, rotation_matrix

TOL = 1e-6


@st.composite
def blob_masks(draw) -> np.ndarray:
    """Unions of a few random discs and bars on a small canvas, lightly smoothed: shapes with limbs."""
    h, w = draw(st.integers(24, 48)), draw(st.integers(24, 48))
    mask = np.zeros((h, w), bool)
    yy, xx = np.mgrid[:h, :w]
    for _ in range(draw(st.integers(1, 4))):
        cx, cy = draw(st.floats(0, w - 1)), draw(st.floats(0, h - 1))
        if draw(st.booleans()):
            r = draw(st.floats(2.5, 10))
            mask |= (xx - cx) ** 2 + (yy - cy) ** 2 <= r * r
        else:
            t = math.radians(draw(st.floats(0, 180)))
            half_l, half_w = draw(st.floats(4, 18)), draw(st.floats(1.5, 4))
            u = (xx - cx) * math.cos(t) + (yy - cy) * math.sin(t)
            v = -(xx - cx) * math.sin(t) + (yy - cy) * math.cos(t)
            mask |= (np.abs(u) <= half_l) & (np.abs(v) <= half_w)
    return mask


@st.composite
def star_polygons(draw) -> np.ndarray:
    """Star-shaped random outlines (radius by angle), some with sharp spikes: valid simple polygons."""
    n = draw(st.integers(3, 24))
    angles = np.sort(np.array(draw(st.lists(st.floats(0, 2 * math.pi), min_size=n, max_size=n, unique=True))))
    radii = np.array(draw(st.lists(st.floats(5, 60), min_size=n, max_size=n)))
    centre = np.array([draw(st.floats(60, 200)), draw(st.floats(60, 200))])
    return centre + radii[:, None] * np.column_stack([np.cos(angles), np.sin(angles)])


def _separation_holds(mask: np.ndarray, figure) -> bool:
    rows, cols = np.nonzero(mask)
    inside = shapely.intersects_xy(figure, cols.astype(float), rows.astype(float))
    return bool(inside.all())


def _check_one_rotation(skeleton, data) -> None:
    """Pick a random joint and side, cut, turn; compare with shapely and the analytic rotation."""
    pts = skeleton.points
    inner = np.flatnonzero(pts[:, 2] > 1.5)
    assume(inner.size > 0)
    j = pts[inner[data.draw(st.integers(0, inner.size - 1))]]
    t = pts[data.draw(st.integers(0, len(pts) - 1))]
    angle = data.draw(st.floats(-180, 180))
    try:
        joint = resolve_joint(skeleton, j[0], j[1], t[0], t[1])
        cut = cut_fragment(skeleton, joint)
        new = cut.result(angle, thin=False)
        kept = cut.result(angle)  # what an edit keeps: the same union, thinned
    except MedialEditError as err:
        assert str(err) and "\n" not in str(err)
        return
    old = skeleton.figure
    o = np.array(cut.centre)
    # The joint's circle is inscribed: its centre is at distance r from the boundary.
    assert math.isclose(old.boundary.distance(shapely.Point(o)), cut.radius, rel_tol=1e-6, abs_tol=1e-6)
    # The two parts tile the old figure.
    assert abs(cut.moving.area + cut.rest.area - old.area) <= 1e-6 * old.area + 1e-6
    assert cut.moving.intersection(cut.rest).area <= 1e-6 * old.area + 1e-6
    # The turned part, by the analytic rotation, the rest and the disk make the new figure (up to slivers).
    a = rotation_matrix(angle)
    turned = shapely.transform(cut.moving, lambda p: (p - o) @ a.T + o)
    expected = shapely.union_all([cut.rest, turned, cut.disk])
    assert new.is_valid
    assert new.symmetric_difference(expected).area <= 1e-3 * expected.area + 0.05 * cut.radius + 1e-3
    # Thinning moves the outline by less than its tolerance (Hausdorff), and never changes the topology.
    assert kept.is_valid
    assert kept.hausdorff_distance(new) <= THIN_TOLERANCE + 1e-9
    assert len(shapely.get_parts(kept)) == len(shapely.get_parts(new))
    build_skeleton(new).check()


@given(blob_masks(), st.data())
def test_random_masks_through_the_whole_chain(mask, data):
    labels, n = ndimage.label(mask, structure=np.ones((3, 3)))
    assume(n > 0)
    try:
        boundary = trace_boundary(mask)
    except FigureError:
        # Only masks with nothing of non-zero width may be refused.
        assert all(np.linalg.matrix_rank(np.argwhere(labels == k) - np.argwhere(labels == k)[0]) <= 1
                   for k in range(1, n + 1))
        return
    assert _separation_holds(mask, boundary.figure)
    skeleton = build_skeleton(boundary.figure)
    skeleton.check()
    _check_one_rotation(skeleton, data)


@given(star_polygons(), st.data())
def test_random_polygons_through_the_whole_chain(points, data):
    try:
        figure = figure_from_points(points)
        skeleton = build_skeleton(figure)
    except FigureError as err:
        # Needles thinner than the exact stage's grid (1/1024 px) are refused, with a message, never mangled.
        assert str(err) and "\n" not in str(err)
        return
    skeleton.check()
    _check_one_rotation(skeleton, data)
