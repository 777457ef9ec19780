"""Rotation of a fragment of the figure at a joint of its skeleton (docs/method.md, step 3).

A joint is a point O of the full skeleton with its inscribed circle S(O) of radius r and one *side*: an edge
leaving O. The side's two generating boundary sites have the tangent points C1, C2 (the feet of the
perpendiculars from O). The polyline C1-O-C2 cuts the figure in two: the moving part M_s on the side's
fragment and the rest. A rotation by ``angle`` gives ``union(rest, rotate(M_s, O, angle), S(O))``.

Coordinates are image coordinates (x = column, y = row, pixel centres at integers); angles are degrees,
positive = counter-clockwise as seen on screen (see :mod:`medialedit.core.shape.geometry`).

References
----------
.. [1] L. M. Mestetskii, "Continuous morphology of binary images: figures, skeletons, circulars", Fizmatlit,
   2009 (in Russian).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from medialedit.core.deform.fragment import tangent_direction
from medialedit.core.deform.joint import (
    MIN_JOINT_RADIUS,
    Joint,
    check_angle,
    check_finite,
    corner_message,
    loop_message,
)
from medialedit.core.deform.split import split_at
from medialedit.core.deform.thinning import thinned
from medialedit.core.errors import DeformationError
from medialedit.core.medial import Skeleton
from medialedit.core.shape import (
    Figure,
    disk,
    normalize_figure,
    polygonal_part,
    rotate_geometry,
    rotate_points,
    wrap_angle,
)

#: Chord error of the joint disk laid back onto the figure, px: a fifth of a pixel's half-width. A finer disk
#: (0.05 px) doubles its vertices, and arcs laid over arcs in a long session then pile up nearly co-circular
#: vertices, on which Boost's Voronoi predicates fall back to exact arithmetic: over 1000 random bends of the
#: hand the time per bend grew 1.5x at 0.05 px and 1.0-1.25x at 0.1 px (tests/test_soak_long.py).
DISK_CHORD_ERROR = 0.1



@dataclass(frozen=True)
class Cut:
    """The figure cut at a joint: ``moving`` (M_s) turns around ``centre``, ``rest`` stays, ``disk`` fills.

    Made by :func:`cut_fragment`; a drag previews with :meth:`figure_at` and the release applies
    :meth:`result`.

    Parameters
    ----------
    joint : Joint
        The joint that was cut.
    moving : Figure
        M_s, the part that turns: bounded by the two radii O-C1, O-C2 and the boundary arc between C1 and C2
        on the side's fragment.
    rest : BaseGeometry
        The figure without the moving part.
    disk : Polygon
        The joint's inscribed disk as a polygon (chord error :data:`DISK_CHORD_ERROR`).
    centre : (float, float)
        O, the joint's point, in pixels.
    radius : float
        The inscribed radius at O, in pixels.
    tangents : ndarray (2, 2) or None, default None
        C1 and C2, the tangent points of the side's two boundary sites.
    direction : (float, float), default (1.0, 0.0)
        The unit vector at the centre that points into the moving part (the bisector of the radii to C1, C2).
    _base : BaseGeometry or None, default None
        ``rest`` united with ``disk`` once, prepared (None: united on each call).
    """

    joint: Joint
    moving: Figure
    rest: BaseGeometry
    disk: Polygon
    centre: tuple[float, float]
    radius: float
    tangents: np.ndarray | None = field(repr=False, compare=False, default=None)
    direction: tuple[float, float] = field(repr=False, compare=False, default=(1.0, 0.0))
    _base: BaseGeometry | None = field(repr=False, compare=False, default=None)

    def figure_at(self, angle_deg: float) -> BaseGeometry:
        """The preview figure with the moving part turned by ``angle_deg`` (screen-CCW) around the centre.

        Rotate + union + disk only (the disk is its own image under the rotation, so rest and disk are
        united once when the cut is made). Valid but not normalized; see :func:`rotate_fragment`.

        Parameters
        ----------
        angle_deg : float
            The angle in degrees, counter-clockwise on screen.

        Returns
        -------
        BaseGeometry
            The polygons of the turned figure.

        Raises
        ------
        DeformationError
            For an angle that is not a finite number.
        """
        a = wrap_angle(check_angle(angle_deg))
        moved = self.moving if a == 0.0 else rotate_geometry(self.moving, self.centre, a)
        base = self._base if self._base is not None else shapely.union(self.rest, self.disk)
        out = shapely.union(base, moved)
        # an overlay may add stray lines where parts touch; the figure is the polygons
        return out if out.geom_type in ("Polygon", "MultiPolygon") else polygonal_part(out)

    def result(self, angle_deg: float, *, thin: bool = True) -> Figure:
        """The new figure after turning by ``angle_deg``, made a clean figure.

        As :meth:`figure_at`, but the disk polygon gets the four points where the radii to the tangent points
        meet the circle (C1, C2 and their turned images) as extra vertices: the corners of the rest and of
        the turned part sit on the true circle, and without them the union would keep notches up to the
        chord error deep there, each a tiny concave corner that the next skeleton would sprout a branch for.
        The union is then thinned (:func:`~medialedit.core.deform.thinning.thinned`): vertices that carry
        no shape at :data:`~medialedit.core.deform.thinning.THIN_TOLERANCE` (0.04 px, below the chord error)
        go, so that long sessions do not pile up vertices; the boundary moves by less than that tolerance.

        Parameters
        ----------
        angle_deg : float
            The angle in degrees, counter-clockwise on screen.
        thin : bool, default True
            Thin the union (False: the plain union, as :func:`rotate_fragment` gives it).

        Returns
        -------
        Figure
            ``union(rest, rotate(M_s), disk)``, normalized (see
            :func:`~medialedit.core.shape.figure.normalize_figure`) and thinned.

        Raises
        ------
        DeformationError
            For an angle that is not a finite number.
        """
        a = wrap_angle(check_angle(angle_deg))
        if self.tangents is None:
            plain = normalize_figure(self.figure_at(a))
            return _thinned(plain) if thin else plain
        moved = self.moving if a == 0.0 else rotate_geometry(self.moving, self.centre, a)
        corners = np.vstack([self.tangents, rotate_points(self.tangents, self.centre, a)])
        full_disk = _disk_through(self.disk, self.centre, self.radius, corners)
        plain = normalize_figure(shapely.union_all([self.rest, moved, full_disk]))
        return _thinned(plain) if thin else plain


def cut_fragment(skeleton: Skeleton, joint: Joint) -> Cut:
    """Cut the skeleton's figure at ``joint``: M_s on the side's fragment, the rest, and the joint's disk.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton; its figure is what is cut.
    joint : Joint
        The joint and the side whose fragment moves (see
        :func:`~medialedit.core.deform.joint.resolve_joint`).

    Returns
    -------
    Cut
        The cut, ready to turn.

    Raises
    ------
    DeformationError
        When the joint lies on a loop around a hole (the walk comes back to it), when its inscribed circle
        has (almost) zero radius, or when the cut does not separate the figure.

    References
    ----------
    .. [1] L. M. Mestetskii, "Continuous morphology of binary images: figures, skeletons, circulars",
       Fizmatlit, 2009 (in Russian): the figure as the union of its inscribed circles, cut at a circle.
    """
    point, side = joint.point, joint.side
    x, y, r = float(point.x), float(point.y), float(point.r)
    check_finite(x, y, r, what="joint coordinates")
    walk = skeleton.walk(point, side)
    if walk.returned:
        raise DeformationError(loop_message(x, y))
    if r < MIN_JOINT_RADIUS:
        raise DeformationError(corner_message(x, y, r))
    tangents = np.asarray(side.tangents, dtype=float).reshape(2, 2)
    d = tangent_direction(skeleton, point, side)
    moving, rest, bisector = split_at(skeleton.figure, (x, y), r, tangents[0], tangents[1], d)
    jdisk = disk((x, y), r, chord_error=DISK_CHORD_ERROR)
    base = shapely.union(rest, jdisk)
    shapely.prepare(base)
    return Cut(joint, moving, rest, jdisk, (x, y), r, tangents, (float(bisector[0]), float(bisector[1])), base)


def rotate_fragment(skeleton: Skeleton, joint: Joint, angle_deg: float) -> Figure:
    """One full rotation: the figure with the joint's fragment turned by ``angle_deg``, normalized.

    ``union(rest, rotate(M_s), disk(O, r))`` with a disk of chord error <= 0.1 px, made valid, slivers
    under 1e-3 px^2 removed; not thinned (:meth:`Cut.result` with ``thin=False``).

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton of the figure.
    joint : Joint
        The joint and side.
    angle_deg : float
        The angle in degrees, counter-clockwise on screen.

    Returns
    -------
    Figure
        The new figure (its skeleton is not rebuilt here).

    Raises
    ------
    DeformationError
        As :func:`cut_fragment` does, and for an angle that is not a finite number.

    References
    ----------
    .. [1] L. M. Mestetskii, "Continuous morphology of binary images: figures, skeletons, circulars",
       Fizmatlit, 2009 (in Russian): the figure as the union of its inscribed circles, cut at a circle.
    """
    angle = check_angle(angle_deg)
    return cut_fragment(skeleton, joint).result(angle, thin=False)


def _disk_through(
    polygon: Polygon, centre: tuple[float, float], radius: float, points: np.ndarray
) -> Polygon:
    """The inscribed disk polygon with ``points`` (moved onto the circle) added as vertices in angular order;
    still convex and inside the true circle."""
    o = np.asarray(centre, dtype=float)
    ring = np.asarray(polygon.exterior.coords)[:-1]
    rel = np.asarray(points, dtype=float) - o
    n = np.hypot(rel[:, 0], rel[:, 1])
    extra = o + rel[n > 0] / n[n > 0, None] * radius
    allp = np.vstack([ring, extra])
    ang = np.arctan2(allp[:, 1] - o[1], allp[:, 0] - o[0])
    order = np.argsort(ang, kind="stable")
    allp, ang = allp[order], ang[order]
    keep = np.concatenate([[True], np.diff(ang) > 1e-9])
    return Polygon(allp[keep])


def _thinned(figure: Figure) -> Figure:
    """``figure`` thinned (see :func:`~medialedit.core.deform.thinning.thinned`)."""
    return thinned(figure)
