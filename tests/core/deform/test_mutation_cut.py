"""One rotation's cut (``medialedit.core.deform.cut``): ``Cut.result`` thins by default and not when asked,
and ``rotate_fragment`` gives the figure unthinned, as documented; the thinned figure stays within the thinning
tolerance of the unthinned one. On a bar (rows 100-140, columns 20-420) turned at (200, 120). Also: a closed arc
that crosses itself still makes a valid piece."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import shapely

from medialedit.core.deform import cut_fragment, resolve_joint, rotate_fragment
from medialedit.core.deform.split import _polygon
from medialedit.core.deform.thinning import THIN_TOLERANCE
from medialedit.core.medial import build_skeleton
from medialedit.core.shape import figure_from_points

BAR = [(20, 100), (420, 100), (420, 140), (20, 140)]


@pytest.mark.parametrize("angle", [12.0, 35.0, 91.0])  # angles at which the overlay leaves vertices to thin
def test_the_result_is_thinned_by_default_and_a_full_rotation_is_not(angle):
    sk = build_skeleton(figure_from_points(BAR))
    joint = resolve_joint(sk, 200, 120, 400, 120)
    cut = cut_fragment(sk, joint)
    plain, thin = cut.result(angle, thin=False), cut.result(angle)
    assert len(shapely.get_coordinates(thin)) < len(shapely.get_coordinates(plain))
    assert plain.hausdorff_distance(thin) < THIN_TOLERANCE
    full = rotate_fragment(sk, joint, angle)
    assert shapely.equals_exact(full, plain, tolerance=0.0)
    assert shapely.equals_exact(cut.result(angle, thin=True), thin, tolerance=0.0)


@pytest.mark.parametrize("angle", [12.0, 35.0, 91.0])
def test_a_cut_without_tangent_points_is_thinned_by_default_too(angle):
    """A cut made by hand without C1, C2 (the disk laid back without its corners) follows the same ``thin``."""
    sk = build_skeleton(figure_from_points(BAR))
    cut = dataclasses.replace(cut_fragment(sk, resolve_joint(sk, 200, 120, 400, 120)), tangents=None)
    plain, thin = cut.result(angle, thin=False), cut.result(angle)
    assert len(shapely.get_coordinates(thin)) < len(shapely.get_coordinates(plain))
    assert plain.hausdorff_distance(thin) < THIN_TOLERANCE
    assert shapely.symmetric_difference(plain, cut.figure_at(angle)).area < 1e-6


def test_a_closed_arc_that_crosses_itself_is_made_a_valid_polygonal_piece():
    """The closed arc (ring arc plus the centre) of a cut may cross itself; the piece made of it is valid."""
    bow = np.array([(0.0, 0.0), (10.0, 10.0), (10.0, 0.0), (0.0, 10.0)])
    piece, as_built = _polygon(bow)
    assert piece.is_valid and piece.geom_type in ("Polygon", "MultiPolygon")
    assert math.isclose(piece.area, 50.0)  # two triangles of 25
    assert not as_built  # repaired: the cut must not take it as one of its two simple pieces
    square = np.array([(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)])
    square_piece, as_built = _polygon(square)
    assert square_piece.equals(shapely.Polygon(square)) and as_built
