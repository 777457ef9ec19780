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

import numpy as np
import shapely

from medialedit.core.medial.skeleton import Skeleton
from medialedit.core.shape.figure import Figure, figure_rings


def ring_coords(rings: list[np.ndarray]) -> list[list[list[float]]]:
    """Rings as JSON-ready lists of [x, y], integers where the coordinates are integral."""
    out = []
    for ring in rings:
        arr = np.asarray(ring, dtype=float)
        if arr.size and np.all(arr == np.round(arr)):
            out.append(arr.astype(np.int64).tolist())
        else:
            out.append(arr.tolist())
    return out


def figure_json(figure: Figure, *, dropped_pixels: int | None = None, filled_pixels: int | None = None) -> dict:
    """The ``"figure"`` block: counts, area (px^2), perimeter (px) and rings; pixel counts when given."""
    parts = list(shapely.get_parts(figure))
    out = {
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


def skeleton_json(sk: Skeleton, edges: np.ndarray | None = None) -> dict:
    """The skeleton (or the chosen edges of it, a (E,) bool mask) as JSON-ready nodes and edges; nodes are
    renumbered over the chosen edges and their degree counts only those."""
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
