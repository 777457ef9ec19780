"""``medialedit skeleton``: its counts and timings, its JSON (checked against shapely) and SVG, refusals."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import shapely
from PIL import Image

from medialedit.cli import main
from tests.core._masks import holes4, letter_masks


def _letter(tmp_path, name="B") -> tuple[str, np.ndarray]:
    mask = letter_masks(48)[name]
    path = tmp_path / f"{name}.png"
    Image.fromarray(np.where(mask, 0, 255).astype(np.uint8)).save(path)
    return str(path), mask


def _fields(printed: str) -> dict[str, str]:
    return dict(line.split(": ", 1) for line in printed.strip().split("\n") if ": " in line)


def test_summary_json_and_svg(tmp_path, capsys):
    image, mask = _letter(tmp_path)
    out_json, out_svg = tmp_path / "s.json", tmp_path / "s.svg"
    assert main(["skeleton", image, "--prune", "1.5", "--json", str(out_json), "--svg", str(out_svg)]) == 0
    fields = _fields(capsys.readouterr().out)
    for stage in ("read", "mask", "boundary", "voronoi", "graph", "prune", "write"):
        assert f"{stage} " in fields["time"]
    data = json.loads(out_json.read_text())
    assert set(data) == {"image", "figure", "skeleton", "pruned"}
    rings = [np.asarray(r, float) for r in data["figure"]["rings"]]
    figure = shapely.Polygon(rings[0], rings[1:])
    sk = data["skeleton"]
    nodes = sk["nodes"]
    assert int(fields["skeleton nodes"].split()[0]) == len(nodes)
    assert int(fields["skeleton edges"].split()[0]) == len(sk["edges"])
    assert int(fields["cycles"]) == holes4(mask) == 2
    # every edge runs from node u to node v; every point's radius is its distance to the figure's boundary
    degree = np.zeros(len(nodes), int)
    for e in sk["edges"]:
        pts = np.asarray(e["points"])
        assert pts.shape[1] == 3 and len(pts) >= 2
        u, v = nodes[e["u"]], nodes[e["v"]]
        assert pts[0].tolist() == [u["x"], u["y"], u["r"]] and pts[-1].tolist() == [v["x"], v["y"], v["r"]]
        d = shapely.distance(figure.boundary, shapely.points(pts[:, :2]))
        np.testing.assert_allclose(pts[:, 2], d, rtol=1e-6, atol=1e-9)
        degree[e["u"]] += 1
        degree[e["v"]] += 1
    assert degree.tolist() == [n["degree"] for n in nodes]
    # the pruned skeleton: a part of the full one's edges, with its own node numbers and degrees
    full_edges = {tuple(map(tuple, e["points"])) for e in sk["edges"]}
    pruned = data["pruned"]
    assert 0 < len(pruned["edges"]) < len(sk["edges"])
    assert f"{len(pruned['edges'])} of {len(sk['edges'])} edges kept" in fields["pruned (eps 1.5 px)"]
    for e in pruned["edges"]:
        assert tuple(map(tuple, e["points"])) in full_edges
        assert e["points"][0][:2] == [pruned["nodes"][e["u"]]["x"], pruned["nodes"][e["u"]]["y"]]
    # SVG: the figure, then the full skeleton faintly, then the pruned one
    root = ET.fromstring(out_svg.read_text().split("\n", 1)[1])
    paths = root.findall("{http://www.w3.org/2000/svg}path")
    assert len(paths) == 3
    assert paths[1].get("d").count("M") == len(sk["edges"]) and float(paths[1].get("stroke-opacity")) < 1
    assert paths[2].get("d").count("M") == len(pruned["edges"])


def test_without_prune_and_json_to_stdout(tmp_path, capsys):
    image, _ = _letter(tmp_path, "O")
    assert main(["skeleton", image, "--json", "-"]) == 0
    captured = capsys.readouterr()
    out = captured.out
    data = json.loads(out)  # stdout holds the JSON alone; the summary went to stderr
    assert "pruned" not in data and "skeleton" in data
    assert "cycles: 1" in captured.err


@pytest.mark.parametrize("bad", ["-1", "nan", "x"])
def test_bad_prune_is_refused(tmp_path, capsys, bad):
    image, _ = _letter(tmp_path)
    assert main(["skeleton", image, "--prune", bad]) == 2
    err = capsys.readouterr().err.strip().split("\n")
    assert len(err) == 1 and "--prune" in err[0]


def test_missing_file_and_empty_figure(tmp_path, capsys):
    assert main(["skeleton", str(tmp_path / "none.png")]) == 2
    assert len(capsys.readouterr().err.strip().split("\n")) == 1
    dots = np.full((10, 10), 255, np.uint8)
    dots[2, 2] = dots[6, 6] = 0  # isolated pixels only: no figure of non-zero width
    path = tmp_path / "dots.png"
    Image.fromarray(dots).save(path)
    assert main(["skeleton", str(path)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().split("\n")) == 1 and "Traceback" not in err
