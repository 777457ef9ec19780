"""Rendering the edited figure as an image of the source's size.

Binary sources (two colours) are drawn in their own polarity: every pixel whose centre lies in the figure
gets the figure's colour. Centres exactly on the outline are ambiguous (the minimal-perimeter polygon runs
through figure and background centres alike): where no rotation moved them they keep the source's value, so
an unedited document renders as its source except where the boundary stage filled or dropped pixels.
Colour sources move their pixels with the shape: each output pixel is mapped back through the applied
rotations in reverse order and sampled *once* from the original source (bilinear), so no blur builds up
with the number of edits:

- in the joint disk of rotation k the pixel turns back by a fraction of the angle that goes from 0 on the
  disk's arc bordering the rest to 1 on the arc bordering the turned part (linearly in the angle around the
  centre across the gaps), so the texture bends through the joint instead of tearing;
- in the turned part: the inverse rotation; in the rest: unchanged.

Where the object no longer covers, the background shows: the source outside the object, and over the
object's old place the background colour estimated from the image border (or biharmonic inpainting).

Coordinates: x = column, y = row, pixel centres at integers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from scipy import ndimage
from shapely.geometry.base import BaseGeometry

from medialedit.core.deform import Cut
from medialedit.core.errors import MedialEditError
from medialedit.core.shape.geometry import rotate_geometry, rotate_points, wrap_angle

#: Sub-samples per pixel side for antialiased edges.
SUPERSAMPLE = 4
#: How far (px) the object's old place is widened before it is filled with the background (its soft edge).
FILL_GROW = 2

BLACK = np.array([0, 0, 0, 255], dtype=np.uint8)
WHITE = np.array([255, 255, 255, 255], dtype=np.uint8)
TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class Motion:
    """One rotation as rendering needs it, in the coordinates after it: centre, radius, angle (degrees,
    (-180, 180]), the turned part, the rest, and the disk arcs (start, width) in radians of atan2 in (x, y)
    numbers that border the rest and the turned part."""

    centre: tuple[float, float]
    radius: float
    angle: float
    moved: BaseGeometry
    rest: BaseGeometry
    rest_arc: tuple[float, float]
    moving_arc: tuple[float, float]

    @classmethod
    def from_cut(cls, cut: Cut, angle_deg: float) -> Motion:
        a = wrap_angle(angle_deg)
        o = np.asarray(cut.centre, dtype=float)
        c1, c2 = np.asarray(cut.tangents, dtype=float)
        b = o + np.asarray(cut.direction, dtype=float)
        moved = rotate_geometry(cut.moving, cut.centre, a) if a else cut.moving
        rc1, rc2, rb = rotate_points(np.array([c1, c2, b]), cut.centre, a)
        # the rest's arc is the one between the tangent points away from the moving direction
        rest_arc = _complement(_arc(o, c1, c2, b))
        moving_arc = _arc(o, rc1, rc2, rb)
        shapely.prepare(moved)
        shapely.prepare(cut.rest)
        return cls(cut.centre, float(cut.radius), a, moved, cut.rest, rest_arc, moving_arc)


def _angle(o: np.ndarray, p: np.ndarray) -> float:
    return math.atan2(p[1] - o[1], p[0] - o[0]) % TWO_PI


def _arc(o: np.ndarray, p: np.ndarray, q: np.ndarray, through: np.ndarray) -> tuple[float, float]:
    """The arc (start, width), counter-clockwise in atan2 terms, between the directions to p and q that
    holds the direction to ``through``."""
    a, b, m = _angle(o, p), _angle(o, q), _angle(o, through)
    w = (b - a) % TWO_PI
    if (m - a) % TWO_PI <= w:
        return a, w
    return b, TWO_PI - w


def _complement(arc: tuple[float, float]) -> tuple[float, float]:
    return (arc[0] + arc[1]) % TWO_PI, TWO_PI - arc[1]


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


def map_back(points: np.ndarray, motions: list[Motion]) -> tuple[np.ndarray, np.ndarray]:
    """Map points (M, 2) of the edited figure back to the source: (source points (M, 2), untouched (M,) bool).

    ``untouched`` is True where every rotation left the point where it was (it lay in each rest, outside the
    disks).
    """
    pts = np.array(points, dtype=float, copy=True)
    untouched = np.ones(len(pts), dtype=bool)
    for m in reversed(motions):
        if m.angle == 0.0:
            continue
        ox, oy = m.centre
        rx, ry = pts[:, 0] - ox, pts[:, 1] - oy
        in_disk = rx * rx + ry * ry <= m.radius * m.radius
        cand = np.flatnonzero(~in_disk & _in_bounds(pts, m.moved.bounds))
        in_moved = np.zeros(len(pts), dtype=bool)
        if cand.size:
            in_moved[cand] = shapely.intersects_xy(m.moved, pts[cand, 0], pts[cand, 1])
        if m.angle and (in_disk.any() or in_moved.any()):
            phi = math.radians(m.angle)
            # inverse of a screen-CCW turn by phi is a turn by +phi in atan2 terms
            t = np.where(in_moved, phi, 0.0)
            d = np.flatnonzero(in_disk)
            if d.size:
                theta = np.arctan2(ry[d], rx[d])
                t[d] = phi * disk_fraction(theta, m.rest_arc, m.moving_arc)
            moving = in_disk | in_moved
            c, s = np.cos(t[moving]), np.sin(t[moving])
            x, y = rx[moving], ry[moving]
            pts[moving, 0] = ox + c * x - s * y
            pts[moving, 1] = oy + s * x + c * y
        untouched &= ~(in_disk | in_moved)
    return pts, untouched


def _in_bounds(pts: np.ndarray, bounds: tuple[float, float, float, float]) -> np.ndarray:
    minx, miny, maxx, maxy = bounds
    return (pts[:, 0] >= minx) & (pts[:, 0] <= maxx) & (pts[:, 1] >= miny) & (pts[:, 1] <= maxy)


def figure_raster(figure: BaseGeometry, shape: tuple[int, int]) -> np.ndarray:
    """(H, W) bool: pixel centres (x = column, y = row) in the closed figure.

    A scanline fill (Pillow) classifies the pixels; those within 2 px of the outline, where a fill rule may
    differ from the exact predicate, are tested exactly with shapely.
    """
    from PIL import Image, ImageDraw

    h, w = shape
    out = np.zeros((h, w), dtype=bool)
    if figure.is_empty:
        return out
    minx, miny, maxx, maxy = figure.bounds
    x0, y0 = max(0, math.ceil(minx)), max(0, math.ceil(miny))
    x1, y1 = min(w - 1, math.floor(maxx)), min(h - 1, math.floor(maxy))
    if x1 < x0 or y1 < y0:
        return out
    bw, bh = x1 - x0 + 1, y1 - y0 + 1
    fill = Image.new("1", (bw, bh), 0)
    edge = Image.new("1", (bw, bh), 0)
    df, de = ImageDraw.Draw(fill), ImageDraw.Draw(edge)
    # parts surrounding others through their holes are larger: draw them first, islands after
    parts = [q for p in shapely.get_parts(figure) for q in shapely.get_parts(p) if q.geom_type == "Polygon"]
    for part in sorted(parts, key=lambda p: -p.area):
        rings = [part.exterior, *part.interiors]
        for k, ring in enumerate(rings):
            xy = np.asarray(ring.coords) - (x0, y0)
            pts = [tuple(p) for p in xy.tolist()]
            df.polygon(pts, fill=1 if k == 0 else 0)
            de.line(pts, fill=1, width=5)
    inside = np.asarray(fill, dtype=bool).copy()
    band = np.asarray(edge, dtype=bool)
    rows, cols = np.nonzero(band)
    if rows.size:
        shapely.prepare(figure)
        inside[rows, cols] = shapely.intersects_xy(figure, cols + float(x0), rows + float(y0))
    out[y0 : y1 + 1, x0 : x1 + 1] = inside
    return out


def coverage(figure: BaseGeometry, shape: tuple[int, int], inside: np.ndarray | None = None) -> np.ndarray:
    """(H, W) float in [0, 1]: the share of each pixel's square covered by the figure (4 x 4 sub-samples),
    computed only near the outline; ``inside`` is :func:`figure_raster` if already known."""
    if inside is None:
        inside = figure_raster(figure, shape)
    cov = inside.astype(float)
    band = ndimage.binary_dilation(inside, iterations=1) & ~ndimage.binary_erosion(inside, iterations=1)
    # pixels just outside the canvas' figure test but touched by the outline
    band |= ndimage.binary_dilation(band)
    rows, cols = np.nonzero(band)
    if rows.size:
        n = SUPERSAMPLE
        off = (np.arange(n) + 0.5) / n - 0.5
        ox, oy = np.meshgrid(off, off)
        sx = cols[:, None] + ox.ravel()[None, :]
        sy = rows[:, None] + oy.ravel()[None, :]
        hit = shapely.contains_xy(figure, sx.ravel(), sy.ravel()).reshape(sx.shape)
        cov[rows, cols] = hit.mean(axis=1)
    return cov


# ---------------------------------------------------------------------------------------------- rendering


def _source_kind(document) -> tuple[str, np.ndarray, np.ndarray]:
    """('binary', figure colour, background colour) or ('colour', ., .), cached on the document."""
    cache = document.render_cache
    if "kind" in cache:
        return cache["kind"]
    src = document.source
    if src is None or document.mask is None:
        kind = ("binary", BLACK, WHITE)
    else:
        rgba = np.asarray(src.rgba)
        flat = rgba.reshape(-1, 4).view(np.uint32).ravel()
        first = flat[0]
        others = flat[flat != first]
        two = others.size == 0 or np.all(others == others[0])
        mask = document.mask
        if two and mask.any() and (~mask).any():
            kind = ("binary", _mode_colour(rgba[mask]), _mode_colour(rgba[~mask]))
        else:
            kind = ("colour", BLACK, _border_colour(rgba))
    cache["kind"] = kind
    return kind


def _mode_colour(pixels: np.ndarray) -> np.ndarray:
    """The most frequent RGBA colour of pixels (..., 4) uint8."""
    flat = np.ascontiguousarray(pixels.reshape(-1, 4)).view(np.uint32).ravel()
    values, counts = np.unique(flat, return_counts=True)
    return values[int(np.argmax(counts)) : int(np.argmax(counts)) + 1].view(np.uint8).copy()


def _border_colour(rgba: np.ndarray) -> np.ndarray:
    """The background colour estimated from the image border: the per-channel median of its pixels."""
    border = np.concatenate([rgba[0], rgba[-1], rgba[:, 0], rgba[:, -1]])
    return np.median(border, axis=0).round().astype(np.uint8)


def _background(document, background: str) -> np.ndarray:
    """The source with the object's old place filled (border colour or inpainting), cached."""
    key = f"background:{background}"
    cache = document.render_cache
    if key in cache:
        return cache[key]
    rgba = np.asarray(document.source.rgba)
    hole = ndimage.binary_dilation(document.mask, iterations=FILL_GROW)
    out = rgba.copy()
    if background == "inpaint":
        from skimage.restoration import inpaint_biharmonic

        filled = inpaint_biharmonic(rgba.astype(float) / 255.0, hole, channel_axis=-1)
        out[hole] = np.clip(filled[hole] * 255.0 + 0.5, 0, 255).astype(np.uint8)
    elif background == "border":
        out[hole] = _border_colour(rgba)
    else:
        raise MedialEditError(f"unknown background fill {background!r}: use 'border' or 'inpaint'")
    cache[key] = out
    return out


def bilinear(rgba: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Sample (H, W, 4) uint8 straight-alpha at points (M, 2) (x, y), bilinear on premultiplied colour,
    clamped at the image border; returns (M, 4) uint8. Only the four neighbours of each point are read."""
    h, w = rgba.shape[:2]
    x = np.clip(pts[:, 0], 0.0, w - 1.0)
    y = np.clip(pts[:, 1], 0.0, h - 1.0)
    x0 = np.minimum(np.floor(x).astype(np.intp), max(w - 2, 0))
    y0 = np.minimum(np.floor(y).astype(np.intp), max(h - 2, 0))
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    acc = np.zeros((len(pts), 4))
    for yy, xx, wgt in ((y0, x0, (1 - fx) * (1 - fy)), (y0, x1, fx * (1 - fy)), (y1, x0, (1 - fx) * fy),
                        (y1, x1, fx * fy)):
        px = rgba[yy, xx].astype(np.float64)
        a = px[:, 3:4]
        acc[:, :3] += px[:, :3] * (a * wgt)
        acc[:, 3:4] += a * wgt
    a = acc[:, 3:4]
    rgb = np.divide(acc[:, :3], a, out=np.zeros_like(acc[:, :3]), where=a > 1e-9)
    out = np.concatenate([rgb, a], axis=1)
    return np.clip(out + 0.5, 0, 255).astype(np.uint8)


def render_figure(
    document,
    figure: BaseGeometry,
    motions: list[Motion],
    *,
    antialias: bool = False,
    background: str = "border",
) -> np.ndarray:
    """Render ``figure``, reached from the document's initial figure through ``motions``; (H, W, 4) uint8."""
    if background not in ("border", "inpaint"):
        raise MedialEditError(f"unknown background fill {background!r}: use 'border' or 'inpaint'")
    w, h = document.size
    kind, fg, bg = _source_kind(document)
    inside = figure_raster(figure, (h, w))
    cov = coverage(figure, (h, w), inside) if antialias else None
    if kind == "binary":
        value = inside.astype(float)
        if document.mask is not None and document.mask.shape == (h, w):
            # centres exactly on the outline (the minimal-perimeter polygon runs through figure and
            # background centres alike) keep the source's value where no rotation moved them
            rows, cols = np.nonzero(inside)
            edge = ~shapely.contains_xy(figure, cols.astype(float), rows.astype(float))
            rows, cols = rows[edge], cols[edge]
            _, untouched = map_back(np.column_stack([cols, rows]).astype(float), motions)
            value[rows[untouched], cols[untouched]] = document.mask[rows[untouched], cols[untouched]]
        if cov is not None:
            value = cov
        return _blend(np.broadcast_to(bg, (h, w, 4)), fg, value)
    out = _background(document, background).copy()
    shown = inside if cov is None else cov > 0
    rows, cols = np.nonzero(shown)
    pts = np.column_stack([cols, rows]).astype(float)
    src, untouched = map_back(pts, motions)
    rgba = np.asarray(document.source.rgba)
    colours = np.empty((len(pts), 4), dtype=np.uint8)
    colours[untouched] = rgba[rows[untouched], cols[untouched]]  # exact: no interpolation where nothing moved
    colours[~untouched] = bilinear(rgba, src[~untouched])
    if cov is None:
        out[rows, cols] = colours
        return out
    a = cov[rows, cols][:, None]
    out[rows, cols] = np.clip(out[rows, cols] * (1 - a) + colours * a + 0.5, 0, 255).astype(np.uint8)
    return out


def _blend(bg: np.ndarray, fg: np.ndarray, value: np.ndarray) -> np.ndarray:
    v = value[..., None]
    out = bg.astype(float) * (1.0 - v) + fg.astype(float)[None, None, :] * v
    return np.clip(out + 0.5, 0, 255).astype(np.uint8)


def document_motions(document) -> list[Motion]:
    """The motions of the document's applied steps (cached per step)."""
    cache = document.render_cache.setdefault("motions", {})
    motions = []
    for step in document.steps:
        m = cache.get(id(step))
        if m is None or m[0] is not step:
            m = (step, Motion.from_cut(step.cut, step.angle))
            cache[id(step)] = m
        motions.append(m[1])
    # keep only the applied steps: an entry holds its step (cut, figure, skeleton) alive, and undone steps that a
    # new rotation replaced would otherwise pile up for the document's whole life (found by the editor soak)
    document.render_cache["motions"] = {id(s): cache[id(s)] for s in document.steps}
    return motions


def render(document, *, antialias: bool = False, background: str = "border") -> np.ndarray:
    """The document's current figure as an image of its size, (H, W, 4) uint8 RGBA.

    ``background`` ('border' or 'inpaint') fills the object's old place for colour sources.
    """
    return render_figure(
        document, document.figure, document_motions(document), antialias=antialias, background=background
    )


def render_preview(
    document, cut: Cut, angle_deg: float, *, antialias: bool = False, background: str = "border"
) -> np.ndarray:
    """The picture during a drag: the document with ``cut`` (from ``begin_preview``) turned by ``angle_deg``."""
    motions = document_motions(document) + [Motion.from_cut(cut, angle_deg)]
    return render_figure(document, cut.figure_at(angle_deg), motions, antialias=antialias, background=background)


__all__ = [
    "Motion",
    "map_back",
    "render",
    "render_figure",
    "render_preview",
]
