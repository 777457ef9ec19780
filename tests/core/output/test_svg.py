"""The shared SVG writer: well-formed XML, image coordinates, holes kept by the even-odd rule."""

import xml.etree.ElementTree as ET

import numpy as np
from shapely.geometry import Polygon

from medialedit.core.output import SvgDocument

NS = "{http://www.w3.org/2000/svg}"


def _parse(doc: SvgDocument) -> ET.Element:
    return ET.fromstring(doc.to_string().split("\n", 1)[1])


def test_view_box_aligns_pixel_edges():
    root = _parse(SvgDocument(30, 20))
    assert root.get("viewBox") == "-0.5 -0.5 30 20"
    assert root.get("width") == "30" and root.get("height") == "20"


def test_rings_polyline_circles_round_trip(tmp_path):
    doc = SvgDocument(10, 10, background="white")
    outer = np.array([[0, 0], [8, 0], [8, 8], [0, 8]])
    hole = np.array([[2, 2], [2, 5], [5.25, 5], [5, 2]])
    doc.add_rings([outer, hole], fill="red", stroke_width=0.1)
    doc.add_polyline([[0, 0], [1.5, 2.125]], stroke="blue")
    doc.add_circles([[1, 1], [2, 3]], [0.5, 1.75])
    doc.add_text(1, 1, "a < b")
    out = doc.write(tmp_path / "x.svg")
    root = ET.fromstring(out.read_text().split("\n", 1)[1])
    path = root.find(f"{NS}path")
    assert path.get("fill") == "red" and path.get("fill-rule") == "evenodd" and path.get("stroke-width") == "0.1"
    subpaths = path.get("d").split("Z")
    assert len([s for s in subpaths if s.strip()]) == 2
    assert "5.25,5" in path.get("d")
    line = root.find(f"{NS}polyline")
    assert line.get("points") == "0,0 1.5,2.125" and line.get("fill") == "none"
    circles = root.findall(f"{NS}g/{NS}circle")
    assert [(c.get("cx"), c.get("cy"), c.get("r")) for c in circles] == [("1", "1", "0.5"), ("2", "3", "1.75")]
    assert root.find(f"{NS}text").text == "a < b"


def test_geometry_with_hole_and_raster():
    poly = Polygon([(0, 0), (6, 0), (6, 6), (0, 6)], [[(2, 2), (4, 2), (4, 4), (2, 4)]])
    doc = SvgDocument(7, 7).add_raster(np.zeros((7, 7, 4), np.uint8)).add_geometry(poly)
    root = _parse(doc)
    image = root.find(f"{NS}image")
    assert image.get("href").startswith("data:image/png;base64,")
    assert (image.get("x"), image.get("width")) == ("-0.5", "7")
    assert root.find(f"{NS}path").get("d").count("M") == 2
