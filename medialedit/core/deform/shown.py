"""The skeleton the user sees: points and sides on the shown (pruned) edges, and the shown point nearest a click.

What :func:`~medialedit.core.deform.pick.pick` uses to prefer the skeleton on screen over hidden branches.
Coordinates are image coordinates (x = column, y = row, pixel centres at integers).
"""

from __future__ import annotations

import numpy as np

from medialedit.core.medial import Side, Skeleton, SkeletonPoint
from medialedit.core.shape import project_on_segments


def point_is_shown(skeleton: Skeleton, point: SkeletonPoint, shown: np.ndarray | None) -> bool:
    """Whether ``point`` lies on the shown skeleton: inside a shown edge, or a node of one.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton.
    point : SkeletonPoint
        A point of it.
    shown : (E,) bool array or None
        The shown edges; None: all.

    Returns
    -------
    bool
        True for every point when ``shown`` is None.
    """
    if shown is None:
        return True
    if point.node is None:
        assert point.edge is not None  # not a node: a point inside an edge
        return bool(shown[int(point.edge)])
    ends = np.asarray(skeleton.edge_nodes)
    return bool(np.any(shown[(ends == int(point.node)).any(axis=1)]))


def side_is_shown(side: Side, shown: np.ndarray | None) -> bool:
    """Whether ``side``'s edge is shown.

    Parameters
    ----------
    side : Side
        A side of a skeleton point.
    shown : (E,) bool array or None
        The shown edges; None: all.

    Returns
    -------
    bool
        True for every side when ``shown`` is None.
    """
    return shown is None or bool(shown[int(side.edge)])


def nearest_shown(
    skeleton: Skeleton, click: tuple[float, float], shown: np.ndarray, reach: float
) -> SkeletonPoint | None:
    """The skeleton point on a shown edge nearest to ``click``, or None when there is none near enough.

    The chords between samples locate it, the skeleton's exact search then places it on the true piece.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton.
    click : (float, float)
        The click, in pixels.
    shown : (E,) bool array
        The shown edges.
    reach : float
        How far (px) beyond the point's radius the click may lie (the pick's
        :data:`~medialedit.core.deform.pick.DEFAULT_SNAP`).

    Returns
    -------
    SkeletonPoint or None
        The point, or None when no shown point lies within its radius plus ``reach`` of the click.
    """
    offsets = np.asarray(skeleton.edge_offsets)
    points = np.asarray(skeleton.points, dtype=float)
    rows = [points[offsets[e] : offsets[e + 1], :2] for e in np.flatnonzero(shown)]
    chords = [(r[:-1], r[1:]) for r in rows if len(r) >= 2]
    if not chords:
        return None
    a = np.vstack([c[0] for c in chords])
    b = np.vstack([c[1] for c in chords])
    q = np.asarray(click, dtype=float)
    feet, _t = project_on_segments(q[None, :], a, b)
    foot = feet[int(np.argmin(np.hypot(*(feet - q).T)))]
    point = skeleton.nearest_point(float(foot[0]), float(foot[1]))
    if not point_is_shown(skeleton, point, shown):
        return None
    if np.hypot(point.x - click[0], point.y - click[1]) > point.r + reach:
        return None
    return point


__all__ = ["nearest_shown", "point_is_shown", "side_is_shown"]
