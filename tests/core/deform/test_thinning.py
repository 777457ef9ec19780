"""Thinning after a rotation (medialedit.core.deform.thinning): the bound on how far the boundary moves, checked
with shapely's Hausdorff distance, lattice points kept, idempotence, and the vertices that must stay."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

from medialedit.core.deform import cut_fragment, resolve_joint
from medialedit.core.deform.thinning import THIN_TOLERANCE, thin_figure, thin_ring, thinned
from medialedit.core.medial import build_skeleton
from medialedit.core.shape import disk


def _hausdorff(a, b) -> float:
    # densified, so that points inside sides count, not only the vertices
    return float(shapely.hausdorff_distance(a.boundary, b.boundary, densify=0.01))


def test_a_feature_below_the_tolerance_goes():
    # a bump 0.01 px wide and 0.004 px high on the bottom side, its three vertices off the lattice
    ring = np.array([[0.0, 0.0], [4.995, 0.0], [5.0, 0.004], [5.005, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    assert thin_ring(ring).tolist() == [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]]


def test_a_vertex_beyond_the_tolerance_stays():
    ring = np.array([[0.0, 0.0], [5.0, 0.005], [5.01, 1.2 * THIN_TOLERANCE], [5.02, 0.005], [10.0, 0.0],
                     [10.0, 10.0], [0.0, 10.0]])
    kept = thin_ring(ring)
    assert [5.01, 1.2 * THIN_TOLERANCE] in kept.tolist()


def test_lattice_points_are_never_removed():
    # (5, 0) is collinear with its neighbours, but a lattice point: the traced boundary stays as it was
    ring = np.array([[0.0, 0.0], [5.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    assert thin_ring(ring) is ring


def test_the_joint_disk_keeps_every_vertex():
    """A disk polygon of chord error 0.05 px: each vertex lies about 4 x 0.05 px off its neighbours' chord."""
    for r in (3.0, 10.0, 40.0, 150.0):
        d = disk((0.3, 0.7), r, chord_error=0.05)
        assert thin_figure(d) is d


def test_a_slow_curve_loses_only_what_the_bound_allows():
    """An arc of sagitta 0.1 px in 200 vertices: each vertex is nearly straight, but they cannot all go."""
    t = np.linspace(0.0, 1.0, 200)
    sag = 0.1
    arc = np.column_stack([100.0 * t + 0.5, 4.0 * sag * t * (1.0 - t) + 0.25])
    ring = np.vstack([arc, [[100.5, -20.25], [0.5, -20.25]]])
    figure = Polygon(ring)
    thinned = thin_figure(figure)
    assert shapely.get_num_coordinates(thinned) < shapely.get_num_coordinates(figure)
    assert shapely.get_num_coordinates(thinned) > 6  # not flattened to the chord (0.1 px away)
    assert _hausdorff(figure, thinned) <= THIN_TOLERANCE + 1e-9


@st.composite
def _noisy_polygons(draw):
    """A star-shaped polygon (float corners) with extra vertices on its sides, each moved off the side by less
    than the tolerance, and a few lattice points."""
    n = draw(st.integers(3, 12))
    angles = np.sort(draw(st.lists(st.floats(0.0, 2 * math.pi - 1e-3), min_size=n, max_size=n, unique=True)))
    radii = np.array(draw(st.lists(st.floats(5.0, 60.0), min_size=n, max_size=n)))
    corners = np.column_stack([100.0 + radii * np.cos(angles), 100.0 + radii * np.sin(angles)])
    if draw(st.booleans()):
        corners[0] = np.rint(corners[0])
    ring = []
    for i in range(n):
        a, b = corners[i], corners[(i + 1) % n]
        ring.append(a)
        k = draw(st.integers(0, 5))
        d = b - a
        normal = np.array([-d[1], d[0]]) / max(np.hypot(*d), 1e-12)
        for f in sorted(draw(st.lists(st.floats(0.05, 0.95), min_size=k, max_size=k))):
            ring.append(a + f * d + draw(st.floats(-2.0, 2.0)) * THIN_TOLERANCE * normal)
            if draw(st.booleans()):  # and a tiny bump right after it
                ring.append(a + (f + 0.002) * d + draw(st.floats(-0.5, 0.5)) * THIN_TOLERANCE * normal)
    poly = Polygon(np.array(ring))
    assume(poly.is_valid and poly.area > 1.0)
    return poly


@settings(max_examples=min(60, settings().max_examples))
@given(figure=_noisy_polygons())
def test_thinning_moves_the_boundary_less_than_the_tolerance(figure):
    thinned = thin_figure(figure)
    assert thinned.is_valid
    assert _hausdorff(figure, thinned) <= THIN_TOLERANCE + 1e-6
    assert abs(thinned.area - figure.area) <= THIN_TOLERANCE * figure.length + 1e-9
    kept = {tuple(p) for p in shapely.get_coordinates(thinned)}
    lattice = [tuple(p) for p in shapely.get_coordinates(figure) if np.all(p == np.rint(p))]
    assert all(p in kept for p in lattice)
    # only fixed vertices and what the overlay made: with the thinned figure fixed, nothing is new, nothing goes
    assert thin_figure(thinned, fixed=[thinned]) is thinned
    again = thin_figure(thinned)
    assert _hausdorff(thinned, again) <= THIN_TOLERANCE + 1e-6


def test_with_fixed_geometry_only_new_vertices_and_their_neighbours_go():
    # a new vertex (5.0, 0.003) between fixed ones; a fixed tiny bump at (0.003, 5.0) far from anything new
    ring = np.array([[0.0, 0.0], [4.99, 0.001], [5.0, 0.003], [5.01, 0.001], [10.0, 0.0], [10.0, 10.0],
                     [0.0, 10.0], [0.001, 5.01], [0.003, 5.0], [0.001, 4.99]])
    figure = Polygon(ring)
    fixed = Polygon(np.delete(ring, 2, axis=0))
    thinned = thin_figure(figure, fixed=[fixed])
    left = {tuple(p) for p in shapely.get_coordinates(thinned)}
    assert (5.0, 0.003) not in left and (0.003, 5.0) in left
    assert _hausdorff(figure, thinned) <= THIN_TOLERANCE + 1e-9
    assert (0.003, 5.0) not in {tuple(p) for p in shapely.get_coordinates(thin_figure(figure))}


def test_a_rotation_result_is_thinned_within_the_tolerance(tee):
    """What an edit keeps is within the tolerance of the cut's union, with fewer or as many vertices."""
    figure, sk = tee
    cut = cut_fragment(sk, resolve_joint(sk, 140.0, 60.0, 175.0, 60.0))
    for angle in (7.0, -23.0, 41.0):
        exact = cut.result(angle, thin=False)
        result = cut.result(angle)
        assert result.equals_exact(thinned(exact), 0.0)
        assert _hausdorff(exact, result) <= THIN_TOLERANCE + 1e-9
        assert shapely.get_num_coordinates(result) <= shapely.get_num_coordinates(exact)
        plain = shapely.union_all([cut.rest, shapely.affinity.rotate(cut.moving, -angle, origin=cut.centre),
                                   disk(cut.centre, cut.radius)])
        assert result.is_valid
        assert result.symmetric_difference(plain).area <= 0.1 * cut.radius + THIN_TOLERANCE * plain.length
        assert build_skeleton(result).n_nodes > 0


@pytest.mark.parametrize("bad", [np.zeros((0, 2)), np.array([[0.5, 0.5], [1.5, 0.5], [1.0, 1.5]])])
def test_rings_of_three_or_fewer_vertices_stay(bad):
    assert thin_ring(bad) is bad
