"""Figures: polygonal regions as shapely 2 geometry, and how hand-drawn or computed polygons become one.

A *figure* is a valid ``Polygon`` or ``MultiPolygon`` in image coordinates (x = column, y = row), oriented by
``shapely.orient_polygons`` (exterior rings counter-clockwise in (x, y) numbers, holes clockwise), with no
repeated vertices, no collinear vertices and no slivers (parts or holes under :data:`SLIVER_AREA` px^2).
"""

from __future__ import annotations

from typing import TypeAlias

import numpy as np
import shapely
import shapely.ops
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry

from medialedit.core.errors import FigureError
from medialedit.core.shape.rings import clean_ring

#: Largest absolute coordinate a figure may have, in pixels (the exact Voronoi stage works in 32-bit integers).
MAX_COORDINATE = 1_000_000.0
#: Parts and holes smaller than this many square pixels are dropped as numerical slivers.
SLIVER_AREA = 1e-3

#: A figure: a valid, oriented Polygon or MultiPolygon (see the module docstring).
Figure: TypeAlias = Polygon | MultiPolygon


def figure_from_points(points: np.ndarray | list) -> Figure:
    """The figure bounded by a hand-drawn closed polyline of points (N, 2), x = column, y = row.

    Repeated points are dropped, a self-intersecting outline is repaired (a bow-tie becomes two triangles),
    collinear runs are merged.

    Parameters
    ----------
    points : array_like (N, 2)
        The polyline's points; the closing point may be repeated or left out.

    Returns
    -------
    Figure
        The normalized figure (see :func:`normalize_figure`).

    Raises
    ------
    FigureError
        For fewer than three distinct points, NaN or infinite coordinates, coordinates beyond
        :data:`MAX_COORDINATE`, or zero area.
    """
    try:
        pts = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise FigureError("a polygon needs numeric (x, y) points") from None
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise FigureError("a polygon needs a list of (x, y) points")
    if not np.all(np.isfinite(pts)):
        raise FigureError("the polygon has a NaN or infinite coordinate")
    if pts.size and np.abs(pts).max() > MAX_COORDINATE:
        raise FigureError(f"the polygon has a coordinate beyond {MAX_COORDINATE:.0f} px")
    if len(np.unique(pts, axis=0)) < 3:
        raise FigureError("a polygon needs at least three distinct points")
    geom = Polygon(pts)
    return normalize_figure(geom)


def normalize_figure(geom: BaseGeometry) -> Figure:
    """``geom`` as a figure: valid, polygonal parts only, slivers dropped, collinear vertices removed, oriented.

    Parameters
    ----------
    geom : BaseGeometry
        Any shapely geometry (an overlay's result, a drawn polygon, ...).

    Returns
    -------
    Figure
        The figure.

    Raises
    ------
    FigureError
        When no area is left.
    """
    if geom is None or geom.is_empty:
        raise FigureError("the figure is empty")
    if not geom.is_valid:
        geom = shapely.make_valid(geom)
    polygons = []
    for part in shapely.get_parts(polygonal_part(geom)):
        cleaned = _clean_polygon(part)
        if cleaned is not None:
            polygons.append(cleaned)
    if not polygons:
        raise FigureError("the figure has zero area")
    result = polygons[0] if len(polygons) == 1 else MultiPolygon(polygons)
    if not result.is_valid:
        # Cleaning can make touching parts overlap by a hair; one more repair settles it.
        result = polygonal_part(shapely.make_valid(result))
        parts = [p for p in shapely.get_parts(result) if p.area >= SLIVER_AREA]
        if not parts:
            raise FigureError("the figure has zero area")
        result = parts[0] if len(parts) == 1 else MultiPolygon(parts)
    return shapely.orient_polygons(result)


def figure_covers(geom: BaseGeometry, x: float, y: float) -> bool:
    """Whether the point (x, y) lies in the closed region ``geom`` (a figure or a part of one): a hit test.

    Parameters
    ----------
    geom : BaseGeometry
        The region.
    x, y : float
        The point, in pixels.

    Returns
    -------
    bool
        True on the boundary too.
    """
    return bool(shapely.intersects_xy(geom, float(x), float(y)))


def figure_rings(figure: Figure) -> list[np.ndarray]:
    """The rings of a figure, each outer ring followed by its holes.

    Parameters
    ----------
    figure : Figure
        The figure.

    Returns
    -------
    list of ndarray (n, 2)
        The rings without the repeated closing point.
    """
    rings = []
    for part in shapely.get_parts(figure):
        rings.append(np.asarray(part.exterior.coords)[:-1])
        rings.extend(np.asarray(h.coords)[:-1] for h in part.interiors)
    return rings


def polygonal_part(geom: BaseGeometry) -> Polygon | MultiPolygon:
    """Only the polygons of a geometry: overlays and repairs (``make_valid``, unions) may add lines and points.

    Parameters
    ----------
    geom : shapely geometry
        Any geometry, a collection included.

    Returns
    -------
    Polygon or MultiPolygon
        Its polygonal parts (an empty ``Polygon`` when there are none).
    """
    polys = [q for p in shapely.get_parts(geom) if isinstance(p, Polygon | MultiPolygon)
             for q in shapely.get_parts(p) if not q.is_empty]
    if not polys:
        return Polygon()
    return polys[0] if len(polys) == 1 else MultiPolygon(polys)


def _clean_polygon(poly: Polygon) -> Polygon | None:
    if poly.area < SLIVER_AREA:
        return None
    shell = _clean_ring(np.asarray(poly.exterior.coords)[:-1])
    if shell is None:
        return None
    holes = []
    for interior in poly.interiors:
        ring = _clean_ring(np.asarray(interior.coords)[:-1])
        if ring is not None and Polygon(ring).area >= SLIVER_AREA:
            holes.append(ring)
    cleaned = Polygon(shell, holes)
    if cleaned.area < SLIVER_AREA:
        return None
    if not cleaned.is_valid:
        return None if cleaned.buffer(0).area < SLIVER_AREA else _largest(cleaned.buffer(0))
    return cleaned


def _largest(geom: BaseGeometry) -> Polygon:
    return max(shapely.get_parts(geom), key=lambda p: p.area)


def _clean_ring(ring: np.ndarray) -> np.ndarray | None:
    """The ring cleaned with a relative tolerance of 1e-12 (see :func:`~medialedit.core.shape.rings.clean_ring`),
    or None when fewer than three vertices remain."""
    pts = clean_ring(ring, tolerance=1e-12)
    return pts if len(pts) >= 3 else None


def piece_holding(polygon: BaseGeometry, line: np.ndarray, probe: shapely.Point) -> BaseGeometry:
    """The piece of ``polygon`` cut along a polyline that holds ``probe``.

    Parameters
    ----------
    polygon : Polygon
        The region to cut.
    line : (k, 2) array
        The polyline, in pixels; its ends should lie just outside the region.
    probe : shapely Point
        A point of the wanted piece.

    Returns
    -------
    Polygon or MultiPolygon
        The smallest piece that covers ``probe``, or an empty ``Polygon`` when none does.
    """
    cut = shapely.ops.split(polygon, shapely.LineString(np.asarray(line, dtype=float)))
    holding = [g for g in shapely.get_parts(cut) if isinstance(g, Polygon) and g.covers(probe)]
    return polygonal_part(min(holding, key=lambda g: g.area)) if holding else Polygon()
