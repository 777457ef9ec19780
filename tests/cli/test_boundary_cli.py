"""``medialedit boundary``: its summary, its JSON and SVG, and every refusal (exit 2, one line, no traceback)."""

from __future__ import annotations

import json
import os
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zlib
from pathlib import Path

import numpy as np
import pytest
import shapely
from PIL import Image

from medialedit.cli import main
from tests.core._masks import components8, holes4, letter_masks

ROOT = Path(__file__).resolve().parents[2]


def _letter_b(tmp_path) -> tuple[str, np.ndarray]:
    mask = letter_masks(48)["B"]
    path = tmp_path / "b.png"
    Image.fromarray(np.where(mask, 0, 255).astype(np.uint8)).save(path)
    return str(path), mask


def _refused(capsys, argv) -> str:
    rc = main(argv)
    captured = capsys.readouterr()
    assert rc == 2
    lines = captured.err.strip("\n").split("\n")
    assert len(lines) == 1 and lines[0].startswith("medialedit"), captured.err
    assert "Traceback" not in captured.err
    return lines[0]


def test_summary_json_and_svg(tmp_path, capsys):
    image, mask = _letter_b(tmp_path)
    out_json = tmp_path / "b.json"
    out_svg = tmp_path / "b.svg"
    assert main(["boundary", image, "--json", str(out_json), "--svg", str(out_svg)]) == 0
    printed = capsys.readouterr().out
    fields = dict(line.split(": ", 1) for line in printed.strip().split("\n") if ": " in line)
    for key in ("components", "holes", "vertices", "area", "perimeter", "dropped pixels", "time"):
        assert key in fields
    assert int(fields["components"]) == components8(mask) == 1
    assert int(fields["holes"]) == holes4(mask) == 2

    data = json.loads(out_json.read_text())
    assert data["image"] == {"width": 48, "height": 48}
    fig = data["figure"]
    assert set(fig) >= {"components", "holes", "area", "perimeter", "rings", "dropped_pixels"}
    assert (fig["components"], fig["holes"], fig["dropped_pixels"]) == (1, 2, 0)
    rings = [np.asarray(r) for r in fig["rings"]]
    assert all(r.dtype.kind == "i" and r.shape[1] == 2 for r in rings)
    assert int(fields["vertices"]) == sum(len(r) for r in rings)
    # The outer ring comes first, then its holes: the polygon they make separates the mask's pixels.
    poly = shapely.Polygon(rings[0], rings[1:])
    assert poly.is_valid
    assert fig["area"] == pytest.approx(poly.area) and fig["perimeter"] == pytest.approx(poly.length)
    ys, xs = np.nonzero(mask)
    assert shapely.intersects_xy(poly, xs, ys).all()
    ys, xs = np.nonzero(~mask)
    assert not shapely.contains_xy(poly, xs, ys).any()
    assert float(fields["area"].split()[0]) == pytest.approx(poly.area, abs=0.05)

    root = ET.fromstring(out_svg.read_text().split("\n", 1)[1])
    assert root.get("viewBox") == "-0.5 -0.5 48 48"
    paths = root.findall("{http://www.w3.org/2000/svg}path")
    assert len(paths) == 1 and paths[0].get("d").count("M") == 3


def test_json_to_stdout_and_dropped_pixels_reported(tmp_path, capsys):
    mask = np.zeros((20, 20), bool)
    mask[3:10, 3:10] = True
    mask[15, 15] = True  # an isolated pixel: dropped, and said so
    path = tmp_path / "d.png"
    Image.fromarray(np.where(mask, 255, 0).astype(np.uint8)).save(path)
    assert main(["boundary", str(path), "--json", "-"]) == 0
    captured = capsys.readouterr()
    data = json.loads(captured.out)  # stdout holds the JSON alone, the summary went to stderr
    assert data["figure"]["dropped_pixels"] == 1
    assert "dropped pixels: 1 (" in captured.err and "upsample" in captured.err
    # Cleaned of specks below 2 pixels, nothing is left to drop.
    assert main(["boundary", str(path), "--json", "-", "--min-speck", "2"]) == 0
    assert json.loads(capsys.readouterr().out)["figure"]["dropped_pixels"] == 0


def test_mask_options_are_used(tmp_path, capsys):
    image, mask = _letter_b(tmp_path)
    out_json = tmp_path / "inv.json"
    # Inverted, the figure is the background: one component with the letter's outline as a hole,
    # and the letter's two holes as two more components.
    assert main(["boundary", image, "--invert", "--json", str(out_json)]) == 0
    fig = json.loads(out_json.read_text())["figure"]
    assert (fig["components"], fig["holes"]) == (components8(~mask), holes4(~mask)) == (3, 1)


def _huge_png(path: Path) -> None:
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    ihdr = struct.pack(">IIBBBBB", 100_000, 100_000, 8, 0, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"\0")))


def test_refusals(tmp_path, capsys):
    image, _ = _letter_b(tmp_path)
    text = tmp_path / "text.png"
    text.write_text("not an image\n")
    empty = tmp_path / "empty.png"
    empty.write_bytes(b"")
    cut = tmp_path / "cut.png"
    cut.write_bytes(Path(image).read_bytes()[:120])
    uniform = tmp_path / "uniform.png"
    Image.fromarray(np.full((10, 10), 200, np.uint8)).save(uniform)
    dot = tmp_path / "dot.png"
    dots = np.full((10, 10), 255, np.uint8)
    dots[3, 3] = dots[6, 2:8] = 0
    Image.fromarray(dots).save(dot)
    huge = tmp_path / "huge.png"
    _huge_png(huge)

    assert "no such file" in _refused(capsys, ["boundary", str(tmp_path / "missing.png")])
    assert "not an image" in _refused(capsys, ["boundary", str(text)])
    _refused(capsys, ["boundary", str(empty)])
    assert "cannot read" in _refused(capsys, ["boundary", str(cut)])
    assert "uniform" in _refused(capsys, ["boundary", str(uniform)])
    assert "empty" in _refused(capsys, ["boundary", image, "--threshold", "1"])
    assert "whole image" in _refused(capsys, ["boundary", image, "--threshold", "1", "--invert"])
    assert "non-zero width" in _refused(capsys, ["boundary", str(dot)])
    assert "limit" in _refused(capsys, ["boundary", image, "--max-pixels", "100"])
    assert "limit" in _refused(capsys, ["boundary", str(huge)])
    assert "[0, 1]" in _refused(capsys, ["boundary", image, "--threshold", "2"])
    _refused(capsys, ["boundary", image, "--min-speck", "-3"])
    _refused(capsys, ["boundary", image, "--max-pixels", "zero"])
    assert "does not exist" in _refused(capsys, ["boundary", image, "--json", str(tmp_path / "no" / "x.json")])
    _refused(capsys, ["boundary"])


def _run(*args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run(
        [sys.executable, "-m", "medialedit", *args], capture_output=True, text=True, env=env, timeout=120
    )


def test_subprocess_success_and_refusal(tmp_path):
    image, _ = _letter_b(tmp_path)
    ok = _run("boundary", image)
    assert ok.returncode == 0, ok.stderr
    assert "components: 1" in ok.stdout and "holes: 2" in ok.stdout
    text = tmp_path / "text.png"
    text.write_text("hello")
    bad = _run("boundary", str(text))
    assert bad.returncode == 2
    assert len(bad.stderr.strip().split("\n")) == 1 and "Traceback" not in bad.stderr
    huge = tmp_path / "huge.png"
    _huge_png(huge)
    big = _run("boundary", str(huge))
    assert big.returncode == 2 and "limit" in big.stderr and len(big.stderr.strip().split("\n")) == 1
