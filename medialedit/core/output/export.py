"""Exports of an edit document: PNG (the rendered image), SVG (figure and skeleton), JSON (the skeleton
document of the current figure) and an animated GIF of the session. Every file is written atomically.

Coordinates in SVG and JSON are image coordinates (x = column, y = row, pixel centres at integers).
"""

from __future__ import annotations

import io
import json
import os
from pathlib import Path

import numpy as np
from PIL import Image

from medialedit.core.errors import MedialEditError
from medialedit.core.files import write_atomic, write_text_atomic
from medialedit.core.output.svg import SvgDocument


def _png_bytes(rgba: np.ndarray) -> bytes:
    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgba), "RGBA").save(buf, format="PNG")
    return buf.getvalue()


def export_png(document, path: str | os.PathLike, *, antialias: bool = False, background: str = "border") -> Path:
    """Write the rendered document (see :func:`medialedit.core.output.render.render`) as a PNG."""
    from medialedit.core.output.render import render

    data = _png_bytes(render(document, antialias=antialias, background=background))
    return write_atomic(path, lambda f: f.write(data))


def _edge_polylines(skeleton, mask: np.ndarray | None = None) -> list[np.ndarray]:
    n = len(skeleton.edge_nodes)
    edges = range(n) if mask is None else np.flatnonzero(mask)
    return [np.asarray(skeleton.edge_points(int(e)))[:, :2] for e in edges]


def export_svg(
    document,
    path: str | os.PathLike,
    *,
    full: bool = False,
    circles: bool = False,
    prune_eps: float = 1.5,
    picture: bool = False,
) -> Path:
    """Write an SVG of the current figure and its pruned skeleton (``prune_eps`` px).

    ``full`` adds the full skeleton underneath (faint), ``circles`` the inscribed circles at the shown
    skeleton's vertices, ``picture`` the rendered image under everything.
    """
    from medialedit.core.medial.prune import prune
    from medialedit.core.output.render import render

    w, h = document.size
    skeleton = document.skeleton
    svg = SvgDocument(w, h, background="white")
    if picture:
        svg.add_raster(render(document))
    svg.add_geometry(document.figure, fill="#d9d9d9" if not picture else "none", stroke="black", stroke_width=0.5)
    if full:
        svg.add_polylines(_edge_polylines(skeleton), stroke="#9ab", stroke_width=0.3, class_="full-skeleton")
    shown = np.asarray(prune(skeleton, prune_eps), dtype=bool)
    svg.add_polylines(_edge_polylines(skeleton, shown), stroke="#c00", stroke_width=0.8, class_="skeleton")
    if circles:
        nodes = np.unique(np.asarray(skeleton.edge_nodes)[shown].ravel()) if shown.any() else np.empty(0, int)
        radii = np.asarray(skeleton.node_radius)[nodes]
        keep = radii > 0
        svg.add_circles(np.asarray(skeleton.nodes)[nodes][keep], radii[keep], stroke="#36c", class_="circles")
    return svg.write(path)


def skeleton_json_document(document, *, prune_eps: float | None = 1.5) -> dict:
    """The document of ``medialedit skeleton --json`` for the current figure, as a JSON-ready dict:
    ``{"image": {"width", "height"}, "figure": {"components", "holes", "area", "perimeter", "rings"},
    "skeleton": {"nodes": [{"x", "y", "r", "degree"}], "edges": [{"u", "v", "points": [[x, y, r], ...]}]},
    "pruned": {...}, "operations": [...]}``: the full skeleton (each edge's points run from node u to node
    v), the pruned one with ``prune_eps`` (left out when ``None``), and the rotations that led here."""
    from medialedit.core.medial.prune import prune
    from medialedit.core.output.jsondoc import figure_json, skeleton_json

    skeleton = document.skeleton
    figure = document.figure
    w, h = document.size
    out = {
        "image": {"width": w, "height": h},
        "figure": figure_json(figure),
        "skeleton": skeleton_json(skeleton),
    }
    if prune_eps is not None:
        out["pruned"] = skeleton_json(skeleton, prune(skeleton, prune_eps))
    out["operations"] = [op.as_dict() for op in document.operations]
    return out


def export_json(document, path: str | os.PathLike, *, prune_eps: float | None = 1.5) -> Path:
    """Write the skeleton document (see :func:`skeleton_json_document`) of the current figure as JSON."""
    text = json.dumps(skeleton_json_document(document, prune_eps=prune_eps), allow_nan=False)
    return write_text_atomic(path, text + "\n")


def gif_frames(document, *, frames_per_rotation: int = 12, antialias: bool = True) -> list[np.ndarray]:
    """The frames (H, W, 4) of the session's animation: the start, then each applied rotation played from 0
    to its angle in ``frames_per_rotation`` steps (the last frame of each is the applied result)."""
    from medialedit.core.output.render import Motion, document_motions, render_figure

    if frames_per_rotation < 1:
        raise MedialEditError(f"frames per rotation must be at least 1, got {frames_per_rotation}")
    steps = document.steps
    motions = document_motions(document)
    frames = [render_figure(document, document.initial_figure, [], antialias=antialias)]
    for k, step in enumerate(steps):
        for i in range(1, frames_per_rotation + 1):
            if i == frames_per_rotation:
                figure, last = step.figure, motions[k]
            else:
                angle = step.angle * i / frames_per_rotation
                figure, last = step.cut.figure_at(angle), Motion.from_cut(step.cut, angle)
            frames.append(render_figure(document, figure, motions[:k] + [last], antialias=antialias))
    return frames


def export_gif(
    document, path: str | os.PathLike, *, frames_per_rotation: int = 12, frame_ms: int = 60, hold_ms: int = 600
) -> Path:
    """Write an animated GIF of the session (see :func:`gif_frames`), looping, holding the start and each
    rotation's result for ``hold_ms``."""
    frames = gif_frames(document, frames_per_rotation=frames_per_rotation)
    images = [_flatten(f) for f in frames]
    durations = [hold_ms] + [
        hold_ms if (i + 1) % frames_per_rotation == 0 else frame_ms for i in range(len(images) - 1)
    ]

    def write(f) -> None:
        images[0].save(
            f, format="GIF", save_all=True, append_images=images[1:], duration=durations, loop=0, optimize=False
        )

    return write_atomic(path, write)


def _flatten(rgba: np.ndarray) -> Image.Image:
    """An RGBA frame on white (GIF has no partial transparency), as a palette image."""
    a = rgba[..., 3:4].astype(float) / 255.0
    rgb = rgba[..., :3].astype(float) * a + 255.0 * (1.0 - a)
    img = Image.fromarray(np.clip(rgb + 0.5, 0, 255).astype(np.uint8), "RGB")
    return img.convert("P", palette=Image.Palette.ADAPTIVE, colors=256)
