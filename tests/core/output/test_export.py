"""Exports: PNG equals the render, SVG holds the figure and skeleton layers, JSON the skeleton document of the
current figure, GIF plays every rotation from 0 to its angle; every writer is atomic."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import shapely
from PIL import Image, ImageSequence

from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.errors import MedialEditError
from medialedit.core.medial import prune
from medialedit.core.output import export_gif, export_json, export_png, export_svg, gif_frames, render

TEE = [(20, 20), (100, 20), (100, 50), (180, 50), (180, 70), (100, 70), (100, 100), (20, 100)]
SVG = "{http://www.w3.org/2000/svg}"


@pytest.fixture(scope="module")
def doc():
    d = EditDocument.from_polygon(TEE, size=(220, 160))
    d.apply(Rotation(140, 60, 175, 60, 40))
    return d


def test_png_is_the_render(doc, tmp_path):
    path = tmp_path / "out.png"
    export_png(doc, path)
    with Image.open(path) as im:
        assert im.size == (220, 160)
        assert np.array_equal(np.asarray(im.convert("RGBA")), render(doc))


def test_svg_layers(doc, tmp_path):
    plain, rich = tmp_path / "plain.svg", tmp_path / "rich.svg"
    export_svg(doc, plain)
    export_svg(doc, rich, full=True, circles=True)
    root = ET.parse(plain).getroot()
    assert root.get("viewBox") == "-0.5 -0.5 220 160"
    assert not root.findall(".//*[@class='full-skeleton']") and not root.findall(f".//{SVG}circle")
    pruned = root.findall(".//*[@class='skeleton']")
    assert len(pruned) == 1
    rich_root = ET.parse(rich).getroot()
    assert len(rich_root.findall(".//*[@class='full-skeleton']")) == 1
    circles = rich_root.findall(f".//{SVG}circle")
    kept = np.asarray(prune(doc.skeleton, 1.5))
    nodes = np.unique(np.asarray(doc.skeleton.edge_nodes)[kept])
    assert len(circles) == int((np.asarray(doc.skeleton.node_radius)[nodes] > 0).sum()) > 0
    # the figure's path: as many M commands as rings
    paths = [p for p in root.findall(f".//{SVG}path") if p.get("fill-rule") == "evenodd"]
    assert len(paths) == 1 and paths[0].get("d").count("M") == 1 + len(doc.figure.interiors)
    # the pruned skeleton polylines: one subpath per kept edge
    assert pruned[0].get("d").count("M") == int(kept.sum())


def test_json_is_the_skeleton_document_of_the_current_figure(doc, tmp_path):
    path = tmp_path / "out.json"
    export_json(doc, path)
    data = json.loads(path.read_text())
    sk = doc.skeleton
    assert data["image"] == {"width": 220, "height": 160}
    assert data["figure"]["area"] == pytest.approx(doc.figure.area)
    assert shapely.Polygon(data["figure"]["rings"][0]).symmetric_difference(doc.figure).area < 1e-6
    assert len(data["skeleton"]["nodes"]) == len(sk.nodes) and len(data["skeleton"]["edges"]) == len(sk.edge_nodes)
    for e, edge in enumerate(data["skeleton"]["edges"]):
        pts = np.asarray(edge["points"])
        assert np.allclose(pts, sk.edge_points(e))
        u, v = data["skeleton"]["nodes"][edge["u"]], data["skeleton"]["nodes"][edge["v"]]
        assert np.allclose(pts[0, :2], (u["x"], u["y"])) and np.allclose(pts[-1, :2], (v["x"], v["y"]))
    assert len(data["pruned"]["edges"]) == int(np.asarray(prune(sk, 1.5)).sum())
    assert data["operations"] == [{"x": 140.0, "y": 60.0, "tx": 175.0, "ty": 60.0, "angle": 40.0}]


def test_gif_plays_each_rotation(tmp_path):
    d = EditDocument.from_polygon(TEE, size=(220, 160))
    d.apply(Rotation(140, 60, 175, 60, 60))
    d.apply(Rotation(60, 60, 30, 30, -20))
    frames = gif_frames(d, frames_per_rotation=4, antialias=False)
    assert len(frames) == 1 + 2 * 4
    assert np.array_equal(frames[0], render(EditDocument.from_polygon(TEE, size=(220, 160))))
    assert np.array_equal(frames[-1], render(d))
    d.undo()
    assert np.array_equal(frames[4], render(d))  # the end of the first rotation
    d.redo()
    # the arm climbs steadily during the first rotation (15 degrees a frame): its top row rises
    dark = [np.argwhere(f[:, 106:, 0] < 128) for f in frames[:5]]
    tops = [int(p[:, 0].min()) for p in dark]
    assert tops == sorted(tops, reverse=True) and tops[0] > tops[-1] + 20
    path = tmp_path / "anim.gif"
    export_gif(d, path, frames_per_rotation=4)
    with Image.open(path) as im:
        assert im.format == "GIF" and im.size == (220, 160)
        assert sum(1 for _ in ImageSequence.Iterator(im)) == 9
    with pytest.raises(MedialEditError):
        gif_frames(d, frames_per_rotation=0)


@pytest.mark.parametrize("writer", [export_png, export_svg, export_json, export_gif])
def test_writers_are_atomic(doc, tmp_path, writer):
    target = tmp_path / "out.bin"
    target.write_bytes(b"earlier")
    with pytest.raises(MedialEditError):
        writer(doc, tmp_path / "missing" / "out.bin")
    writer(doc, target)
    assert target.read_bytes() != b"earlier"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.bin"]
