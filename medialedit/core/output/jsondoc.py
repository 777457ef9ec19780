"""The JSON documents of the figure and its skeleton, shared by the command line and the exports.

Layout (image coordinates, x = column, y = row)::

    {"image": {"width", "height"},
     "figure": {"components", "holes", "area", "perimeter", "rings": [[[x, y], ...], ...],
                "dropped_pixels", "filled_pixels"},
     "skeleton": {"nodes": [{"x", "y", "r", "degree"}], "edges": [{"u", "v", "points": [[x, y, r], ...]}]},
     "pruned": {... the same for the shown edges ...}}

Rings: each outer ring followed by its holes, without the repeated closing point. Each edge's points run from
node u to node v and include both.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import shapely

from medialedit.core.medial import Skeleton
from medialedit.core.shape import Figure, figure_rings


def ring_coords(rings: Sequence[np.ndarray]) -> list[list[list[float]]]:
    """Rings as JSON-ready lists of [x, y], integers where the coordinates are integral.

    Parameters
    ----------
    rings : sequence of ndarray (n, 2)
        The rings.

    Returns
    -------
    list of list of [x, y]
        One list of points per ring; a ring whose coordinates are all integral gets ints.
    """
    out: list[list[list[float]]] = []
    for ring in rings:
        arr = np.asarray(ring, dtype=float)
        if arr.size and np.all(arr == np.round(arr)):
            out.append(arr.astype(np.int64).tolist())
        else:
            out.append(arr.tolist())
    return out


def figure_json(
    figure: Figure, *, dropped_pixels: int | None = None, filled_pixels: int | None = None
) -> dict[str, Any]:
    """The ``"figure"`` block: counts, area (px^2), perimeter (px) and rings; pixel counts when given.

    Parameters
    ----------
    figure : Figure
        The figure.
    dropped_pixels, filled_pixels : int or None, default None
        The mask pixels the traced figure leaves out or adds; left out of the block when None.

    Returns
    -------
    dict
        ``{"components", "holes", "area", "perimeter", "rings"}`` and the pixel counts given.
    """
    parts = list(shapely.get_parts(figure))
    out: dict[str, Any] = {
        "components": len(parts),
        "holes": sum(len(p.interiors) for p in parts),
        "area": float(figure.area),
        "perimeter": float(figure.length),
        "rings": ring_coords(figure_rings(figure)),
    }
    if dropped_pixels is not None:
        out["dropped_pixels"] = int(dropped_pixels)
    if filled_pixels is not None:
        out["filled_pixels"] = int(filled_pixels)
    return out


def skeleton_json(sk: Skeleton, edges: np.ndarray | None = None) -> dict[str, Any]:
    """The skeleton, or the chosen edges of it, as JSON-ready nodes and edges.

    Parameters
    ----------
    sk : Skeleton
        The full skeleton.
    edges : ndarray (E,) bool or None, default None
        The edges to write (for example :func:`~medialedit.core.medial.prune.prune`'s); None: all.

    Returns
    -------
    dict
        ``{"nodes": [{"x", "y", "r", "degree"}], "edges": [{"u", "v", "points": [[x, y, r], ...]}]}``; the
        nodes are renumbered over the chosen edges and their degree counts only those.
    """
    keep = np.ones(sk.n_edges, dtype=bool) if edges is None else np.asarray(edges, dtype=bool)
    chosen = np.flatnonzero(keep)
    used = np.unique(sk.edge_nodes[chosen]) if len(chosen) else np.zeros(0, dtype=np.int64)
    number = np.full(sk.n_nodes, -1, dtype=np.int64)
    number[used] = np.arange(len(used))
    degree = np.bincount(number[sk.edge_nodes[chosen]].ravel(), minlength=len(used))
    nodes = [
        {"x": float(sk.nodes[n, 0]), "y": float(sk.nodes[n, 1]), "r": float(sk.node_radius[n]), "degree": int(d)}
        for n, d in zip(used.tolist(), degree.tolist(), strict=True)
    ]
    out_edges = [
        {
            "u": int(number[sk.edge_nodes[e, 0]]),
            "v": int(number[sk.edge_nodes[e, 1]]),
            "points": sk.edge_points(e).tolist(),
        }
        for e in chosen.tolist()
    ]
    return {"nodes": nodes, "edges": out_edges}


def figure_document(
    size: tuple[int, int],
    figure: Figure,
    *,
    skeleton: Skeleton | None = None,
    keep: np.ndarray | None = None,
    dropped_pixels: int | None = None,
    filled_pixels: int | None = None,
) -> dict:
    """The whole document of this module's layout: the image size, the figure and, when given, its skeleton.

    Parameters
    ----------
    size : (int, int)
        The image's width and height in pixels.
    figure : Figure
        The figure.
    skeleton : Skeleton, optional
        Its full skeleton, written under ``"skeleton"``.
    keep : ndarray (E,) bool, optional
        The skeleton's kept edges (after pruning), written under ``"pruned"``; needs ``skeleton``.
    dropped_pixels, filled_pixels : int, optional
        The boundary stage's pixel counts, written in the ``"figure"`` block when given.

    Returns
    -------
    dict
        The JSON-ready document: ``"image"``, ``"figure"``, and ``"skeleton"`` and ``"pruned"`` when given.
    """
    out: dict = {
        "image": {"width": int(size[0]), "height": int(size[1])},
        "figure": figure_json(figure, dropped_pixels=dropped_pixels, filled_pixels=filled_pixels),
    }
    if skeleton is not None:
        out["skeleton"] = skeleton_json(skeleton)
        if keep is not None:
            out["pruned"] = skeleton_json(skeleton, keep)
    return out
