"""Rendering the edited document as a picture of the source's size, in the source's own mode.

**Untouched is untouched.** The *changed region* is, for every rotation that does not cancel out (see
:func:`medialedit.core.output.motion.effective_motions`), the moved part's old place, its new place and the joint
disk, grown by :data:`~medialedit.core.output.box.GROW` px. Every pixel outside it is the source's own value,
byte for byte (grey stays grey, 16-bit grey stays 16-bit, RGB gets no alpha, RGBA keeps its alpha); all the
floating-point work happens inside the region's bounding box (a :class:`Patch`), so the cost follows the region,
not the image. A document with no rotation, or with rotations that cancel, renders exactly as its source.

Inside the region:

- *Binary sources* (two values) are drawn in their own polarity: the figure's value at every pixel centre in the
  closed figure; centres on the outline that no rotation moved keep the source's value.
- *Other sources* move their pixels with the shape: each pixel is mapped back through the rotations in reverse
  order and sampled once (bilinear) from the source, so no blur builds up with the number of edits. In the joint
  disk of a rotation the pixel turns back by a fraction of the angle that goes from 0 on the arc bordering the
  rest to 1 on the arc bordering the turned part (linearly in the angle across the gaps), so the texture bends
  through the joint instead of tearing. The object's matte (:func:`medialedit.core.raster.matte.estimate_matte`)
  moves with it, soft edge included (pixels within ``GROW`` px outside the turned part follow it), and is
  composited over the background left behind: the source with the object's old place filled by the border
  colour or inpainting (:mod:`medialedit.core.output.fill`).

Coordinates: x = column, y = row, pixel centres at integers.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from medialedit.core.deform import Cut
from medialedit.core.output.base import base_pixels, source_kind
from medialedit.core.output.box import GROW, Box
from medialedit.core.output.colour import colour_patch
from medialedit.core.output.fill import check_background
from medialedit.core.output.mapping import ExactPieces, disk_fraction, map_back, map_back_grid
from medialedit.core.output.motion import Motion, cut_motions, document_motions, effective_motions
from medialedit.core.output.region import changed_region, coverage, figure_raster, figure_raster_band
from medialedit.core.raster.pixels import NativePixels, to_rgba

if TYPE_CHECKING:
    from medialedit.core.edit.document import EditDocument


@dataclass(frozen=True)
class Patch:
    """The changed window of a rendered picture; everywhere else the picture is the source's own pixels.

    Parameters
    ----------
    box : Box
        The window.
    pixels : ndarray (h, w) or (h, w, C)
        Its native values, like the source's.
    mode : str
        The source's pixel mode (see :mod:`medialedit.core.raster.pixels`).
    region : ndarray (h, w) bool
        The pixels of the window that the changed region holds (the others are the source's too).
    """

    box: Box
    pixels: np.ndarray
    mode: str
    region: np.ndarray

    def rgba(self) -> np.ndarray:
        """The window as RGBA, what the editor shows.

        Returns
        -------
        ndarray (h, w, 4) uint8
            Straight alpha.
        """
        return to_rgba(self.pixels, self.mode)


# ---------------------------------------------------------------------------------------------- rendering


def render_patch(
    document: EditDocument, figure: BaseGeometry | None = None, motions: list[Motion] | None = None, *,
    antialias: bool = False, background: str = "auto", out: np.ndarray | None = None,
) -> Patch | None:
    """The changed window of the picture of ``figure`` reached through ``motions``.

    Parameters
    ----------
    document : EditDocument
        The document.
    figure : BaseGeometry, optional
        The figure to draw; None: the document's current figure.
    motions : list of Motion, optional
        The rotations that lead to it; None: the document's applied rotations.
    antialias : bool, default False
        Blend the figure's outline by pixel coverage.
    background : {"auto", "border", "inpaint"}, default "auto"
        How the object's old place is filled (see :mod:`medialedit.core.output.fill`).
    out : ndarray, optional
        A full-size copy of the native pixels: the window is drawn into it (the patch's pixels are a view of
        it) instead of into a copy of its own.

    Returns
    -------
    Patch or None
        None when nothing changed (no rotation, or rotations that cancel).
    """
    check_background(background)
    figure = document.figure if figure is None else figure
    motions = document_motions(document) if motions is None else motions
    eff = effective_motions(motions)
    if not eff:
        return None
    w, h = document.size
    box = _window(eff, (w, h))
    if box.empty:
        return None
    region = changed_region([(m.changed_parts(), m.centre, m.radius) for m in eff], box)
    native = base_pixels(document, antialias)
    kind, fg, bg = source_kind(document, native)
    patch = np.array(native.array[box.slices], copy=True) if out is None else out[box.slices]
    mode = native.mode
    if kind == "binary":
        _binary_patch(patch, figure, box, region, eff, (w, h), antialias, fg, bg)
        if mode == "1" and antialias:
            mode = "L"
    else:
        colour_patch(document, patch, native, figure, box, region, eff, antialias, background, disk_fraction)
    return Patch(box, patch, mode, region)


def _window(motions: list[Motion], size: tuple[int, int]) -> Box:
    """The box of everything ``motions`` change (empty when they change nothing), in an image of ``size``."""
    box = Box(0, 0, 0, 0)
    for m in motions:
        box = box.union(Box.around(m.bounds(), GROW + 1, size))
    return box


def _binary_patch(patch, figure, box, region, motions, size, antialias, fg, bg) -> None:
    """Draw the figure's value at the region's pixel centres in the closed figure, the background's elsewhere;
    centres on the outline that no rotation moved keep their value (only those are mapped back). Whole-box work
    is a few passes over (h, w) masks; the outline is found among the pixels the exact raster tested, and
    floating point is used only along it when antialiased."""
    w, h = size
    inside, band = figure_raster_band(figure, (h, w), box)
    flat = patch.reshape(patch.shape[0], patch.shape[1], -1)
    keep = _outline_kept(figure, box, inside, band[region.ravel()[band]], motions)
    saved = flat[keep].copy()
    fgv, bgv = np.asarray(fg).astype(patch.dtype), np.asarray(bg).astype(patch.dtype)
    for c in range(flat.shape[2]):
        channel = flat[..., c]
        np.copyto(channel, bgv[c], where=region)
        np.copyto(channel, fgv[c], where=inside & region)
    flat[keep] = saved  # on the outline and unmoved: the source's own value
    if not antialias:
        return
    write = region.copy()
    write[keep] = False
    cov = coverage(figure, (h, w), inside, box)
    soft = write & (cov > 0.0) & (cov < 1.0)
    rows, cols = np.nonzero(soft)
    value = cov[rows, cols][:, None]
    full = 65535 if patch.dtype == np.uint16 else 255
    blend = bgv[None, :].astype(np.float64) * (1.0 - value) + fgv[None, :].astype(np.float64) * value
    flat[rows, cols] = np.clip(blend + 0.5, 0, full).astype(patch.dtype)


def _outline_kept(figure, box: Box, inside: np.ndarray, candidates: np.ndarray, motions) -> tuple:
    """(rows, cols) of the pixels among ``candidates`` (flat indices, pixels near the outline in the region)
    that keep the source's value: in the closed figure with a 4-neighbour in the box outside it, moved by no
    rotation, and not strictly inside (on the outline)."""
    h, w = inside.shape
    f = inside.ravel()
    idx = candidates[f[candidates]]
    r, c = np.divmod(idx, w)
    edge = np.zeros(len(idx), dtype=bool)
    for ok, step in ((r > 0, -w), (r < h - 1, w), (c > 0, -1), (c < w - 1, 1)):
        edge |= ok & ~f[np.where(ok, idx + step, idx)]
    r, c = r[edge], c[edge]
    if not r.size:
        return r, c
    pts = np.column_stack([c + box.x0, r + box.y0]).astype(float)
    _, touched = map_back_grid(pts, motions, [ExactPieces(m) for m in motions], source_points=False)
    k = np.flatnonzero(~touched)
    strict = shapely.contains_xy(figure, c[k] + float(box.x0), r[k] + float(box.y0))
    return r[k[~strict]], c[k[~strict]]  # strictly inside gets the figure's value anyway


def render_native(document: EditDocument, *, antialias: bool = False, background: str = "auto") -> NativePixels:
    """The document's current picture in the source's own mode (see :mod:`medialedit.core.raster.pixels`).

    Parameters
    ----------
    document : EditDocument
        The document.
    antialias : bool, default False
        Blend the figure's outline by pixel coverage.
    background : {"auto", "border", "inpaint"}, default "auto"
        How the object's old place is filled (see :mod:`medialedit.core.output.fill`).

    Returns
    -------
    NativePixels
        The picture, byte for byte the source outside the changed region.
    """
    native = base_pixels(document, antialias)
    # the window first, the full-size copy after: while a large array is alive, every temporary of the render
    # lands on fresh memory (page faults: about a third more time for the 2 MP colour bend)
    patch = render_patch(document, antialias=antialias, background=background)
    out = np.array(native.array, copy=True)
    if patch is None:
        return NativePixels(out, native.mode)
    out[patch.box.slices] = patch.pixels
    return NativePixels(out, patch.mode)


def _base_rgba(document, antialias: bool) -> np.ndarray:
    if document.source is not None:
        return document.source.rgba
    native = base_pixels(document, antialias)
    return to_rgba(native.array, native.mode)


def render_figure(
    document: EditDocument,
    figure: BaseGeometry,
    motions: list[Motion],
    *,
    antialias: bool = False,
    background: str = "auto",
) -> np.ndarray:
    """The picture of ``figure``, reached from the document's initial figure through ``motions``.

    Parameters
    ----------
    document : EditDocument
        The document.
    figure : BaseGeometry
        The figure to draw.
    motions : list of Motion
        The rotations that lead to it.
    antialias : bool, default False
        Blend the figure's outline by pixel coverage.
    background : {"auto", "border", "inpaint"}, default "auto"
        How the object's old place is filled (see :mod:`medialedit.core.output.fill`).

    Returns
    -------
    ndarray (H, W, 4) uint8
        The picture as RGBA.
    """
    patch = render_patch(document, figure, motions, antialias=antialias, background=background)
    out = np.array(_base_rgba(document, antialias), copy=True)
    if patch is not None:
        out[patch.box.slices] = patch.rgba()
    return out


def render(document: EditDocument, *, antialias: bool = False, background: str = "auto") -> np.ndarray:
    """The document's current picture as RGBA, what the editor shows.

    Exports keep the source's mode instead (:func:`render_native`).

    Parameters
    ----------
    document : EditDocument
        The document.
    antialias : bool, default False
        Blend the figure's outline by pixel coverage.
    background : {"auto", "border", "inpaint"}, default "auto"
        How the object's old place is filled (see :mod:`medialedit.core.output.fill`).

    Returns
    -------
    ndarray (H, W, 4) uint8
        The picture, straight alpha.
    """
    return render_figure(
        document, document.figure, document_motions(document), antialias=antialias, background=background
    )


def changed_box(document: EditDocument) -> tuple[int, int, int, int] | None:
    """The window where the current picture differs from the source.

    After a bend, the display needs uploading again only within the union of this box before and after.

    Parameters
    ----------
    document : EditDocument
        The document.

    Returns
    -------
    (int, int, int, int) or None
        (x0, y0, x1, y1), ends exclusive; None: nowhere.
    """
    box = _window(effective_motions(document_motions(document)), document.size)
    return None if box.empty else box.as_tuple()


def render_preview(
    document: EditDocument, cut: Cut, angle_deg: float, *, antialias: bool = False, background: str = "auto"
) -> np.ndarray:
    """The picture during a drag: the document with ``cut`` (from ``begin_preview``) turned by ``angle_deg``.

    Parameters
    ----------
    document : EditDocument
        The document.
    cut : Cut
        The cut of the current figure (from :meth:`~medialedit.core.edit.document.EditDocument.begin_preview`).
    angle_deg : float
        The angle in degrees, counter-clockwise on screen.
    antialias : bool, default False
        Blend the figure's outline by pixel coverage.
    background : {"auto", "border", "inpaint"}, default "auto"
        How the object's old place is filled (see :mod:`medialedit.core.output.fill`).

    Returns
    -------
    ndarray (H, W, 4) uint8
        The picture as RGBA.
    """
    motions = document_motions(document) + cut_motions(cut, angle_deg)  # a BendCut: one motion per joint
    return render_figure(document, cut.figure_at(angle_deg), motions, antialias=antialias, background=background)


__all__ = [
    "Motion",
    "Patch",
    "changed_box",
    "disk_fraction",
    "figure_raster",
    "map_back",
    "render",
    "render_figure",
    "render_native",
    "render_patch",
    "render_preview",
]
