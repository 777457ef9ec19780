"""Draw the pictures of the README's "How it works" section into docs/figures/ (run: ``python docs/make_figures.py``).

Three PNGs, one per step of the method (/work/shared/reference/method.md), all computed by the project's own core:

- ``step1-boundary.png``: a small synthetic raster as lattice points, the triangulated lattice (diagonal rule), the
  boundary corridor and the minimal-perimeter polygon of :func:`medialedit.core.raster.boundary.trace_boundary`;
- ``step2-skeleton.png``: the horse with its full skeleton, the pruned one coloured by radius, its vertices and a
  few inscribed circles;
- ``step3-rotation.png``: one rotation of the hand's thumb: the cut (joint O, circle S(O), tangent points C1 and
  C2, the moving part M_s) and the new figure with its rebuilt skeleton.

Drawing is plain Pillow (no matplotlib): shapes go onto a canvas ``SS`` times larger than the result, which is
then downsampled for smooth lines; the labels are written afterwards at the final size with Pillow's built-in
font. Image coordinates follow the project: x = column, y = row, pixel centres at integers; a view maps them to
picture pixels by ``(x - x0) * scale + ox``. The output is the same byte for byte on every run.
"""

from __future__ import annotations

import io
import sys
from pathlib import Path

import numpy as np
import shapely
from PIL import Image, ImageDraw, ImageFont

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:  # run as a script from a checkout, without installing
    sys.path.insert(0, str(ROOT))

from medialedit.core.deform import cut_fragment, resolve_joint  # noqa: E402
from medialedit.core.files import write_atomic  # noqa: E402
from medialedit.core.medial import (  # noqa: E402
    Skeleton,
    build_skeleton,
    prune,  # noqa: E402
)
from medialedit.core.raster import (  # noqa: E402
    figure_mask,
    read_image,
    trace_boundary,  # noqa: E402
)
from medialedit.core.shape import rotate_geometry, rotate_points  # noqa: E402

OUT = ROOT / "docs" / "figures"
SS = 4  # supersampling factor

WHITE = (255, 255, 255)
BLACK = (20, 20, 20)
INK = (60, 60, 60)
GRID = (200, 200, 200)
FIGURE_FILL = (222, 222, 222)
OUTLINE = (90, 90, 90)
CORRIDOR = (255, 222, 160)
MPP = (214, 39, 40)
CIRCLE = (31, 119, 180)
MOVING = (247, 159, 74)
MOVING_EDGE = (196, 96, 10)
FULL_SKELETON = (150, 150, 150)
SKELETON = (95, 45, 150)
DISK_FILL = (200, 222, 242)

# radius colour ramp: dark blue, teal, orange, red (dark enough to read on the light grey figure)
RAMP = np.array([(40, 55, 160), (20, 140, 150), (235, 140, 20), (200, 30, 30)], dtype=float)

HAND_THUMB = (115, 332, 77, 293, -25.0)  # examples/README.md: close the thumb at its base


def font(size: int = 13) -> ImageFont.ImageFont:
    """Pillow's built-in font (no font file is read); it needs Pillow built with FreeType (anchors, halos)."""
    f = ImageFont.load_default(size=size)
    if not isinstance(f, ImageFont.FreeTypeFont):
        raise SystemExit("make_figures.py: this Pillow has no FreeType; its built-in font cannot be sized")
    return f


def ramp(t: float) -> tuple[int, int, int]:
    """Colour of ``t`` in [0, 1] on the radius ramp."""
    t = min(max(float(t), 0.0), 1.0) * (len(RAMP) - 1)
    i = min(int(t), len(RAMP) - 2)
    c = RAMP[i] + (RAMP[i + 1] - RAMP[i]) * (t - i)
    return tuple(int(round(v)) for v in c)


class Canvas:
    """A supersampled RGB picture with a view from image coordinates, and labels written at the final size.

    Sizes (``width``, radii, offsets) are in final picture pixels; :meth:`set_view` chooses how image coordinates
    (x = column, y = row) map to them.
    """

    def __init__(self, width: int, height: int) -> None:
        self.size = (width, height)
        self.img = Image.new("RGB", (width * SS, height * SS), WHITE)
        self.draw = ImageDraw.Draw(self.img)
        self.labels: list[tuple[tuple[float, float], str, tuple[int, int, int], str, int, bool]] = []
        self.set_view(0.0, 0.0, 1.0, 0.0, 0.0)

    def set_view(self, x0: float, y0: float, scale: float, ox: float, oy: float) -> None:
        """Image point (x0, y0) goes to picture point (ox, oy); ``scale`` picture pixels per image pixel."""
        self.view = (x0, y0, scale, ox, oy)

    def px(self, xy) -> np.ndarray:
        """Image coordinates (..., 2) -> final picture pixels (..., 2)."""
        x0, y0, s, ox, oy = self.view
        p = np.asarray(xy, dtype=float)
        return np.stack([(p[..., 0] - x0) * s + ox, (p[..., 1] - y0) * s + oy], axis=-1)

    def _ss(self, xy, *, image: bool = True) -> list[tuple[float, float]]:
        p = self.px(xy) if image else np.asarray(xy, dtype=float)
        return [(float(a) * SS, float(b) * SS) for a, b in np.asarray(p).reshape(-1, 2)]

    def line(self, xy, colour, width: float = 1.0, *, closed: bool = False, image: bool = True) -> None:
        pts = self._ss(xy, image=image)
        if closed:
            pts.append(pts[0])
        self.draw.line(pts, fill=colour, width=max(1, round(width * SS)), joint="curve")

    def dashed(self, xy, colour, width: float = 1.0, dash: float = 6.0, *, closed: bool = False,
               image: bool = True) -> None:
        """A polyline drawn in dashes ``dash`` picture pixels long (and as long gaps)."""
        p = (self.px(xy) if image else np.asarray(xy, dtype=float)).reshape(-1, 2)
        if closed:
            p = np.vstack([p, p[:1]])
        seg = np.hypot(*np.diff(p, axis=0).T)
        s = np.concatenate([[0.0], np.cumsum(seg)])
        for a in np.arange(0.0, s[-1], 2 * dash):
            t = np.linspace(a, min(a + dash, s[-1]), 8)
            q = np.stack([np.interp(t, s, p[:, 0]), np.interp(t, s, p[:, 1])], axis=1)
            self.line(q, colour, width, image=False)

    def polygon(self, xy, fill, *, image: bool = True) -> None:
        self.draw.polygon(self._ss(xy, image=image), fill=fill)

    def circle(self, centre, radius: float, colour, width: float = 1.0, *, fill=None, image: bool = True) -> None:
        """A circle of ``radius`` image pixels (picture pixels when ``image`` is False)."""
        (cx, cy), = self._ss([centre], image=image)
        r = radius * (self.view[2] if image else 1.0) * SS
        self.draw.ellipse((cx - r, cy - r, cx + r, cy + r), outline=colour, fill=fill,
                          width=max(1, round(width * SS)) if colour is not None else 0)

    def dot(self, centre, radius: float, fill, outline=None, width: float = 1.0, *, image: bool = True) -> None:
        """A dot of ``radius`` picture pixels."""
        (cx, cy), = self._ss([centre], image=image)
        r = radius * SS
        self.draw.ellipse((cx - r, cy - r, cx + r, cy + r), fill=fill, outline=outline,
                          width=max(1, round(width * SS)) if outline is not None else 0)

    def figure(self, geom, fill, outline=None, width: float = 1.0) -> None:
        """A shapely figure: polygons filled (holes left white), rings outlined."""
        for poly in shapely.get_parts(geom):
            if poly.geom_type != "Polygon" or poly.is_empty:
                continue
            self.polygon(np.asarray(poly.exterior.coords), fill)
            for hole in poly.interiors:
                self.polygon(np.asarray(hole.coords), WHITE)
            if outline is not None:
                for ring in [poly.exterior, *poly.interiors]:
                    self.line(np.asarray(ring.coords), outline, width)

    def label(self, xy, text: str, colour=INK, *, anchor: str = "la", size: int = 13, image: bool = True,
              box: bool = False) -> None:
        """Text at an image point (or a picture point when ``image`` is False), written after downsampling.

        ``box`` puts it on a white box with a thin frame in its colour (for labels over busy drawings).
        """
        p = self.px(xy) if image else np.asarray(xy, dtype=float)
        self.labels.append(((float(p[0]), float(p[1])), text, colour, anchor, size, box))

    def finish(self) -> Image.Image:
        """Downsample the shapes and write the labels (with a white halo so that they read on anything)."""
        out = self.img.resize(self.size, Image.Resampling.LANCZOS)
        d = ImageDraw.Draw(out)
        for xy, text, colour, anchor, size, box in self.labels:
            if box:
                x0, y0, x1, y1 = d.textbbox(xy, text, font=font(size), anchor=anchor)
                d.rectangle((x0 - 3, y0 - 2, x1 + 3, y1 + 2), fill=WHITE, outline=colour, width=1)
                d.text(xy, text, fill=colour, font=font(size), anchor=anchor)
            else:
                d.text(xy, text, fill=colour, font=font(size), anchor=anchor, stroke_width=2, stroke_fill=WHITE)
        return out


def save(img: Image.Image, name: str) -> Path:
    """Write ``img`` as docs/figures/<name> (atomically; PNG bytes do not depend on time or place)."""
    buf = io.BytesIO()
    img.save(buf, format="PNG", optimize=True)
    data = buf.getvalue()
    return write_atomic(OUT / name, lambda f: f.write(data))


def legend(c: Canvas, x: float, y: float, items: list[tuple[str, object]], *, right: float | None = None,
           row: float = 22.0) -> float:
    """Legend entries from picture point (x, y), each a small drawing (``draw_key(canvas, x, y)``) and its text.

    Entries wrap to a new row before passing ``right`` (picture x); returns the y of the last row.
    """
    x_start = x
    right = c.size[0] - 8 if right is None else right
    f = font()
    for text, draw_key in items:
        width = 26 + f.getlength(text) + 22
        if x > x_start and x + width - 22 > right:
            x, y = x_start, y + row
        draw_key(c, x, y)
        c.label((x + 26, y), text, anchor="lm", image=False)
        x += width
    return y


# --------------------------------------------------------------------------- step 1: the boundary

# 14 x 10 pixels, '#' = figure; the lower-left lobe touches the body only at a corner (a checkerboard square
# whose black pair is the "/" diagonal), and the notch in row 6 gives concave corners
STEP1_ART = """
..............
...####.......
..#######.....
.#########....
.##########...
..#########...
...###..####..
.##.....###...
.##......##...
..............
"""


def lattice_triangles(mask: np.ndarray) -> list[tuple[tuple[int, int], ...]]:
    """The triangles of the lattice of ``mask`` as triples of (x, y) points (method.md step 1, diagonal rule).

    Every unit square takes the "\\" diagonal except a checkerboard square whose black points are the "/" pair.
    """
    h, w = mask.shape
    tris = []
    for r in range(h - 1):
        for c in range(w - 1):
            a, b, p, d = (c, r), (c + 1, r), (c, r + 1), (c + 1, r + 1)  # top-left, top-right, bottom-left, -right
            slash = mask[r, c + 1] and mask[r + 1, c] and not mask[r, c] and not mask[r + 1, c + 1]
            tris += [(a, b, p), (b, d, p)] if slash else [(a, b, d), (a, d, p)]
    return tris


def step1() -> Image.Image:
    mask = np.array([[ch == "#" for ch in row] for row in STEP1_ART.split()], dtype=bool)
    h, w = mask.shape
    boundary = trace_boundary(mask)
    cell, margin, top = 54.0, 34.0, 62.0
    c = Canvas(int(2 * margin + (w - 1) * cell), int(top + margin + (h - 1) * cell + 50))
    c.set_view(0.0, 0.0, cell, margin, top)

    tris = lattice_triangles(mask)
    for t in tris:  # the corridor: triangles with points of both colours
        colours = {bool(mask[y, x]) for x, y in t}
        if len(colours) == 2:
            c.polygon(t, CORRIDOR)
    for t in tris:  # the triangulated lattice, lightly
        c.line(t, GRID, 1.0, closed=True)
    for t in tris:  # the diagonals that the rule turns to "/" (black pair of a checkerboard square)
        (ax, ay), (bx, by), (px_, py) = t
        if (bx, by) == (ax + 1, ay) and (px_, py) == (ax, ay + 1) and mask[ay, ax + 1] and mask[ay + 1, ax]:
            c.line([(bx, by), (px_, py)], INK, 2.0)

    for poly in shapely.get_parts(boundary.figure):
        ring = np.asarray(poly.exterior.coords)
        c.line(ring, MPP, 3.0)
    for y in range(h):
        for x in range(w):
            if mask[y, x]:
                c.dot((x, y), 6.0, BLACK)
            else:
                c.dot((x, y), 5.0, WHITE, outline=(110, 110, 110), width=1.3)
    for poly in shapely.get_parts(boundary.figure):
        for x, y in np.asarray(poly.exterior.coords)[:-1]:
            c.dot((x, y), 3.0, MPP)

    c.label((margin - 6, 8), "Step 1. Pixel centres are lattice points, split into triangles. The triangles with "
            "both colours", anchor="la", image=False)
    c.label((margin - 6, 26), "form the boundary corridor; the shortest closed path in it is the figure's polygon "
            "(vertices on pixel centres).", anchor="la", image=False)
    y_leg = top + (h - 1) * cell + margin + 2
    legend(c, margin, y_leg, [
        ("figure pixel", lambda cv, x, y: cv.dot((x + 10, y), 6.0, BLACK, image=False)),
        ("background pixel",
         lambda cv, x, y: cv.dot((x + 10, y), 5.0, WHITE, outline=(110, 110, 110), width=1.3, image=False)),
        ("boundary corridor",
         lambda cv, x, y: cv.polygon([(x, y + 8), (x + 20, y + 8), (x + 10, y - 8)], CORRIDOR, image=False)),
        ("diagonal rule (\"/\")", lambda cv, x, y: cv.line([(x + 2, y + 8), (x + 18, y - 8)], INK, 2.0,
                                                          image=False)),
        ("minimal-perimeter polygon", lambda cv, x, y: cv.line([(x, y), (x + 20, y)], MPP, 3.0, image=False)),
        ("its vertices: figure pixels at convex turns, background pixels at concave ones",
         lambda cv, x, y: (cv.dot((x + 4, y), 6.0, BLACK, image=False), cv.dot((x + 4, y), 3.0, MPP, image=False),
                           cv.dot((x + 18, y), 5.0, WHITE, outline=(110, 110, 110), width=1.3, image=False),
                           cv.dot((x + 18, y), 3.0, MPP, image=False))),
    ])
    return c.finish()


# --------------------------------------------------------------------------- step 2: the skeleton


def draw_skeleton_edges(c: Canvas, sk: Skeleton, edges: np.ndarray, colour, width: float) -> None:
    """The given edges' polylines in one colour."""
    for e in np.flatnonzero(edges):
        c.line(sk.edge_points(int(e))[:, :2], colour, width)


def draw_radius_edges(c: Canvas, sk: Skeleton, edges: np.ndarray, rmax: float, width: float) -> None:
    """The given edges coloured along their length by the radius of the inscribed circle (0 .. rmax)."""
    for e in np.flatnonzero(edges):
        p = sk.edge_points(int(e))
        for a, b in zip(p[:-1], p[1:], strict=True):
            col = ramp(0.5 * (a[2] + b[2]) / rmax)
            c.line([a[:2], b[:2]], col, width)
            c.dot(b[:2], width / 2, col)  # round joins between differently coloured pieces
        c.dot(p[0, :2], width / 2, ramp(p[0, 2] / rmax))


def graph_vertices(sk: Skeleton, edges: np.ndarray) -> np.ndarray:
    """Vertices of the subgraph of ``edges`` that are ends or branch points in it (degree != 2)."""
    deg = np.bincount(sk.edge_nodes[edges].ravel(), minlength=len(sk.nodes))
    return np.flatnonzero((deg > 0) & (deg != 2))


def pick_circles(sk: Skeleton, nodes: np.ndarray, count: int) -> list[int]:
    """The biggest circles among ``nodes`` that do not hold each other's centres (a readable few)."""
    chosen: list[int] = []
    for n in nodes[np.argsort(-sk.node_radius[nodes], kind="stable")]:
        p, r = sk.nodes[n], sk.node_radius[n]
        if all(np.hypot(*(p - sk.nodes[m])) > max(r, sk.node_radius[m]) for m in chosen):
            chosen.append(int(n))
        if len(chosen) == count:
            break
    return chosen


def free_anchor(at: np.ndarray, width: float, dots: np.ndarray) -> str:
    """The first of centred, left of, right of ``at`` (picture px) where a label box above it covers no dot."""
    for anchor, x0 in (("mb", at[0] - width / 2), ("rb", at[0] - width), ("lb", at[0])):
        inside = (dots[:, 0] > x0 - 8) & (dots[:, 0] < x0 + width + 8) & (dots[:, 1] > at[1] - 22) & (
            dots[:, 1] < at[1] + 4)
        if not inside.any():
            return anchor
    return "mb"


def colour_bar(c: Canvas, x: float, y: float, length: float, rmax: float) -> None:
    """A horizontal radius scale at picture point (x, y)."""
    for i in range(int(length)):
        c.line([(x + i, y - 6), (x + i, y + 6)], ramp(i / (length - 1)), 1.5, image=False)
    c.label((x - 6, y), "radius 0", anchor="rm", image=False)
    c.label((x + length + 6, y), f"{rmax:.0f} px", anchor="lm", image=False)


def step2() -> Image.Image:
    mask = figure_mask(read_image(str(ROOT / "examples" / "horse.png")))
    sk = build_skeleton(trace_boundary(mask).figure)
    kept = prune(sk, 1.5)
    x0, y0, x1, y1 = sk.figure.bounds
    scale, margin, top, bottom = 2.0, 16.0, 34.0, 64.0
    c = Canvas(int((x1 - x0) * scale + 2 * margin), int((y1 - y0) * scale + top + bottom))
    c.set_view(x0, y0, scale, margin, top)
    rmax = float(sk.node_radius.max())

    c.figure(sk.figure, FIGURE_FILL, OUTLINE, 1.2)
    verts = graph_vertices(sk, kept)
    branch = verts[np.bincount(sk.edge_nodes[kept].ravel(), minlength=len(sk.nodes))[verts] >= 3]
    circles = pick_circles(sk, branch, 4)
    for n in circles:
        c.circle(sk.nodes[n], sk.node_radius[n], CIRCLE, 1.6)
    draw_skeleton_edges(c, sk, ~kept, FULL_SKELETON, 1.0)
    draw_radius_edges(c, sk, kept, rmax, 3.2)
    for n in verts:
        c.dot(sk.nodes[n], 3.6, BLACK, outline=WHITE, width=1.2)
    for n in circles:
        c.dot(sk.nodes[n], 3.0, CIRCLE, outline=WHITE, width=1.0)
        text = f"r = {sk.node_radius[n]:.1f} px"
        at = c.px(sk.nodes[n] + (0, -sk.node_radius[n])) - (0, 3)
        c.label(at, text, CIRCLE, anchor=free_anchor(at, font(12).getlength(text), c.px(sk.nodes[verts])),
                size=12, image=False, box=True)

    c.label((margin, 10), "Step 2. The exact skeleton of the polygon (Voronoi diagram of its sides and vertices, "
            "inside the figure), pruned for display.", anchor="la", image=False)
    y_leg = c.size[1] - bottom + 22
    legend(c, margin, y_leg, [
        ("full skeleton", lambda cv, x, y: cv.line([(x, y), (x + 20, y)], FULL_SKELETON, 1.0, image=False)),
        ("pruned skeleton (eps 1.5 px)",
         lambda cv, x, y: cv.line([(x, y), (x + 20, y)], ramp(0.6), 3.2, image=False)),
        ("vertex", lambda cv, x, y: cv.dot((x + 10, y), 3.6, BLACK, outline=WHITE, width=1.2, image=False)),
        ("inscribed circle", lambda cv, x, y: cv.circle((x + 10, y), 8, CIRCLE, 1.6, image=False)),
    ])
    c.label((margin, y_leg + 24), "pruned skeleton coloured by the radius of the inscribed circle:", anchor="lm",
            image=False)
    colour_bar(c, margin + font().getlength("pruned skeleton coloured by the radius of the inscribed circle:") + 80,
               y_leg + 24, 180, rmax)
    return c.finish()


# --------------------------------------------------------------------------- step 3: a rotation


def angle_arc(c: Canvas, centre: np.ndarray, direction: np.ndarray, radius: float, angle: float) -> None:
    """An arrow along the circle of ``radius`` (image pixels) around ``centre``, from ``direction`` turned by angle."""
    start = centre + radius * direction
    arc = np.vstack([rotate_points(start[None], tuple(centre), a) for a in np.linspace(0.0, angle, 40)])
    c.line(arc, MOVING_EDGE, 1.8)
    tip, before = c.px(arc[-1]), c.px(arc[-4])
    t = (tip - before) / np.hypot(*(tip - before))
    n = np.array([-t[1], t[0]])
    c.polygon([tip + 4 * t, tip - 7 * t + 5 * n, tip - 7 * t - 5 * n], MOVING_EDGE, image=False)
    mid = arc[len(arc) // 2]
    out = (mid - centre) / np.hypot(*(mid - centre))
    c.label(c.px(mid) + 14 * out, f"{angle:+.0f}\N{DEGREE SIGN}", MOVING_EDGE, anchor="mm", image=False)


def step3() -> Image.Image:
    mask = figure_mask(read_image(str(ROOT / "examples" / "hand.png")))
    sk = build_skeleton(trace_boundary(mask).figure)
    x, y, tx, ty, angle = HAND_THUMB
    cut = cut_fragment(sk, resolve_joint(sk, x, y, tx, ty))
    new_figure = cut.result(angle)
    new_sk = build_skeleton(new_figure)
    new_kept = prune(new_sk, 1.5)
    o = np.asarray(cut.centre)
    moved = rotate_geometry(cut.moving, cut.centre, angle)

    bx0, by0, bx1, by1 = shapely.union(sk.figure, new_figure).bounds
    bx0, by0, bx1, by1 = bx0 - 6, by0 - 6, bx1 + 6, by1 + 6
    panel_w, gap, top, bottom = 420.0, 24.0, 52.0, 40.0
    scale = panel_w / (bx1 - bx0)
    c = Canvas(int(2 * panel_w + gap), int((by1 - by0) * scale + top + bottom))

    # left: the cut
    c.set_view(bx0, by0, scale, 0.0, top)
    c.figure(cut.rest, FIGURE_FILL)
    c.figure(cut.moving, MOVING)
    c.line(np.asarray(sk.figure.exterior.coords), OUTLINE, 1.2)
    draw_skeleton_edges(c, sk, prune(sk, 1.5), SKELETON, 1.4)
    c.circle(o, cut.radius, CIRCLE, 1.8)
    c1, c2 = np.asarray(cut.tangents)
    c.line([c1, o, c2], CIRCLE, 1.8)
    c.dot(o, 4.0, MPP, outline=WHITE, width=1.2)
    for p, name in ((c1, "C1"), (c2, "C2")):
        c.dot(p, 3.6, CIRCLE, outline=WHITE, width=1.0)
        d = (p - o) / np.hypot(*(p - o))
        c.label(c.px(p) + d * 12, name, CIRCLE, anchor="mm", image=False)
    c.label(c.px(o) + (10, 8), "O", MPP, anchor="la", image=False)
    centroid = np.asarray(cut.moving.representative_point().coords[0])
    c.label(centroid, "M_s", MOVING_EDGE, anchor="mm")
    palm = (262.0, 400.0)  # a spot in the palm, clear of the skeleton
    c.label(palm, "rest (stays)", INK, anchor="mm")
    c.label((8, 8), "Cut at the joint O: the circle S(O) touches the", anchor="la", image=False)
    c.label((8, 24), "outline at C1, C2; the radii cut off M_s (orange).", anchor="la", image=False)

    # right: the new figure
    ox = panel_w + gap
    c.line([(ox - gap / 2, top), (ox - gap / 2, c.size[1] - bottom)], GRID, 1.0, image=False)
    c.set_view(bx0, by0, scale, ox, top)
    c.figure(new_figure, FIGURE_FILL)
    c.figure(moved, (252, 214, 176))
    c.figure(cut.disk, DISK_FILL)
    c.dashed(np.asarray(cut.moving.exterior.coords), MOVING_EDGE, 1.0, 4.0)
    for poly in shapely.get_parts(new_figure):
        c.line(np.asarray(poly.exterior.coords), OUTLINE, 1.2)
    c.circle(o, cut.radius, CIRCLE, 1.8)
    draw_skeleton_edges(c, new_sk, ~new_kept, FULL_SKELETON, 1.0)
    draw_skeleton_edges(c, new_sk, new_kept, SKELETON, 2.4)
    c.dot(o, 4.0, MPP, outline=WHITE, width=1.2)
    angle_arc(c, o, np.asarray(cut.direction), 2.6 * cut.radius, angle)
    c.label((ox + 8, 8), f"Turned by {angle:+.0f} deg: rest + rotated M_s + disk S(O);", anchor="la", image=False)
    c.label((ox + 8, 24), "the skeleton is built again for the new figure.", anchor="la", image=False)

    legend(c, 8, c.size[1] - bottom / 2, [
        ("moving part M_s", lambda cv, x, y: cv.polygon([(x, y - 7), (x + 20, y - 7), (x + 20, y + 7), (x, y + 7)],
                                                        MOVING, image=False)),
        ("circle S(O), radii; disk laid back",
         lambda cv, x, y: cv.circle((x + 10, y), 8, CIRCLE, 1.6, fill=DISK_FILL, image=False)),
        ("M_s before", lambda cv, x, y: cv.dashed([(x, y), (x + 20, y)], MOVING_EDGE, 1.0, 4.0, image=False)),
        ("skeleton (pruned; full one in grey)",
         lambda cv, x, y: cv.line([(x, y), (x + 20, y)], SKELETON, 2.4, image=False)),
    ])
    return c.finish()


def main() -> int:
    OUT.mkdir(parents=True, exist_ok=True)
    for name, make in (("step1-boundary.png", step1), ("step2-skeleton.png", step2),
                       ("step3-rotation.png", step3)):
        path = save(make(), name)
        print(f"{path.relative_to(ROOT)}  {path.stat().st_size // 1024} KB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
