"""Rendering the edited document as a picture of the source's size, in the source's own mode.

**Untouched is untouched.** The *changed region* is, for every rotation that does not cancel out (see
:func:`medialedit.core.output.motion.effective_motions`), the moved part's old place, its new place and the joint
disk, grown by :data:`~medialedit.core.output.region.GROW` px. Every pixel outside it is the source's own value,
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

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from medialedit.core.deform import Cut
from medialedit.core.output.base import base_pixels, source_kind
from medialedit.core.output.fill import (
    background_crop,
    check_background,
    fill_colour,
    native_alpha,
    premultiply,
    unpremultiply,
)
from medialedit.core.output.motion import Motion, document_motions, effective_motions
from medialedit.core.output.region import GROW, Box, changed_region, coverage, figure_raster, fill_polygons, grow
from medialedit.core.raster.matte import erode_cross, estimate_matte
from medialedit.core.raster.pixels import NativePixels, to_rgba

TWO_PI = 2.0 * math.pi
#: Extra pixels read around the changed region's box for sampling (bilinear neighbours, the soft edge).
SAMPLE_MARGIN = GROW + 3


@dataclass(frozen=True)
class Patch:
    """The changed window of a rendered picture: ``pixels`` (native values, like the source) fill ``box``;
    everywhere else the picture is the source's own pixels. ``region`` (h, w) bool marks the pixels inside the
    box that the changed region holds (the others in the box are the source's too)."""

    box: Box
    pixels: np.ndarray
    mode: str
    region: np.ndarray

    def rgba(self) -> np.ndarray:
        """The window as (h, w, 4) uint8 RGBA (what the editor shows)."""
        return to_rgba(self.pixels, self.mode)


def disk_fraction(theta: np.ndarray, rest_arc: tuple[float, float], moving_arc: tuple[float, float]) -> np.ndarray:
    """The fraction of the rotation (0..1) for disk points at angles ``theta`` (radians, atan2 in (x, y)).

    1 on the moving arc (it wins where the arcs overlap: the turned part lies on top), 0 on the rest arc,
    and in each gap between the arcs linear in the angle from the value of the arc before it to the value of
    the arc after it.
    """
    theta = np.asarray(theta, dtype=float) % TWO_PI
    r0, rw = rest_arc
    m0, mw = moving_arc
    in_m = (theta - m0) % TWO_PI <= mw
    in_r = (theta - r0) % TWO_PI <= rw
    # gap: back to the end of the previous arc, forward to the start of the next
    back_r, back_m = (theta - (r0 + rw)) % TWO_PI, (theta - (m0 + mw)) % TWO_PI
    fwd_r, fwd_m = (r0 - theta) % TWO_PI, (m0 - theta) % TWO_PI
    v0 = np.where(back_m < back_r, 1.0, 0.0)
    db = np.minimum(back_r, back_m)
    v1 = np.where(fwd_m < fwd_r, 1.0, 0.0)
    df = np.minimum(fwd_r, fwd_m)
    total = db + df
    gap = v0 + (v1 - v0) * np.divide(db, total, out=np.zeros_like(db), where=total > 0)
    return np.where(in_m, 1.0, np.where(in_r, 0.0, gap))


@dataclass(frozen=True)
class _Grids:
    """One motion's pieces rasterized in a box (its after-coordinates): the turned part, its soft edge outside
    the figure, and the rest."""

    moved: np.ndarray
    edge: np.ndarray
    rest: np.ndarray
    box: Box

    @classmethod
    def of(cls, m: Motion, box: Box) -> _Grids:
        moved = np.asarray(fill_polygons(m.moved, box))
        rest = np.asarray(fill_polygons(m.rest, box))
        return cls(moved, grow(moved, GROW) & ~moved & ~rest, rest, box)

    def at(self, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(moved, edge, rest) of points (M, 2), looked up at their nearest pixels (False outside the box)."""
        box = self.box
        ix = np.rint(pts[:, 0]).astype(np.intp) - box.x0
        iy = np.rint(pts[:, 1]).astype(np.intp) - box.y0
        valid = (ix >= 0) & (ix < box.width) & (iy >= 0) & (iy < box.height)
        ix, iy = np.clip(ix, 0, box.width - 1), np.clip(iy, 0, box.height - 1)
        return valid & self.moved[iy, ix], valid & self.edge[iy, ix], valid & self.rest[iy, ix]


@dataclass(frozen=True)
class _Exact:
    """One motion's pieces tested exactly at points (for a few points in a large box: no rasters)."""

    motion: Motion

    def at(self, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(moved, edge, rest) of points (M, 2): in the closed turned part, within :data:`GROW` px outside it
        and not in the rest, in the closed rest."""
        m = self.motion
        x, y = pts[:, 0], pts[:, 1]
        moved = shapely.intersects_xy(m.moved, x, y)
        rest = shapely.intersects_xy(m.rest, x, y)
        edge = np.zeros(len(pts), dtype=bool)
        k = np.flatnonzero(~moved & ~rest)
        if k.size:
            edge[k] = shapely.dwithin(m.moved, shapely.points(x[k], y[k]), GROW)
        return moved, edge, rest


def _map_back_grid(pts: np.ndarray, motions: list[Motion], grids: list, *, source_points: bool = True):
    """Map points (M, 2) of the picture back to the source through ``motions`` (pieces looked up in ``grids``,
    one :class:`_Grids` or :class:`_Exact` a motion): (source points (M, 2), touched (M,) bool: some rotation
    moved it). Without ``source_points`` only ``touched`` is exact (the first motion's turn is not done)."""
    pts = np.array(pts, dtype=float, copy=True)
    touched = np.zeros(len(pts), dtype=bool)
    for k, m, g in zip(range(len(motions) - 1, -1, -1), reversed(motions), reversed(grids), strict=True):
        ox, oy = m.centre
        rx, ry = pts[:, 0] - ox, pts[:, 1] - oy
        d2 = rx * rx + ry * ry
        in_disk = d2 <= m.radius * m.radius
        g_moved, g_edge, g_rest = g.at(pts)
        moved = g_moved & ~in_disk
        edge = g_edge & ~in_disk & ~moved
        band = (d2 <= (m.radius + GROW) ** 2) & ~in_disk & ~moved & ~edge & ~g_rest
        frac = in_disk | band
        moving = moved | edge | frac
        touched |= moving
        if not moving.any() or (k == 0 and not source_points):
            continue
        phi = math.radians(m.angle)  # the inverse of a screen-CCW turn by phi is a turn by +phi in atan2 terms
        t = np.where(moved | edge, phi, 0.0)
        d = np.flatnonzero(frac)
        if d.size:
            t[d] = phi * disk_fraction(np.arctan2(ry[d], rx[d]), m.rest_arc, m.moving_arc)
        c, s = np.cos(t[moving]), np.sin(t[moving])
        x, y = rx[moving], ry[moving]
        pts[moving, 0] = ox + c * x - s * y
        pts[moving, 1] = oy + s * x + c * y
    return pts, touched


def map_back(points: np.ndarray, motions: list[Motion]) -> tuple[np.ndarray, np.ndarray]:
    """Map points (M, 2) of the edited picture back to the source: (source points (M, 2), untouched (M,) bool).

    ``untouched`` is True where every rotation left the point where it was.
    """
    pts = np.asarray(points, dtype=float)
    eff = [m for m in motions if m.angle != 0.0]
    if not len(pts) or not eff:
        return pts.copy(), np.ones(len(pts), dtype=bool)
    lo, hi = np.floor(pts.min(axis=0)) - GROW - 2, np.ceil(pts.max(axis=0)) + GROW + 2
    box = Box(int(lo[0]), int(lo[1]), int(hi[0]) + 1, int(hi[1]) + 1)
    src, touched = _map_back_grid(pts, eff, [_Grids.of(m, box) for m in eff])
    return src, ~touched


Corners = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def corners(shape: tuple[int, int], pts: np.ndarray) -> Corners:
    """The bilinear neighbours and weights of points (M, 2) (x, y) in an (h, w) window, clamped at its border:
    (y0, x0, y1, x1, fx (M, 1), fy (M, 1))."""
    h, w = shape
    x = np.clip(pts[:, 0], 0.0, w - 1.0)
    y = np.clip(pts[:, 1], 0.0, h - 1.0)
    x0 = np.minimum(np.floor(x).astype(np.intp), max(w - 2, 0))
    y0 = np.minimum(np.floor(y).astype(np.intp), max(h - 2, 0))
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = (x - x0).astype(np.float32)[:, None], (y - y0).astype(np.float32)[:, None]
    return y0, x0, y1, x1, fx, fy


def gather(image: np.ndarray, c: Corners, k: np.ndarray | None = None) -> np.ndarray:
    """Bilinear samples (M, C) of (h, w, C) float32 at the points of ``c`` (only those of index ``k``)."""
    y0, x0, y1, x1, fx, fy = c if k is None else (v[k] for v in c)
    w = image.shape[1]
    flat = image.reshape(-1, image.shape[2])
    r0, r1 = y0 * w, y1 * w
    a, b = np.take(flat, r0 + x0, axis=0), np.take(flat, r0 + x1, axis=0)
    top = a + (b - a) * fx
    a, b = np.take(flat, r1 + x0, axis=0), np.take(flat, r1 + x1, axis=0)
    bottom = a + (b - a) * fx
    return top + (bottom - top) * fy


def bilinear(image: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Sample (h, w, C) float32 at points (M, 2) (x, y in the window's pixels), clamped at its border: (M, C)."""
    return gather(image, corners(image.shape[:2], pts))


# ---------------------------------------------------------------------------------------------- rendering


def render_patch(
    document, figure: BaseGeometry | None = None, motions: list[Motion] | None = None, *,
    antialias: bool = False, background: str = "auto", out: np.ndarray | None = None,
) -> Patch | None:
    """The changed window of the picture of ``figure`` reached through ``motions`` (default: the document's
    current figure and applied rotations); None when nothing changed (no rotation, or rotations that cancel).
    With ``out``, a full-size copy of the native pixels, the window is drawn into it (the patch's pixels are a
    view of it) instead of into a copy of its own."""
    check_background(background)
    figure = document.figure if figure is None else figure
    motions = document_motions(document) if motions is None else motions
    eff = effective_motions(motions)
    if not eff:
        return None
    w, h = document.size
    box = Box(0, 0, 0, 0)
    for m in eff:
        box = box.union(Box.around(m.bounds(), GROW + 1, (w, h)))
    if box.empty:
        return None
    region = changed_region([([m.moved, m.moving], m.centre, m.radius) for m in eff], box)
    native = base_pixels(document, antialias)
    kind, fg, bg = source_kind(document, native)
    patch = np.array(native.array[box.slices], copy=True) if out is None else out[box.slices]
    mode = native.mode
    if kind == "binary":
        _binary_patch(patch, figure, box, region, eff, [_Exact(m) for m in eff], (w, h), antialias, fg, bg)
        if mode == "1" and antialias:
            mode = "L"
    else:
        grids = [_Grids.of(m, box) for m in eff]
        rows, cols = np.nonzero(region)
        pts = np.column_stack([cols + box.x0, rows + box.y0]).astype(float)
        src, touched = _map_back_grid(pts, eff, grids)
        _colour_patch(
            document, patch, native, figure, box, (rows, cols), src, touched, grids[-1].rest, antialias, background
        )
    return Patch(box, patch, mode, region)


def _binary_patch(patch, figure, box, region, motions, grids, size, antialias, fg, bg) -> None:
    """Draw the figure's value at the region's pixel centres in the closed figure, the background's elsewhere;
    centres on the outline that no rotation moved keep their value (only those are mapped back). Works on
    whole (h, w) masks of the box; floating point only along the outline when antialiased."""
    w, h = size
    inside = figure_raster(figure, (h, w), box)
    # candidates for "on the outline": figure pixels next to a pixel outside it, in the region
    edge = inside & ~erode_cross(inside) & region
    write = region.copy()
    rows, cols = np.nonzero(edge)
    if rows.size:
        pts = np.column_stack([cols + box.x0, rows + box.y0]).astype(float)
        _, touched = _map_back_grid(pts, motions, grids, source_points=False)
        k = np.flatnonzero(~touched)
        strict = shapely.contains_xy(figure, cols[k] + float(box.x0), rows[k] + float(box.y0))
        write[rows[k[~strict]], cols[k[~strict]]] = False  # strictly inside gets the figure's value anyway
    flat = patch.reshape(patch.shape[0], patch.shape[1], -1)
    fgv, bgv = np.asarray(fg).astype(patch.dtype), np.asarray(bg).astype(patch.dtype)
    for c in range(flat.shape[2]):
        channel = flat[..., c]
        np.copyto(channel, np.where(inside, fgv[c], bgv[c]), where=write)
    if not antialias:
        return
    cov = coverage(figure, (h, w), inside, box)
    soft = write & (cov > 0.0) & (cov < 1.0)
    rows, cols = np.nonzero(soft)
    value = cov[rows, cols][:, None]
    full = 65535 if patch.dtype == np.uint16 else 255
    blend = bgv[None, :].astype(np.float64) * (1.0 - value) + fgv[None, :].astype(np.float64) * value
    flat[rows, cols] = np.clip(blend + 0.5, 0, full).astype(patch.dtype)


def _colour_patch(document, patch, native, figure, box, where, src, touched, rest, antialias, background) -> None:
    """Composite the moved pixels (colour and matte sampled at their source points) over what lies under them:
    the source where its content stays, the background fill where the object left."""
    rows, cols = where
    size = document.size
    full = native.full_scale
    outer = box.grow(SAMPLE_MARGIN, size)
    ai = native_alpha(native.array)
    crop = native.array[outer.slices].astype(np.float32).reshape(outer.height, outer.width, -1)
    pm = premultiply(crop, ai, full)
    wide = outer.grow(GROW, size)
    hole = grow(np.asarray(document.mask[wide.slices], dtype=bool), GROW)
    hole = hole[outer.y0 - wide.y0 : outer.y1 - wide.y0, outer.x0 - wide.x0 : outer.x1 - wide.x0]
    fill = background_crop(document, pm, hole, background, fill_colour(document, native.array), full)
    use_alpha = bool(document.source.has_alpha) and not getattr(document.mask_options, "ignore_alpha", False)
    matte = estimate_matte(document.source, document.mask, (outer.y0, outer.y1, outer.x0, outer.x1),
                           use_alpha=use_alpha)
    # what stays of the object: the last rotation's rest where no rotation moved the pixel
    stay = np.array(rest, copy=True)
    stay[rows[touched], cols[touched]] = False
    keep = grow(stay, GROW)[rows, cols] & ~touched
    dy, dx = box.y0 - outer.y0, box.x0 - outer.x0
    orow, ocol = rows + dy, cols + dx
    stays = keep | ~hole[orow, ocol]  # the source's own content is what shows there
    flat = patch.reshape(patch.shape[0], patch.shape[1], -1)
    gone = np.flatnonzero(~touched & ~stays)
    if gone.size:
        flat[rows[gone], cols[gone]] = _to_native(fill[orow[gone], ocol[gone]], ai, full, patch.dtype)
    t = np.flatnonzero(touched)
    if not t.size:
        return
    c = corners(pm.shape[:2], src[t] - (outer.x0, outer.y0))
    out = np.empty((len(t), pm.shape[2]), np.float32)
    soft = np.arange(len(t))
    if not antialias:  # samples whose four neighbours are opaque object: the object's own colour, nothing under
        solid = matte >= 1.0
        y0, x0, y1, x1 = c[:4]
        opaque = solid[y0, x0] & solid[y0, x1] & solid[y1, x0] & solid[y1, x1]
        out[opaque] = gather(pm, c, np.flatnonzero(opaque))
        soft = np.flatnonzero(~opaque)
    if soft.size:
        out[soft] = _composite(pm, fill, matte, c, soft, stays[t[soft]], orow[t[soft]], ocol[t[soft]],
                               None if not antialias else (figure, size, box, rows[t], cols[t]))
    flat[rows[t], cols[t]] = _to_native(out, ai, full, patch.dtype)


def _composite(pm, fill, matte, c, k, stays, orow, ocol, exact) -> np.ndarray:
    """The moved object's colour and matte sampled at the points ``k`` of ``c``, composited (premultiplied) over
    what lies under them: the source where it stays, the background fill elsewhere. With ``exact`` (figure,
    size, box, rows, cols), the exact outline's coverage limits the opacity along the new outline."""
    under = np.where(stays[:, None], pm[orow, ocol], fill[orow, ocol])
    alpha = gather(matte[..., None], c, k)[:, 0]
    layer = gather(pm, c, k) - (1.0 - alpha)[:, None] * gather(fill, c, k)  # the object's own share: alpha F
    if exact is not None:
        figure, size, box, rows, cols = exact
        cov = coverage(figure, (size[1], size[0]), None, box)[rows[k], cols[k]].astype(np.float32)
        lower = np.minimum(alpha, cov)
        layer *= np.divide(lower, alpha, out=np.zeros_like(alpha), where=alpha > 1e-6)[:, None]
        alpha = lower
    return layer + (1.0 - alpha)[:, None] * under


def _to_native(values: np.ndarray, ai: int | None, full: float, dtype) -> np.ndarray:
    """Premultiplied (M, C) float values as native (M, C) integers, rounded and clamped."""
    v = unpremultiply(values[:, None, :], ai, full)[:, 0, :]
    return np.clip(v + 0.5, 0.0, full).astype(dtype)


def render_native(document, *, antialias: bool = False, background: str = "auto") -> NativePixels:
    """The document's current picture in the source's own mode (see :mod:`medialedit.core.raster.pixels`)."""
    native = base_pixels(document, antialias)
    out = np.array(native.array, copy=True)
    patch = render_patch(document, antialias=antialias, background=background, out=out)
    return NativePixels(out, native.mode if patch is None else patch.mode)


def _base_rgba(document, antialias: bool) -> np.ndarray:
    if document.source is not None:
        return document.source.rgba
    native = base_pixels(document, antialias)
    return to_rgba(native.array, native.mode)


def render_figure(
    document, figure: BaseGeometry, motions: list[Motion], *, antialias: bool = False, background: str = "auto"
) -> np.ndarray:
    """The picture of ``figure``, reached from the document's initial figure through ``motions``: (H, W, 4)."""
    patch = render_patch(document, figure, motions, antialias=antialias, background=background)
    out = np.array(_base_rgba(document, antialias), copy=True)
    if patch is not None:
        out[patch.box.slices] = patch.rgba()
    return out


def render(document, *, antialias: bool = False, background: str = "auto") -> np.ndarray:
    """The document's current picture as (H, W, 4) uint8 RGBA, what the editor shows (exports keep the source's
    mode: :func:`render_native`). ``background``: 'auto', 'border' or 'inpaint' (see
    :mod:`medialedit.core.output.fill`)."""
    return render_figure(
        document, document.figure, document_motions(document), antialias=antialias, background=background
    )


def changed_box(document) -> tuple[int, int, int, int] | None:
    """(x0, y0, x1, y1), ends exclusive, of the window where the current picture differs from the source (None:
    nowhere). After a bend, the display needs uploading again only within the union of this box before and
    after."""
    patch = render_patch(document)
    return None if patch is None else patch.box.as_tuple()


def render_preview(
    document, cut: Cut, angle_deg: float, *, antialias: bool = False, background: str = "auto"
) -> np.ndarray:
    """The picture during a drag: the document with ``cut`` (from ``begin_preview``) turned by ``angle_deg``."""
    motions = document_motions(document) + [Motion.from_cut(cut, angle_deg)]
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
