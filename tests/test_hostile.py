"""Hostile input, end to end: every bad file, shape, polygon and operation gives one clear line (exit status 2 on
the command line), writes nothing and overwrites nothing; odd but valid input simply works."""

from __future__ import annotations

import io
import json
import math
import os
import struct
import subprocess
import sys
import zlib

import numpy as np
import pytest
import shapely
from PIL import Image
from scipy import ndimage

from medialedit.cli import main
from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.errors import DeformationError, FigureError, MedialEditError
from medialedit.core.medial import build_skeleton
from medialedit.core.output import export_png
from medialedit.core.raster import trace_boundary

SENTINEL = b"an earlier result that must survive"


def _disc_mask(n: int = 64, r: float = 20.0) -> np.ndarray:
    yy, xx = np.mgrid[:n, :n]
    return (xx - n / 2) ** 2 + (yy - n / 2) ** 2 <= r * r


def _png_bytes(image: Image.Image, fmt: str = "PNG", **kw) -> bytes:
    buf = io.BytesIO()
    image.save(buf, format=fmt, **kw)
    return buf.getvalue()


def _huge_header_png(width: int, height: int) -> bytes:
    """A PNG whose header claims width x height but whose data is a few bytes."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"\0" * 64)) + chunk(b"IEND", b"")


def _disc_image() -> Image.Image:
    return Image.fromarray(np.where(_disc_mask(), 0, 255).astype(np.uint8))


BAD_FILES = {
    "zero-bytes.png": lambda: b"",
    "truncated.png": lambda: _png_bytes(_disc_image())[:60],
    "truncated.jpg": lambda: _png_bytes(_disc_image().convert("RGB"), "JPEG")[:200],
    "text.png": lambda: b"this is not an image at all, just text renamed\n" * 5,
    "huge-header.png": lambda: _huge_header_png(100_000, 100_000),
    "one-pixel.png": lambda: _png_bytes(Image.new("L", (1, 1), 0)),
    "all-figure.png": lambda: _png_bytes(Image.new("L", (40, 30), 0)),
    "all-background.png": lambda: _png_bytes(Image.new("L", (40, 30), 255)),
}


def _odd_but_valid_files() -> dict[str, bytes]:
    disc = _disc_mask()
    frames = [Image.fromarray(np.where(np.roll(disc, 3 * k, axis=1), 0, 255).astype(np.uint8)) for k in range(3)]
    gif = io.BytesIO()
    frames[0].save(gif, format="GIF", save_all=True, append_images=frames[1:], duration=100, loop=0)
    tiff16 = Image.fromarray(np.where(disc, 1000, 60000).astype(np.uint16))
    cmyk = Image.fromarray(np.where(disc[..., None], [200, 30, 30], [250, 250, 250]).astype(np.uint8)).convert("CMYK")
    return {
        "animated.gif": gif.getvalue(),
        "sixteen-bit.tiff": _png_bytes(tiff16, "TIFF"),
        "cmyk.jpg": _png_bytes(cmyk, "JPEG", quality=95),
    }


def _run_cli(argv: list[str], capsys) -> tuple[int, str, str]:
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _assert_one_line_refusal(code: int, err: str) -> None:
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("medialedit: error: "), err
    assert "Traceback" not in err


@pytest.mark.parametrize("name", sorted(BAD_FILES))
@pytest.mark.parametrize("command", ["boundary", "deform"])
def test_bad_files_are_refused_and_nothing_is_overwritten(tmp_path, capsys, name, command):
    src = tmp_path / name
    src.write_bytes(BAD_FILES[name]())
    out = tmp_path / "result.png"
    out.write_bytes(SENTINEL)
    before = sorted(os.listdir(tmp_path))
    if command == "boundary":
        argv = ["boundary", str(src), "--json", str(tmp_path / "result.json")]
    else:
        argv = ["deform", str(src), "--rotate", "32,32,40,40,30", "-o", str(out), "--svg", str(tmp_path / "r.svg")]
    code, _, err = _run_cli(argv, capsys)
    _assert_one_line_refusal(code, err)
    assert out.read_bytes() == SENTINEL
    assert sorted(os.listdir(tmp_path)) == before


def test_a_bad_file_through_the_real_process_has_no_traceback(tmp_path):
    src = tmp_path / "huge.png"
    src.write_bytes(_huge_header_png(100_000, 100_000))
    proc = subprocess.run(
        [sys.executable, "-m", "medialedit", "boundary", str(src)], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert "pixel" in proc.stderr


@pytest.mark.parametrize("name", ["animated.gif", "sixteen-bit.tiff", "cmyk.jpg"])
def test_odd_but_valid_files_work(tmp_path, capsys, name):
    src = tmp_path / name
    src.write_bytes(_odd_but_valid_files()[name])
    code, out, err = _run_cli(["boundary", str(src), "--json", str(tmp_path / "b.json")], capsys)
    assert code == 0, err
    doc = json.loads((tmp_path / "b.json").read_text())
    # The disc of radius 20 (first frame for the GIF): area near pi r^2, one component, no hole.
    assert doc["figure"]["components"] == 1 and doc["figure"]["holes"] == 0
    assert doc["figure"]["area"] == pytest.approx(math.pi * 20**2, rel=0.05)


# ----------------------------------------------------------------------------------------------- shapes


def _chain(mask: np.ndarray):
    boundary = trace_boundary(mask)
    skeleton = build_skeleton(boundary.figure)
    skeleton.check()
    return boundary, skeleton


def test_isolated_pixels_and_thin_lines_are_dropped_and_counted():
    mask = np.zeros((60, 60), bool)
    mask[10:30, 10:30] = True
    mask[45, 45] = mask[50, 5] = True  # two isolated pixels
    mask[40, 20:50] = True  # a one-pixel line (30 pixels)
    mask[5:9, 40:44][np.eye(4, dtype=bool)] = True  # a purely diagonal link of 4 pixels
    boundary, skeleton = _chain(mask)
    assert boundary.dropped_pixels == 2 + 30 + 4
    assert boundary.components == 1
    assert skeleton.figure.area == pytest.approx(19 * 19)


def test_checkerboard_is_one_figure_and_its_zero_width_holes_are_reported(tmp_path, capsys):
    # Figure 8-connected: the whole board is one component; every inner white pixel is a hole of zero width,
    # which cannot be a ring and is filled, and counted (never silently).
    board = np.indices((30, 30)).sum(0) % 2 == 0
    inner_white = int((~board[1:-1, 1:-1]).sum())
    boundary, skeleton = _chain(board)
    assert boundary.components == 1 and boundary.holes == 0
    assert boundary.filled_pixels == inner_white
    src = tmp_path / "board.png"
    Image.fromarray(np.where(board, 0, 255).astype(np.uint8)).save(src)
    code, out, err = _run_cli(["boundary", str(src)], capsys)
    assert code == 0 and f"filled pixels: {inner_white}" in out


def test_figure_touching_the_image_border():
    mask = np.zeros((40, 50), bool)
    mask[:, :20] = True  # touches three sides
    boundary, skeleton = _chain(mask)
    assert boundary.figure.equals(shapely.box(0, 0, 19, 39))
    assert skeleton.cycle_count() == 0


def test_hole_touching_the_outer_boundary_at_one_point():
    mask = np.zeros((40, 40), bool)
    mask[5:35, 5:35] = True
    mask[15:25, 15:25] = False  # a hole ...
    mask[25:35, 25:35][np.eye(10, dtype=bool)] = False  # ... reaching the outside along a diagonal line
    mask[35, 35] = False
    boundary, skeleton = _chain(mask)
    assert boundary.figure.is_valid
    # Background is 4-connected, so the diagonal cut does not join the hole to the outside.
    assert boundary.holes == 1 and skeleton.cycle_count() == 1
    # Separation: every figure pixel centre lies in the closed polygon.
    rows, cols = np.nonzero(mask)
    assert shapely.intersects_xy(boundary.figure, cols.astype(float), rows.astype(float)).all()


def test_thousands_of_tiny_components():
    mask = np.zeros((200, 300), bool)
    mask[1::5, 1::5] = True
    mask[2::5, 1::5] = True
    mask[1::5, 2::5] = True  # L-shaped triangles of three pixels: the smallest shapes with area
    boundary, skeleton = _chain(mask)
    expected = ndimage.label(mask, structure=np.ones((3, 3)))[1]
    assert expected == 2400 and boundary.components == expected
    assert boundary.figure.area == pytest.approx(expected * 0.5)


def test_spiral():
    n = 201
    yy, xx = np.mgrid[:n, :n] - n // 2
    r = np.hypot(xx, yy)
    theta = np.arctan2(yy, xx)
    # An Archimedean spiral band: r = a (theta + 2 pi k), four turns, 6 px wide.
    phase = (r / 4.0 - theta) % (2 * np.pi)
    mask = (phase < 1.6) & (r > 6) & (r < 95)
    mask = ndimage.binary_opening(mask)
    boundary, skeleton = _chain(mask)
    assert boundary.components == ndimage.label(mask, structure=np.ones((3, 3)))[1]
    assert skeleton.cycle_count() == boundary.holes


# ------------------------------------------------------------------------------------- drawn polygons


@pytest.mark.parametrize(
    "points, ok",
    [
        ([[10, 10], [90, 90], [90, 10], [10, 90]], True),  # self-intersecting bow-tie
        ([[10, 10], [10, 10], [90, 10], [90, 10], [90, 80], [10, 80]], True),  # repeated points
        ([[10, 10], [30, 10], [50, 10], [90, 10], [90, 80], [10, 80]], True),  # collinear run
        ([[10, 10], [90, 20], [40, 80]], True),  # three points
        ([[10, 10], [50, 50], [90, 90], [30, 30]], False),  # zero area
        ([[0, 0], [1e12, 0], [0, 1e12]], False),  # huge coordinates
        ([[0, 0], [float("nan"), 3], [5, 5]], False),
    ],
)
def test_hand_drawn_polygons(points, ok):
    if not ok:
        with pytest.raises(FigureError):
            EditDocument.from_polygon(points)
        return
    doc = EditDocument.from_polygon(points)
    doc.skeleton.check()
    assert doc.figure.is_valid and doc.figure.area > 0
    # The figure never leaves the outline's hull.
    assert doc.figure.difference(shapely.MultiPoint(points).convex_hull.buffer(1e-6)).area < 1e-6


# ----------------------------------------------------------------------------------------- operations


def _arm_document() -> EditDocument:
    # A body with an arm: a 60x40 box and a 50x14 arm to its right.
    return EditDocument.from_polygon(
        [[10, 10], [70, 10], [70, 23], [120, 23], [120, 37], [70, 37], [70, 50], [10, 50]], size=(140, 70)
    )


@pytest.mark.parametrize(
    "rotation, error",
    [
        ((400, 400, 110, 30, 30), MedialEditError),  # far from the skeleton
        ((85, 30, 110, 30, float("nan")), DeformationError),
        ((85, 30, 110, 30, float("inf")), DeformationError),
        ((float("nan"), 30, 110, 30, 10), MedialEditError),
    ],
)
def test_refused_operations_leave_the_document_as_it_was(rotation, error):
    doc = _arm_document()
    before = doc.figure.wkb
    with pytest.raises(error):
        doc.apply(Rotation(*rotation))
    assert doc.figure.wkb == before and doc.operations == () and not doc.can_undo


def test_a_joint_on_a_loop_is_refused():
    # A square ring: every skeleton point of its middle lies on the loop around the hole.
    ring = shapely.box(10, 10, 90, 90).difference(shapely.box(30, 30, 70, 70))
    loop = EditDocument(ring, build_skeleton(ring), size=(100, 100))
    with pytest.raises(DeformationError, match="loop"):
        loop.apply(Rotation(20, 50, 20, 20, 30))


@pytest.mark.parametrize("angle", ["nan", "inf", "-inf", "ten"])
def test_cli_refuses_bad_angles(tmp_path, capsys, angle):
    src = tmp_path / "disc.png"
    src.write_bytes(_png_bytes(_disc_image()))
    out = tmp_path / "out.png"
    out.write_bytes(SENTINEL)
    code, _, err = _run_cli(["deform", str(src), "--rotate", f"32,32,40,40,{angle}", "-o", str(out)], capsys)
    _assert_one_line_refusal(code, err)
    assert out.read_bytes() == SENTINEL


def test_cli_refuses_a_joint_far_from_the_skeleton(tmp_path, capsys):
    src = tmp_path / "disc.png"
    src.write_bytes(_png_bytes(_disc_image()))
    out = tmp_path / "out.png"
    code, _, err = _run_cli(["deform", str(src), "--rotate", "1,1,40,40,30", "-o", str(out)], capsys)
    _assert_one_line_refusal(code, err)
    assert not out.exists()


# --------------------------------------------------------------------------------------------- writing


def test_export_into_a_full_disk_keeps_the_earlier_file(tmp_path, monkeypatch):
    doc = _arm_document()
    out = tmp_path / "out.png"
    out.write_bytes(SENTINEL)

    def no_space(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", no_space)
    with pytest.raises(MedialEditError, match="No space"):
        export_png(doc, out)
    assert out.read_bytes() == SENTINEL
    assert os.listdir(tmp_path) == ["out.png"]


def test_export_into_a_missing_or_read_only_folder_is_one_line(tmp_path, capsys, monkeypatch):
    src = tmp_path / "disc.png"
    src.write_bytes(_png_bytes(_disc_image()))
    missing = str(tmp_path / "no" / "o.png")
    code, _, err = _run_cli(["deform", str(src), "--rotate", "32,32,52,32,30", "-o", missing], capsys)
    _assert_one_line_refusal(code, err)
    import tempfile

    out = tmp_path / "o.png"
    out.write_bytes(SENTINEL)

    def denied(*a, **k):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(tempfile, "mkstemp", denied)
    code, _, err = _run_cli(["deform", str(src), "--rotate", "32,32,52,32,30", "-o", str(out)], capsys)
    _assert_one_line_refusal(code, err)
    assert "Permission denied" in err and out.read_bytes() == SENTINEL


def test_paths_are_unicode_safe(tmp_path, capsys):
    src = tmp_path / "диск со пробелом.png"
    src.write_bytes(_png_bytes(_disc_image()))
    code, out, err = _run_cli(["boundary", str(src), "--json", str(tmp_path / "фигура.json")], capsys)
    assert code == 0, err
    assert "components: 1" in out and (tmp_path / "фигура.json").stat().st_size > 0


def test_the_api_exports_follow_the_same_rules(tmp_path):
    # The editor calls these: an export never replaces the document's image, a FIFO, or a read-only file.
    from medialedit.core.output import export_gif, export_json, export_svg

    src = tmp_path / "disc.png"
    src.write_bytes(_png_bytes(_disc_image()))
    doc = EditDocument.from_image(src)
    os.mkfifo(tmp_path / "fifo")
    (tmp_path / "ro.svg").write_bytes(SENTINEL)
    (tmp_path / "ro.svg").chmod(0o444)
    before = sorted(os.listdir(tmp_path))
    for write in (export_png, export_svg, export_json, export_gif, EditDocument.save_session):
        with pytest.raises(MedialEditError, match="input"):
            write(doc, src)
        with pytest.raises(MedialEditError, match="FIFO"):
            write(doc, tmp_path / "fifo")
        with pytest.raises(MedialEditError, match="read-only"):
            write(doc, tmp_path / "ro.svg")
    assert src.read_bytes() == _png_bytes(_disc_image()) and (tmp_path / "ro.svg").read_bytes() == SENTINEL
    assert sorted(os.listdir(tmp_path)) == before
