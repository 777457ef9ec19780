import math

import numpy as np
import shapely
from hypothesis import given
from hypothesis import strategies as st

from medialedit.core.shape import disk, rotate_geometry, rotate_points, rotation_matrix

angles = st.floats(-720, 720, allow_nan=False)


def test_positive_angle_turns_right_towards_up_the_screen():
    # On screen y grows downwards: "up" is -y. A quarter turn counter-clockwise sends +x to -y.
    np.testing.assert_allclose(rotation_matrix(90) @ [1, 0], [0, -1], atol=1e-12)
    np.testing.assert_allclose(rotation_matrix(90) @ [0, -1], [-1, 0], atol=1e-12)


@given(angles, angles)
def test_rotations_compose_and_preserve_distances(a, b):
    np.testing.assert_allclose(rotation_matrix(a) @ rotation_matrix(b), rotation_matrix(a + b), atol=1e-9)
    pts = np.array([[3.0, 4.0], [-1.5, 2.0]])
    out = rotate_points(pts, (1.0, 1.0), a)
    np.testing.assert_allclose(np.linalg.norm(out - [1, 1], axis=1), np.linalg.norm(pts - [1, 1], axis=1))
    # Against the complex-number oracle in y-up numbers: flip y, rotate by +a, flip back.
    z = ((pts[:, 0] - 1) - 1j * (pts[:, 1] - 1)) * np.exp(1j * math.radians(a))
    np.testing.assert_allclose(out, np.column_stack([z.real + 1, -z.imag + 1]), atol=1e-9)


def test_rotate_geometry_keeps_area_and_moves_centroid_analytically():
    square = shapely.box(10, 0, 12, 2)
    turned = rotate_geometry(square, (0, 0), 90)
    assert math.isclose(turned.area, square.area)
    np.testing.assert_allclose(turned.centroid.coords[0], [1, -11], atol=1e-9)


@given(st.floats(0.1, 500), st.floats(0.01, 0.5))
def test_disk_is_inside_circle_within_chord_error(r, err):
    d = disk((5.0, -3.0), r, chord_error=err)
    pts = np.asarray(d.exterior.coords)
    np.testing.assert_allclose(np.hypot(pts[:, 0] - 5, pts[:, 1] + 3), r, rtol=1e-9)
    # The farthest circle point from the polygon is the middle of a side: the sagitta.
    assert r - shapely.Point(5, -3).distance(d.exterior) <= err + 1e-9
