"""Generate the bundled example images into ``examples/`` (run: ``python examples/make_examples.py``).

Every image is made by this script, deterministically: the horse comes from ``skimage.data.horse()``, the other
figures are built as shapely geometry (tapered capsules, ellipses, rounded polygons) in pixel coordinates
(x = column, y = row, pixel centres at integers) and rasterized with PIL at 4x, then averaged down. Binary
examples are thresholded to exactly two values (0 = figure, 255 = background); the colour example keeps the
averaged edge as antialiasing over a uniform background colour.
"""

from __future__ import annotations

import argparse
import io
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import shapely
from PIL import Image, ImageDraw
from scipy import ndimage
from shapely.affinity import rotate, scale
from shapely.geometry import MultiPolygon, Point, Polygon
from shapely.ops import unary_union

HERE = Path(__file__).resolve().parent
SUPERSAMPLE = 4

sys.path.insert(0, str(HERE.parent))  # run from a checkout without installing
from medialedit.core.files import write_atomic  # noqa: E402  (every file goes through the atomic writer)


# ----------------------------------------------------------------------------------------------- geometry
def disk(x: float, y: float, r: float) -> Polygon:
    """A disk of radius ``r`` centred on (x, y), pixel coordinates."""
    return Point(x, y).buffer(r, quad_segs=32)


def ellipse(x: float, y: float, a: float, b: float, angle: float = 0.0) -> Polygon:
    """An ellipse centred on (x, y) with half-axes ``a`` (along x) and ``b``, turned by ``angle`` degrees
    (counter-clockwise in (x, y) numbers, i.e. clockwise on screen)."""
    e = scale(Point(0, 0).buffer(1.0, quad_segs=64), a, b, origin=(0, 0))
    e = rotate(e, angle, origin=(0, 0))
    return shapely.affinity.translate(e, x, y)


def limb(points: Sequence[tuple[float, float]], radii: Sequence[float]) -> Polygon:
    """A tapered tube along a polyline: the union of the convex hulls of consecutive circles.

    The ends are rounded (the end circles) and the bends look like joints (a circle sits at each vertex).
    """
    assert len(points) == len(radii) >= 2
    circles = [disk(x, y, r) for (x, y), r in zip(points, radii, strict=True)]
    parts = [unary_union([a, b]).convex_hull for a, b in zip(circles[:-1], circles[1:], strict=True)]
    return unary_union(parts)


def smooth_curve(
    points: Sequence[tuple[float, float]], radii: Sequence[float], steps: int = 8
) -> tuple[list[tuple[float, float]], list[float]]:
    """Catmull-Rom interpolation of a polyline and its radii, for smoothly curved limbs (tails, fingers)."""
    p = np.asarray(points, float)
    r = np.asarray(radii, float)
    p = np.vstack([2 * p[0] - p[1], p, 2 * p[-1] - p[-2]])
    r = np.concatenate([[r[0]], r, [r[-1]]])
    out_p, out_r = [], []
    for i in range(1, len(p) - 2):
        for t in np.linspace(0.0, 1.0, steps, endpoint=False):
            t2, t3 = t * t, t * t * t
            w = np.array([-t3 + 2 * t2 - t, 3 * t3 - 5 * t2 + 2, -3 * t3 + 4 * t2 + t, t3 - t2]) / 2.0
            out_p.append(w @ p[i - 1:i + 3])
            out_r.append(r[i] + (r[i + 1] - r[i]) * t)
    out_p.append(p[-2])
    out_r.append(r[-2])
    return [tuple(q) for q in out_p], out_r


def curved_limb(points: Sequence[tuple[float, float]], radii: Sequence[float]) -> Polygon:
    """A tapered tube along a smooth curve through ``points`` (see :func:`limb`)."""
    return limb(*smooth_curve(points, radii))


def soften(geom: Polygon | MultiPolygon, fillet: float = 4.0, round_off: float = 1.5) -> Polygon | MultiPolygon:
    """Fillet the concave corners (where limbs meet the body) and round the convex ones slightly."""
    g = geom.buffer(fillet, quad_segs=16).buffer(-fillet, quad_segs=16)
    if round_off > 0:
        g = g.buffer(-round_off, quad_segs=16).buffer(round_off, quad_segs=16)
    return g


def polar(x: float, y: float, length: float, deg_from_up: float) -> tuple[float, float]:
    """The point ``length`` px from (x, y) in the direction ``deg_from_up`` degrees clockwise from screen-up."""
    a = np.radians(deg_from_up)
    return (x + length * np.sin(a), y - length * np.cos(a))


# ------------------------------------------------------------------------------------------- rasterizing
def coverage(geom: Polygon | MultiPolygon, width: int, height: int) -> np.ndarray:
    """Fraction of each pixel covered by ``geom``, (height, width) float in [0, 1], from 4x supersampling."""
    s = SUPERSAMPLE
    canvas = Image.new("L", (width * s, height * s), 0)
    draw = ImageDraw.Draw(canvas)
    polys = list(geom.geoms) if isinstance(geom, MultiPolygon) else [geom]

    def to_canvas(ring) -> list[tuple[float, float]]:
        # pixel x covers [x - 0.5, x + 0.5]; sub-pixel j of the canvas has its centre at (j + 0.5) / s - 0.5
        xy = np.asarray(ring.coords)
        return [tuple(q) for q in (xy + 0.5) * s - 0.5]

    for poly in polys:
        draw.polygon(to_canvas(poly.exterior), fill=255)
        for hole in poly.interiors:
            draw.polygon(to_canvas(hole), fill=0)
    small = canvas.reduce(s)
    return np.asarray(small, dtype=np.float64) / 255.0


def binary_image(geom: Polygon | MultiPolygon, width: int, height: int) -> Image.Image:
    """Black figure (0) on white (255), strictly two-valued."""
    inside = coverage(geom, width, height) >= 0.5
    return Image.fromarray(np.where(inside, 0, 255).astype(np.uint8), mode="L")


def save_png(img: Image.Image, path: Path) -> None:
    """Write a PNG atomically (through the project's writer)."""
    buf = io.BytesIO()
    img.save(buf, format="PNG", optimize=True)
    data = buf.getvalue()
    write_atomic(path, lambda f: f.write(data))


# -------------------------------------------------------------------------------------------- examples
def make_horse() -> Image.Image:
    """skimage's horse (328 x 400), black on white; its one 6-pixel slit of a hole in the tail is filled."""
    from skimage import data

    horse = ~data.horse()  # True = horse
    horse = ndimage.binary_fill_holes(horse)
    return Image.fromarray(np.where(horse, 0, 255).astype(np.uint8), mode="L")


def make_hand() -> Image.Image:
    """A left hand seen from the back, five spread fingers, the thumb out to the side (440 x 520)."""
    knuckles = [(160, 262), (206, 246), (252, 250), (292, 270)]
    palm = unary_union([disk(x, y + 6, 26) for x, y in knuckles]
                       + [disk(192, 388, 44), disk(258, 392, 42), disk(298, 330, 26)]).convex_hull
    # the wrist narrows below the palm; the heel of the thumb bulges on its side
    wrist = unary_union([disk(196, 400, 40), disk(256, 404, 38), disk(210, 476, 30), disk(250, 478, 30)])
    thenar = unary_union([disk(178, 360, 34), disk(196, 400, 38)]).convex_hull
    parts = [palm, wrist.convex_hull, thenar]
    # (knuckle, direction clockwise from up, phalanx lengths, radii from knuckle to tip)
    fingers = [
        (knuckles[0], -20.0, (62, 38, 30), (23, 20, 18, 16)),   # index
        (knuckles[1], -6.0, (68, 44, 32), (24, 21, 19, 17)),    # middle
        (knuckles[2], 7.0, (64, 40, 30), (23, 20, 18, 16)),     # ring
        (knuckles[3], 22.0, (48, 32, 24), (19, 17, 15, 13.5)),  # little
    ]
    for (x, y), ang, lengths, radii in fingers:
        pts = [(x, y)]
        a = ang
        for length in lengths:
            a += 3.0  # each phalanx curls a little towards the little finger
            pts.append(polar(*pts[-1], length, a))
        parts.append(limb(pts, radii))
    # thumb: from the base of the palm, up and out to the left, two joints
    thumb = [(176, 370), polar(176, 370, 66, -60.0)]
    thumb.append(polar(*thumb[-1], 48, -46.0))
    thumb.append(polar(*thumb[-1], 36, -36.0))
    parts.append(limb(thumb, (34, 25, 21, 18)))
    hand = soften(unary_union(parts), fillet=9.0, round_off=8.0)
    return binary_image(hand, 440, 520)


def make_person() -> Image.Image:
    """A standing person seen from the front, arms away from the body, elbows slightly bent (400 x 580)."""
    cx = 200
    parts = [
        ellipse(cx, 62, 30, 37),                                   # head
        limb([(cx, 92), (cx, 128)], [13, 16]),                     # neck
        # torso: shoulders, chest, waist, hips
        Polygon([(cx - 48, 142), (cx + 48, 142), (cx + 36, 232), (cx + 30, 262), (cx + 42, 318),
                 (cx - 42, 318), (cx - 30, 262), (cx - 36, 232)]).buffer(14, quad_segs=32),
        ellipse(cx - 50, 152, 22, 16, -25),                        # shoulders
        ellipse(cx + 50, 152, 22, 16, 25),
    ]
    # arms: shoulder, elbow, wrist (elbows bent a little), hands as small tapered ovals
    for sgn in (-1, 1):
        sh = (cx + sgn * 62, 158)
        el = (cx + sgn * 96, 244)
        wr = (cx + sgn * 104, 330)
        parts.append(limb([sh, el, wr], [17, 12.5, 10]))
        parts.append(limb([wr, (wr[0] + sgn * 4, wr[1] + 22), (wr[0] + sgn * 5, wr[1] + 36)], [11.5, 11, 8]))
    # legs: hip, knee, ankle; feet pointing a little outwards
    for sgn in (-1, 1):
        hip = (cx + sgn * 24, 318)
        knee = (cx + sgn * 32, 428)
        ankle = (cx + sgn * 34, 530)
        parts.append(limb([hip, knee, ankle], [26, 17, 11]))
        parts.append(limb([(ankle[0], ankle[1] + 2), (ankle[0] + sgn * 22, ankle[1] + 14)], [12, 10]))
    person = soften(unary_union(parts), fillet=5.0)
    return binary_image(person, 400, 580)


def make_dog() -> Image.Image:
    """A dog walking in profile, facing right: body, head with snout and ears, tail up, four legs (580 x 400)."""
    parts = [
        ellipse(272, 178, 122, 44, -2),                            # body
        ellipse(365, 188, 56, 56, 0),                              # chest
        ellipse(186, 176, 56, 48, 0),                              # haunch
        limb([(380, 170), (420, 116)], [44, 31]),                  # neck
        ellipse(446, 97, 39, 32, -8),                              # skull
        limb([(462, 103), (505, 113), (520, 117)], [23, 16, 13]),  # snout
        disk(521, 112, 9),                                         # nose
        # ears: pointed, slightly forward
        Polygon([(420, 80), (418, 32), (446, 70)]).buffer(6, quad_segs=16),
        Polygon([(440, 72), (455, 30), (466, 74)]).buffer(5, quad_segs=16),
        curved_limb([(144, 158), (112, 140), (94, 106), (96, 70)], [15, 12, 9, 6.5]),  # tail
    ]
    # legs as (points, radii): walking, so the near and far legs of each pair stand apart
    legs = [
        ([(382, 216), (378, 276), (392, 326), (406, 348)], [21, 14.5, 11, 10]),             # front, near
        ([(336, 216), (328, 278), (314, 326), (318, 348)], [20, 13.5, 11, 10]),             # front, far
        ([(212, 196), (232, 262), (206, 308), (214, 344), (226, 350)], [30, 18, 12, 10.5, 9.5]),  # hind, near
        ([(164, 196), (166, 258), (136, 302), (138, 342), (150, 350)], [28, 17, 12, 10.5, 9.5]),  # hind, far
    ]
    for pts, radii in legs:
        parts.append(limb(pts, radii))
    dog = soften(unary_union(parts), fillet=6.0)
    return binary_image(dog, 580, 400)


def make_scissors() -> Image.Image:
    """Open scissors: two pointed blades crossing at a pivot, two finger rings with holes (540 x 320)."""
    pivot = np.array([300.0, 160.0])

    def half(tip: tuple[float, float], ring_c: tuple[float, float], ring_a: float, ring_b: float) -> Polygon:
        tip = np.asarray(tip)
        ring_c = np.asarray(ring_c)
        d = (tip - pivot) / np.linalg.norm(tip - pivot)
        n = np.array([-d[1], d[0]])
        # blade: straight cutting edge, curved back, a blunt rounded point
        length = np.linalg.norm(tip - pivot)
        back = [pivot + d * t * length + n * (16 * (1 - t) ** 0.8 + 2) for t in np.linspace(0, 1, 24)]
        edge = [pivot + d * t * length - n * (12 * (1 - t) + 2) for t in np.linspace(1, 0, 24)]
        blade = Polygon([*back, *edge]).buffer(2, quad_segs=16)
        # shank from the pivot to the ring, thicker at the ring
        e = (ring_c - pivot) / np.linalg.norm(ring_c - pivot)
        shank = limb([tuple(pivot), tuple(ring_c - e * ring_a * 0.8)], [16, 13])
        angle = np.degrees(np.arctan2(e[1], e[0]))
        outer = ellipse(*ring_c, ring_a, ring_b, angle)
        hole = ellipse(*ring_c, ring_a - 15, ring_b - 14, angle)
        return unary_union([blade, shank, outer]).difference(hole)

    upper = half((515, 122), (118, 228), 62, 44)
    lower = half((515, 198), (118, 92), 62, 44)
    screw = disk(*pivot, 20)
    scissors = soften(unary_union([upper, lower, screw]), fillet=4.0, round_off=1.0)
    return binary_image(scissors, 540, 320)


def make_key() -> Image.Image:
    """An old-style key: a round bow with a hole, a collar, a long shaft and a toothed bit (520 x 300)."""
    bow = ellipse(118, 150, 82, 74).difference(ellipse(110, 150, 40, 34))
    collar = limb([(200, 150), (222, 150)], [24, 20])
    shaft = limb([(200, 150), (468, 150)], [14, 12])
    # the bit hangs under the shaft near the tip: three teeth of different depths
    bit = Polygon([(366, 150), (366, 214), (384, 214), (384, 196), (402, 196), (402, 222), (420, 222),
                   (420, 188), (438, 188), (438, 208), (456, 208), (456, 150)]).buffer(1.5, quad_segs=8)
    key = soften(unary_union([bow, collar, shaft, bit]), fillet=3.0, round_off=1.0)
    return binary_image(key, 520, 300)


def make_lizard() -> Image.Image:
    """A green spotted lizard seen from above, on a plain sand-coloured background, RGB (580 x 440)."""
    w, h = 580, 440
    spine = [(535, 222), (505, 214), (470, 212), (430, 216), (390, 222), (330, 228), (270, 226),
             (225, 220), (180, 212), (130, 206), (85, 220), (55, 255), (45, 300), (60, 338)]
    radii = [6, 20, 27, 22, 29, 33, 32, 26, 18, 12, 8, 5.5, 4, 3]
    parts = [curved_limb(spine, radii), ellipse(482, 213, 40, 27, -3)]
    legs = [  # shoulder/hip, elbow/knee, wrist/ankle, direction of the toes (clockwise from up)
        ((400, 200), (372, 145), (398, 105), 20.0),
        ((400, 244), (376, 300), (404, 338), 160.0),
        ((242, 206), (205, 156), (226, 112), 10.0),
        ((242, 242), (206, 292), (228, 334), 170.0),
    ]
    for hip, knee, foot, toe_dir in legs:
        parts.append(limb([hip, knee, foot], [13, 9.5, 8]))
        for k, spread in enumerate((-50, -22, 4, 30, 58)):
            length = (13, 19, 22, 19, 12)[k]
            parts.append(limb([foot, polar(*foot, length, toe_dir + spread)], [4.0, 2.8]))
    body = soften(unary_union(parts), fillet=3.0, round_off=0.0)

    cover = coverage(body, w, h)
    inside = cover > 0
    # texture: shading by depth (distance to the edge), low-frequency mottling, dark spots, a pale dorsal line
    dist = ndimage.distance_transform_edt(cover >= 0.5)
    depth = np.clip(dist / 18.0, 0.0, 1.0)
    rng = np.random.default_rng(6)
    mottle = ndimage.gaussian_filter(rng.standard_normal((h, w)), 6.0)
    mottle /= np.abs(mottle).max()
    yy, xx = np.mgrid[0:h, 0:w]
    spots = np.zeros((h, w))
    for _ in range(140):
        sx, sy = rng.uniform(40, 540), rng.uniform(90, 350)
        sr = rng.uniform(3.0, 7.0)
        spots = np.maximum(spots, np.clip(1.5 - np.hypot(xx - sx, yy - sy) / sr, 0, 1))
    spine_pts, _ = smooth_curve(spine, radii)
    spine_line = coverage(limb(spine_pts[8:-20], [2.5] * len(spine_pts[8:-20])), w, h)

    dark = np.array([38.0, 74.0, 30.0])
    light = np.array([118.0, 158.0, 58.0])
    shade = 0.25 + 0.75 * depth + 0.18 * mottle
    rgb = dark + (light - dark) * np.clip(shade, 0, 1)[..., None]
    rgb = rgb * (1 - 0.55 * spots[..., None] * (depth[..., None] > 0.2))
    rgb = rgb + (np.array([150.0, 176.0, 62.0]) - rgb) * (0.8 * spine_line)[..., None]
    eye = np.clip(1.0 - np.hypot(xx - 498, yy - 200) / 4.0, 0, 1) + np.clip(1.0 - np.hypot(xx - 498, yy - 226) / 4.0,
                                                                               0, 1)
    rgb = rgb * (1 - 0.85 * np.clip(eye, 0, 1)[..., None])
    background = np.array([226.0, 214.0, 186.0])
    out = background + (rgb - background) * cover[..., None]
    out = np.where(inside[..., None], out, background)
    return Image.fromarray(np.clip(np.rint(out), 0, 255).astype(np.uint8), mode="RGB")


EXAMPLES: dict[str, Callable[[], Image.Image]] = {
    "horse.png": make_horse,
    "hand.png": make_hand,
    "person.png": make_person,
    "dog.png": make_dog,
    "scissors.png": make_scissors,
    "key.png": make_key,
    "lizard.png": make_lizard,
}


def main(argv: Sequence[str] | None = None) -> int:
    """Write every example (or the named ones) into the output folder and print what was written."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", help=f"examples to make (default: all of {', '.join(EXAMPLES)})")
    parser.add_argument("--out", default=str(HERE), help="output folder (default: examples/)")
    args = parser.parse_args(argv)
    out = Path(args.out)
    unknown = [n for n in args.names if n not in EXAMPLES]
    if unknown:
        parser.error(f"unknown example(s): {', '.join(unknown)}")
    out.mkdir(parents=True, exist_ok=True)
    for name in args.names or list(EXAMPLES):
        img = EXAMPLES[name]()
        path = out / name
        save_png(img, path)
        print(f"{path}: {img.width} x {img.height} {img.mode}, {path.stat().st_size // 1024} KB")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
