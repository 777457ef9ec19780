"""The skeleton against independent oracles on the foundation shapes, the horse, random polygons and masks."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import assume, given
from hypothesis import strategies as st

from medialedit.core.errors import FigureError
from medialedit.core.medial import build_skeleton, reconstruct
from medialedit.core.raster import trace_boundary
from tests.core import _masks
from tests.core._skeleton_oracles import (
    check_against_point_voronoi,
    check_branch_nodes,
    check_radii,
    interior_loops,
    iou,
)


def _horse(scale: int = 1):
    from skimage import data

    mask = ~data.horse().astype(bool)
    if scale > 1:
        mask = np.repeat(np.repeat(mask, scale, axis=0), scale, axis=1)
    return mask


@pytest.fixture(scope="module")
def horse():
    figure = trace_boundary(_horse()).figure
    return figure, build_skeleton(figure)


def test_horse_radii_and_branch_nodes(horse):
    figure, sk = horse
    sk.check()
    check_radii(sk, figure)
    check_branch_nodes(sk)


def test_horse_completeness(horse):
    figure, sk = horse
    assert iou(reconstruct(sk), figure) >= 0.999


def test_horse_against_point_voronoi(horse):
    figure, sk = horse
    check_against_point_voronoi(sk, figure, spacing=0.2, tol=1.0)


def test_horse_cycles_equal_holes():
    figure = trace_boundary(_horse(2)).figure
    sk = build_skeleton(figure)
    holes = sum(len(p.interiors) for p in shapely.get_parts(figure))
    assert holes >= 1
    assert sk.cycle_count() == holes
    sk.check()


@pytest.mark.parametrize("name", sorted(_masks.letter_masks()))
def test_letters(name):
    mask = _masks.letter_masks(64)[name]
    figure = trace_boundary(mask).figure
    sk = build_skeleton(figure)
    sk.check()
    check_radii(sk, figure)
    check_branch_nodes(sk)
    assert iou(reconstruct(sk), figure) >= 0.999
    comps = sk.components()
    parts = list(shapely.get_parts(figure))
    assert len(np.unique(comps)) == len(parts)
    assert sk.cycle_count() == sum(len(p.interiors) for p in parts) == _masks.holes4(mask)
    check_against_point_voronoi(sk, figure, spacing=0.2, tol=1.0)


def test_hand_drawn_polygon_with_and_without_holes():
    from medialedit.core.shape import figure_from_points

    t = np.linspace(0, 2 * np.pi, 37)[:-1]
    star = np.column_stack([100 + (40 + 25 * np.cos(5 * t)) * np.cos(t), 80 + (40 + 25 * np.cos(5 * t)) * np.sin(t)])
    plain = figure_from_points(star)
    holed = plain.difference(shapely.Point(100.3, 80.7).buffer(12, quad_segs=6))
    for fig in (plain, holed):
        sk = build_skeleton(fig)
        sk.check()
        assert shapely.hausdorff_distance(sk.figure, fig) < 1e-3  # snapped to the 1/1024 px grid
        check_radii(sk, sk.figure)
        check_branch_nodes(sk)
        assert iou(reconstruct(sk), fig) >= 0.999
        assert sk.cycle_count() == len(getattr(fig, "interiors", []))
    check_against_point_voronoi(build_skeleton(holed), holed, spacing=0.1, tol=1.0)


@st.composite
def star_polygons(draw):
    """Random star-shaped polygons (valid by construction), some with a hole, integer or not."""
    n = draw(st.integers(3, 24))
    angles = np.sort(np.array(draw(st.lists(st.floats(0, 2 * np.pi, exclude_max=True), min_size=n, max_size=n,
                                            unique=True))))
    radii = np.array(draw(st.lists(st.floats(5, 60), min_size=n, max_size=n)))
    cx, cy = draw(st.floats(-50, 50)), draw(st.floats(-50, 50))
    pts = np.column_stack([cx + radii * np.cos(angles), cy + radii * np.sin(angles)])
    if draw(st.booleans()):
        pts = np.rint(pts)
    poly = shapely.Polygon(pts)
    assume(poly.is_valid and poly.area > 20)
    if draw(st.booleans()):
        hole = shapely.Point(cx, cy).buffer(min(radii.min() * 0.5, 4), quad_segs=draw(st.integers(1, 4)))
        poly = poly.difference(hole)
    from medialedit.core.shape import normalize_figure

    try:
        return normalize_figure(poly)
    except FigureError:
        assume(False)


@pytest.mark.slow
@given(star_polygons())
def test_random_polygons(fig):
    sk = build_skeleton(fig)
    sk.check()
    check_radii(sk, sk.figure)
    check_branch_nodes(sk)
    assert iou(reconstruct(sk), sk.figure) >= 0.999
    assert sk.cycle_count() == interior_loops(sk.figure)
    check_against_point_voronoi(sk, sk.figure, spacing=0.05, tol=1.0)


@given(st.integers(0, 2**32 - 1), st.integers(6, 14), st.floats(0.35, 0.65))
def test_random_masks_through_the_chain(seed, size, density):
    rng = np.random.default_rng(seed)
    small = rng.random((size, size)) < density
    mask = _masks.clean_mask(small, 3)
    try:
        boundary = trace_boundary(mask)
    except FigureError:
        assume(False)
    fig = boundary.figure
    sk = build_skeleton(fig)
    sk.check()
    check_radii(sk, fig)
    check_branch_nodes(sk)
    assert iou(reconstruct(sk), fig) >= 0.999
    parts = list(shapely.get_parts(fig))
    assert len(np.unique(sk.components())) == len(parts)
    assert sk.cycle_count() == interior_loops(fig)
