"""Figures: polygonal regions as shapely 2 geometry, and how hand-drawn or computed polygons become one.

A *figure* is a valid ``Polygon`` or ``MultiPolygon`` in image coordinates (x = column, y = row), oriented by
``shapely.orient_polygons`` (exterior rings counter-clockwise in (x, y) numbers, holes clockwise), with no
repeated vertices, no collinear vertices and no slivers (parts or holes under :data:`SLIVER_AREA` px^2).
"""

from __future__ import annotations

from typing import NamedTuple, TypeAlias

import numpy as np
import shapely
import shapely.ops
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry

from medialedit.core.errors import FigureError
from medialedit.core.shape.rings import clean_ring, rings_kept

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


def normalize_figure(geom: BaseGeometry, *, valid: bool | None = None) -> Figure:
    """``geom`` as a figure: valid, polygonal parts only, slivers dropped, collinear vertices removed, oriented.

    Parameters
    ----------
    geom : BaseGeometry
        Any shapely geometry (an overlay's result, a drawn polygon, ...).
    valid : bool or None, optional
        Whether ``geom`` is known to be valid (``geom.is_valid``), when the caller has just tested it; None: it
        is tested here.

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
    known = bool(geom.is_valid) if valid is None else bool(valid)
    if not known:
        geom = shapely.make_valid(geom)
    parts = shapely.get_parts(polygonal_part(geom))
    if shapely.has_z(geom):
        polygons, ok = [q for q in map(_clean_polygon, parts) if q is not None], False
    else:
        # the parts of a valid Polygon or MultiPolygon that cleaning leaves as they were need no second test
        polygons, ok = _clean_polygons(parts, known and isinstance(geom, Polygon | MultiPolygon))
    if not polygons:
        raise FigureError("the figure has zero area")
    result = polygons[0] if len(polygons) == 1 else MultiPolygon(polygons)
    if not ok and not result.is_valid:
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


class RingVertices(NamedTuple):
    """The rings of some polygons as flat arrays (:func:`ring_vertices`).

    Parameters
    ----------
    rings : (R,) array of LinearRing
        Each polygon's exterior, then its holes, polygon after polygon.
    part_of : (R,) int array
        The polygon of each ring.
    xy : (n, 2) float array
        The vertices in pixels, ring after ring, without the closing repeat.
    ring_of : (n,) int array
        The ring of each vertex.
    size : (R,) int array
        The vertices of each ring.
    """

    rings: np.ndarray
    part_of: np.ndarray
    xy: np.ndarray
    ring_of: np.ndarray
    size: np.ndarray


def ring_vertices(polygons: np.ndarray) -> RingVertices:
    """All rings of ``polygons`` (an array of Polygons) as one flat array of vertices, in a few vectorized calls.

    Parameters
    ----------
    polygons : (P,) array of Polygon
        Non-empty polygons.

    Returns
    -------
    RingVertices
        The rings, their polygons, their vertices without the closing repeats, and the counts.
    """
    rings, part_of = shapely.get_rings(polygons, return_index=True)
    xy, ring_of = shapely.get_coordinates(rings, return_index=True)
    size = np.bincount(ring_of, minlength=len(rings)) - 1  # shapely repeats each ring's first point at its end
    keep = np.ones(len(xy), dtype=bool)
    keep[np.cumsum(size + 1) - 1] = False
    return RingVertices(rings, part_of, xy[keep], ring_of[keep], size)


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


def _clean_polygons(parts: np.ndarray, trusted: bool) -> tuple[list[Polygon], bool]:
    """:func:`_clean_polygon` of every part, all rings cleaned in one :func:`rings_kept` call; and whether the
    figure made of the kept polygons is known to be valid (``trusted``: the parts come from a valid Polygon or
    MultiPolygon, so a part that cleaning leaves as it was is valid, and so is a MultiPolygon of such parts).
    A part left as it was is returned itself (the same coordinates as the polygon made again)."""
    parts = parts[shapely.area(parts) >= SLIVER_AREA]
    if len(parts) == 0:
        return [], False
    rings, part_of, xy, ring_of, size = ring_vertices(parts)
    kept = rings_kept(xy, np.concatenate([[0], np.cumsum(size)]), tolerance=1e-12)
    left = np.bincount(ring_of[kept], minlength=len(rings))
    ok, changed = left >= 3, left < size
    cleaned = rings.copy()
    redo = ok & changed
    if redo.any():
        sel = kept & redo[ring_of]
        cleaned[redo] = shapely.linearrings(xy[sel], indices=(np.cumsum(redo) - 1)[ring_of[sel]])
    shell = np.concatenate([[True], part_of[1:] != part_of[:-1]])
    hole = ok & ~shell
    if hole.any():
        ok[hole] = shapely.area(shapely.polygons(cleaned[hole])) >= SLIVER_AREA
    has_shell = ok[shell]
    same = (np.bincount(part_of, weights=(~ok | changed).astype(np.float64), minlength=len(parts)) == 0) & has_shell
    polygons = parts.copy()
    again = has_shell & ~same
    if again.any():
        rebuilt = ok & again[part_of]
        polygons[again] = shapely.polygons(cleaned[rebuilt], indices=(np.cumsum(again) - 1)[part_of[rebuilt]])
        has_shell[again] = shapely.area(polygons[again]) >= SLIVER_AREA
    polygons, same = polygons[has_shell], same[has_shell]
    known = same & trusted
    valid = known.copy()
    valid[~known] = shapely.is_valid(polygons[~known])
    out, flags = [], []
    for q, k, v in zip(polygons.tolist(), known.tolist(), valid.tolist(), strict=True):
        r = q if v else _repaired(q)
        if r is not None:
            out.append(r)
            flags.append((k, v))
    # one polygon: valid as tested (or known); several: only parts left as they were are known not to overlap
    whole = flags[0][1] if len(out) == 1 else bool(out) and all(k for k, _ in flags)
    return out, whole


def _repaired(poly: Polygon) -> Polygon | None:
    """An invalid cleaned polygon's largest part after ``buffer(0)``, or None when that has no area."""
    return None if poly.buffer(0).area < SLIVER_AREA else _largest(poly.buffer(0))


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
    return cleaned if cleaned.is_valid else _repaired(cleaned)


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
