"""Exports of an edit document: PNG (the rendered image), SVG (figure and skeleton), JSON (the skeleton
document of the current figure) and an animated GIF of the session. Every file is written atomically.

Coordinates in SVG and JSON are image coordinates (x = column, y = row, pixel centres at integers).
"""

from __future__ import annotations

import io
import json
import os
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

import numpy as np
from PIL import Image

from medialedit.core.errors import MedialEditError
from medialedit.core.files import write_atomic, write_text_atomic
from medialedit.core.output.svg import SvgDocument

if TYPE_CHECKING:
    from medialedit.core.edit import EditDocument
    from medialedit.core.medial import Skeleton


#: zlib level of written PNGs: 3 encodes about twice as fast as Pillow's default 6, for files 0-15 % larger
#: (benchmarks/bench_render.py measures both).
PNG_COMPRESS_LEVEL = 3


def _png_bytes(rgba: np.ndarray, mode: str = "RGBA") -> bytes:
    from medialedit.core.raster.pixels import to_pil

    buf = io.BytesIO()
    to_pil(rgba, mode).save(buf, format="PNG", compress_level=PNG_COMPRESS_LEVEL)
    return buf.getvalue()


def export_png(
    document: EditDocument, path: str | os.PathLike[str], *, antialias: bool = False, background: str = "auto"
) -> Path:
    """Write the rendered document as a PNG in the source's own mode, atomically.

    The mode is grey, 16-bit grey, RGB or RGBA, as the source's (see
    :func:`medialedit.core.output.render.render_native`).

    Parameters
    ----------
    document : EditDocument
        The document; its current figure is rendered.
    path : str or os.PathLike
        The PNG file.
    antialias : bool, default False
        Blend the figure's outline by pixel coverage.
    background : {"auto", "border", "inpaint"}, default "auto"
        How the object's old place is filled in a colour source (see :mod:`medialedit.core.output.fill`).

    Returns
    -------
    Path
        ``path`` as a :class:`~pathlib.Path`.

    Raises
    ------
    MedialEditError
        When the file cannot be written or the background is unknown.
    """
    from medialedit.core.output.render import render_native

    picture = render_native(document, antialias=antialias, background=background)
    data = _png_bytes(picture.array, picture.mode)
    return write_atomic(path, lambda f: f.write(data), inputs=_sources(document))


def _edge_polylines(skeleton: Skeleton, mask: np.ndarray | None = None) -> list[np.ndarray]:
    n = len(skeleton.edge_nodes)
    edges = range(n) if mask is None else np.flatnonzero(mask)
    return [np.asarray(skeleton.edge_points(int(e)))[:, :2] for e in edges]


def export_svg(
    document: EditDocument,
    path: str | os.PathLike[str],
    *,
    full: bool = False,
    circles: bool = False,
    prune_eps: float = 1.5,
    picture: bool = False,
) -> Path:
    """Write an SVG of the current figure and its pruned skeleton, atomically.

    Parameters
    ----------
    document : EditDocument
        The document.
    path : str or os.PathLike
        The SVG file.
    full : bool, default False
        Add the full skeleton underneath (faint).
    circles : bool, default False
        Add the inscribed circles at the shown skeleton's vertices.
    prune_eps : float, default 1.5
        The pruning tolerance in pixels (see :func:`~medialedit.core.medial.prune.prune`); pruning is for
        display only.
    picture : bool, default False
        Add the rendered image under everything.

    Returns
    -------
    Path
        ``path`` as a :class:`~pathlib.Path`.

    Raises
    ------
    MedialEditError
        When the file cannot be written.
    """
    from medialedit.core.medial import prune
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
    return write_text_atomic(path, svg.to_string(), inputs=_sources(document))


def skeleton_json_document(document: EditDocument, *, prune_eps: float | None = 1.5) -> dict[str, Any]:
    """The document of ``medialedit skeleton --json`` for the current figure, as a JSON-ready dict.

    Its layout is ``{"image": {"width", "height"}, "figure": {"components", "holes", "area", "perimeter",
    "rings"}, "skeleton": {"nodes": [{"x", "y", "r", "degree"}], "edges": [{"u", "v", "points": [[x, y, r],
    ...]}]}, "pruned": {...}, "operations": [...]}`` (see :mod:`medialedit.core.output.jsondoc`).

    Parameters
    ----------
    document : EditDocument
        The document.
    prune_eps : float or None, default 1.5
        The pruning tolerance of the ``"pruned"`` block in pixels; None leaves that block out.

    Returns
    -------
    dict
        The full skeleton (each edge's points run from node u to node v), the pruned one, and the rotations
        that led here.
    """
    from medialedit.core.medial import prune
    from medialedit.core.output.jsondoc import figure_json, skeleton_json

    skeleton = document.skeleton
    figure = document.figure
    w, h = document.size
    out: dict[str, Any] = {
        "image": {"width": w, "height": h},
        "figure": figure_json(figure),
        "skeleton": skeleton_json(skeleton),
    }
    if prune_eps is not None:
        out["pruned"] = skeleton_json(skeleton, prune(skeleton, prune_eps))
    out["operations"] = [op.as_dict() for op in document.operations]
    return out


def export_json(document: EditDocument, path: str | os.PathLike[str], *, prune_eps: float | None = 1.5) -> Path:
    """Write the skeleton document of the current figure as JSON, atomically.

    Parameters
    ----------
    document : EditDocument
        The document.
    path : str or os.PathLike
        The JSON file.
    prune_eps : float or None, default 1.5
        As in :func:`skeleton_json_document`.

    Returns
    -------
    Path
        ``path`` as a :class:`~pathlib.Path`.

    Raises
    ------
    MedialEditError
        When the file cannot be written.
    """
    text = json.dumps(skeleton_json_document(document, prune_eps=prune_eps), allow_nan=False)
    return write_text_atomic(path, text + "\n", inputs=_sources(document))


def gif_frames(document: EditDocument, *, frames_per_rotation: int = 12, antialias: bool = True) -> list[np.ndarray]:
    """The frames of the session's animation: the start, then each applied rotation played out.

    Parameters
    ----------
    document : EditDocument
        The document.
    frames_per_rotation : int, default 12
        Each rotation plays from 0 to its angle in this many frames; the last is the applied result.
    antialias : bool, default True
        Blend the figure's outline by pixel coverage.

    Returns
    -------
    list of ndarray (H, W, 4) uint8
        ``1 + frames_per_rotation * len(document.steps)`` frames.

    Raises
    ------
    MedialEditError
        When ``frames_per_rotation`` is below 1.
    """
    from medialedit.core.output.motion import step_frame
    from medialedit.core.output.render import render_figure

    if frames_per_rotation < 1:
        raise MedialEditError(f"frames per rotation must be at least 1, got {frames_per_rotation}")
    steps = document.steps
    frames = [render_figure(document, document.initial_figure, [], antialias=antialias)]
    before: list = []
    for step in steps:
        for i in range(1, frames_per_rotation + 1):  # a bend's or a reach's joints turn together
            figure, last = step_frame(step, i / frames_per_rotation)
            frames.append(render_figure(document, figure, before + last, antialias=antialias))
        before += last
    return frames


def export_gif(
    document: EditDocument,
    path: str | os.PathLike[str],
    *,
    frames_per_rotation: int = 12,
    frame_ms: int = 60,
    hold_ms: int = 600,
) -> Path:
    """Write an animated, looping GIF of the session (see :func:`gif_frames`), atomically.

    Parameters
    ----------
    document : EditDocument
        The document.
    path : str or os.PathLike
        The GIF file.
    frames_per_rotation : int, default 12
        Frames per rotation.
    frame_ms : int, default 60
        How long each in-between frame shows, in milliseconds.
    hold_ms : int, default 600
        How long the start and each rotation's result show, in milliseconds.

    Returns
    -------
    Path
        ``path`` as a :class:`~pathlib.Path`.

    Raises
    ------
    MedialEditError
        When the file cannot be written or ``frames_per_rotation`` is below 1.
    """
    frames = gif_frames(document, frames_per_rotation=frames_per_rotation)
    images = [_flatten(f) for f in frames]
    durations = [hold_ms] + [
        hold_ms if (i + 1) % frames_per_rotation == 0 else frame_ms for i in range(len(images) - 1)
    ]

    def write(f: IO[bytes]) -> None:
        images[0].save(
            f, format="GIF", save_all=True, append_images=images[1:], duration=durations, loop=0, optimize=False
        )

    return write_atomic(path, write, inputs=_sources(document))


def _sources(document) -> list[str]:
    """The files an export of ``document`` must not overwrite: its source image."""
    path = getattr(getattr(document, "source", None), "path", None)
    return [path] if path else []


def _flatten(rgba: np.ndarray) -> Image.Image:
    """An RGBA frame on white (GIF has no partial transparency), as a palette image."""
    a = rgba[..., 3:4].astype(float) / 255.0
    rgb = rgba[..., :3].astype(float) * a + 255.0 * (1.0 - a)
    img = Image.fromarray(np.clip(rgb + 0.5, 0, 255).astype(np.uint8), "RGB")
    return img.convert("P", palette=Image.Palette.ADAPTIVE, colors=256)


def export_figure_json(path: str | os.PathLike, document: dict) -> Path:
    """Write a document of :mod:`medialedit.core.output.jsondoc` as compact JSON, atomically.

    The document is, for example, :func:`~medialedit.core.output.jsondoc.figure_document`'s; NaN and
    infinities are refused.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write (inside a command line's transaction, ``-`` is standard output).
    document : dict
        The JSON-ready document.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    MedialEditError
        When the file cannot be written (see :func:`medialedit.core.files.write_atomic`).
    """
    text = json.dumps(document, allow_nan=False, separators=(",", ":"))
    return write_text_atomic(path, text + "\n")


def export_figure_svg(
    path: str | os.PathLike,
    size: tuple[int, int],
    figure,
    *,
    picture: np.ndarray | None = None,
    skeleton=None,
    keep: np.ndarray | None = None,
) -> Path:
    """Write an SVG of a figure, over its picture (faded) when given, with its skeleton when given.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write.
    size : (int, int)
        The image's width and height in pixels.
    figure : Figure
        The figure, drawn filled with its holes left empty.
    picture : ndarray (H, W, 4) uint8, optional
        The source image, drawn under the figure at half opacity.
    skeleton : Skeleton, optional
        The skeleton, drawn over the figure: with ``keep``, the kept edges bold over all the edges faint.
    keep : ndarray (E,) bool, optional
        The kept edges (after pruning).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    MedialEditError
        When the file cannot be written.
    """
    svg = SvgDocument(size[0], size[1], background="white")
    if picture is not None:
        svg.add_raster(picture, opacity=0.5)
        svg.add_geometry(figure, fill="#4a90d9", fill_opacity=0.35, stroke="#c0392b", stroke_width=0.4)
    else:
        svg.add_geometry(figure, fill="#4a90d9", fill_opacity=0.25, stroke="#2c3e50", stroke_width=0.4)
    if skeleton is not None:
        full = _edge_polylines(skeleton)
        if keep is not None:
            svg.add_polylines(full, stroke="#c0392b", stroke_opacity=0.3, stroke_width=0.3, class_="full-skeleton")
        shown = full if keep is None else _edge_polylines(skeleton, keep)
        svg.add_polylines(shown, stroke="#c0392b", stroke_width=0.8, stroke_linecap="round", class_="skeleton")
    return write_text_atomic(path, svg.to_string())
