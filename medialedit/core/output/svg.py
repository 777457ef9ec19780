"""A tiny SVG writer shared by every stage's export (boundary, skeleton, deformation).

Coordinates are image coordinates: x = column, y = row, pixel centres at integers. The view box is
``-0.5 -0.5 W H`` so that pixel edges fall on the half-integers and an image of W x H pixels fills it exactly.

Usage::

    doc = SvgDocument(width, height)
    doc.add_raster(rgba)                                  # optional background picture
    doc.add_rings(rings, fill="#ddd", stroke="black")     # a figure: outer rings and holes (even-odd fill)
    doc.add_polyline(points, stroke="red")
    doc.add_circles(centres, radii, stroke="blue")
    doc.write("out.svg")                                  # atomic, through write_text_atomic

Every ``add_*`` method takes the SVG presentation attributes as keyword arguments; an underscore in a name
becomes a hyphen (``stroke_width=0.5`` -> ``stroke-width="0.5"``) and ``None`` leaves an attribute out.
"""

from __future__ import annotations

import base64
import io
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from xml.sax.saxutils import escape, quoteattr

import numpy as np

from medialedit.core.files import write_text_atomic


def _num(v: float) -> str:
    """A coordinate as short text: integers without a decimal point, others with at most 3 decimals."""
    f = float(v)
    if f.is_integer():
        return str(int(f))
    text = f"{f:.3f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _attrs(attrs: Mapping[str, object]) -> str:
    parts = []
    for key, value in attrs.items():
        if value is None:
            continue
        name = key.rstrip("_").replace("_", "-")
        if isinstance(value, float):
            value = _num(value)
        parts.append(f"{name}={quoteattr(str(value))}")
    return (" " + " ".join(parts)) if parts else ""


def _points_text(points: np.ndarray) -> str:
    return " ".join(f"{_num(x)},{_num(y)}" for x, y in points)


class SvgDocument:
    """An SVG picture of ``width`` x ``height`` pixels in image coordinates, built element by element.

    Parameters
    ----------
    width, height : int
        The image size in pixels; the view box is ``-0.5 -0.5 width height``.
    background : str or None
        A fill colour for the whole picture (``None``: transparent).
    """

    def __init__(self, width: int, height: int, *, background: str | None = None) -> None:
        self.width = int(width)
        self.height = int(height)
        self._elements: list[str] = []
        if background is not None:
            self._elements.append(
                f'<rect x="-0.5" y="-0.5" width="{self.width}" height="{self.height}"'
                f"{_attrs({'fill': background})}/>"
            )

    def add_rings(self, rings: Iterable[np.ndarray], **attrs: object) -> SvgDocument:
        """Add one ``<path>`` of closed rings, filled even-odd so that holes stay empty.

        Defaults: ``fill="#cccccc"``, ``stroke="black"``, ``stroke_width=0.5``.

        Parameters
        ----------
        rings : iterable of ndarray (n, 2)
            The rings (x, y; closing point optional), holes after their outer ring, as
            :func:`medialedit.core.shape.figure.figure_rings` gives them.
        **attrs : object
            SVG presentation attributes; an underscore becomes a hyphen, None leaves the attribute out.

        Returns
        -------
        SvgDocument
            This document, for chaining.
        """
        parts = []
        for ring in rings:
            pts = np.asarray(ring, dtype=float).reshape(-1, 2)
            if len(pts) >= 2 and np.array_equal(pts[0], pts[-1]):
                pts = pts[:-1]
            if len(pts) < 2:
                continue
            parts.append("M" + " L".join(f"{_num(x)},{_num(y)}" for x, y in pts) + " Z")
        if parts:
            merged: dict[str, object] = {
                "fill": "#cccccc", "stroke": "black", "stroke_width": 0.5, "fill_rule": "evenodd"
            }
            merged.update(attrs)
            self._elements.append(f'<path d="{" ".join(parts)}"{_attrs(merged)}/>')
        return self

    def add_geometry(self, geom: object, **attrs: object) -> SvgDocument:
        """Add a shapely ``Polygon`` or ``MultiPolygon`` (a figure), drawn as :meth:`add_rings` draws rings.

        Parameters
        ----------
        geom : shapely geometry
            The figure; parts that are not polygons are left out.
        **attrs : object
            SVG presentation attributes; an underscore becomes a hyphen, None leaves the attribute out.

        Returns
        -------
        SvgDocument
            This document, for chaining.
        """
        import shapely

        rings = []
        for part in shapely.get_parts(geom):
            if part.geom_type != "Polygon" or part.is_empty:
                continue
            rings.append(np.asarray(part.exterior.coords))
            rings.extend(np.asarray(hole.coords) for hole in part.interiors)
        return self.add_rings(rings, **attrs)

    def add_polyline(self, points: np.ndarray, **attrs: object) -> SvgDocument:
        """Add an open polyline.

        Defaults: ``fill="none"``, ``stroke="black"``, ``stroke_width=0.5``.

        Parameters
        ----------
        points : ndarray (n, 2)
            The vertices; fewer than two draw nothing.
        **attrs : object
            SVG presentation attributes; an underscore becomes a hyphen, None leaves the attribute out.

        Returns
        -------
        SvgDocument
            This document, for chaining.
        """
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(pts) >= 2:
            merged: dict[str, object] = {"fill": "none", "stroke": "black", "stroke_width": 0.5}
            merged.update(attrs)
            self._elements.append(f'<polyline points="{_points_text(pts)}"{_attrs(merged)}/>')
        return self

    def add_polylines(self, polylines: Iterable[np.ndarray], **attrs: object) -> SvgDocument:
        """Add several open polylines with the same style, as one ``<path>`` (compact for many skeleton edges).

        Parameters
        ----------
        polylines : iterable of ndarray (n, 2)
            The polylines; those with fewer than two points are left out.
        **attrs : object
            SVG presentation attributes; an underscore becomes a hyphen, None leaves the attribute out.

        Returns
        -------
        SvgDocument
            This document, for chaining.
        """
        parts = []
        for line in polylines:
            pts = np.asarray(line, dtype=float).reshape(-1, 2)
            if len(pts) >= 2:
                parts.append("M" + " L".join(f"{_num(x)},{_num(y)}" for x, y in pts))
        if parts:
            merged: dict[str, object] = {"fill": "none", "stroke": "black", "stroke_width": 0.5}
            merged.update(attrs)
            self._elements.append(f'<path d="{" ".join(parts)}"{_attrs(merged)}/>')
        return self

    def add_circles(
        self, centres: np.ndarray, radii: np.ndarray | float, **attrs: object
    ) -> SvgDocument:
        """Add circles, in one ``<g>``.

        Defaults: ``fill="none"``, ``stroke="black"``, ``stroke_width=0.25``.

        Parameters
        ----------
        centres : ndarray (n, 2)
            The centres.
        radii : ndarray (n,) or float
            The radii, or one radius for all.
        **attrs : object
            SVG presentation attributes; an underscore becomes a hyphen, None leaves the attribute out.

        Returns
        -------
        SvgDocument
            This document, for chaining.
        """
        pts = np.asarray(centres, dtype=float).reshape(-1, 2)
        rs = np.broadcast_to(np.asarray(radii, dtype=float), (len(pts),))
        if len(pts):
            merged: dict[str, object] = {"fill": "none", "stroke": "black", "stroke_width": 0.25}
            merged.update(attrs)
            circles = "".join(
                f'<circle cx="{_num(x)}" cy="{_num(y)}" r="{_num(r)}"/>' for (x, y), r in zip(pts, rs, strict=True)
            )
            self._elements.append(f"<g{_attrs(merged)}>{circles}</g>")
        return self

    def add_raster(self, rgba: np.ndarray, **attrs: object) -> SvgDocument:
        """Add a picture embedded as a PNG, pixel (row r, column c) centred at (c, r), drawn without smoothing.

        Parameters
        ----------
        rgba : ndarray (H, W, 4) or (H, W, 3) uint8
            The picture.
        **attrs : object
            SVG presentation attributes; an underscore becomes a hyphen, None leaves the attribute out.

        Returns
        -------
        SvgDocument
            This document, for chaining.
        """
        from PIL import Image

        arr = np.ascontiguousarray(np.asarray(rgba, dtype=np.uint8))
        buf = io.BytesIO()
        Image.fromarray(arr).save(buf, format="PNG")
        data = base64.b64encode(buf.getvalue()).decode("ascii")
        h, w = arr.shape[:2]
        merged: dict[str, object] = {"image_rendering": "pixelated", "preserveAspectRatio": "none"}
        merged.update(attrs)
        self._elements.append(
            f'<image x="-0.5" y="-0.5" width="{w}" height="{h}" href="data:image/png;base64,{data}"'
            f"{_attrs(merged)}/>"
        )
        return self

    def add_text(self, x: float, y: float, text: str, **attrs: object) -> SvgDocument:
        """Add a text label with its baseline starting at (x, y).

        Defaults: ``font_size=10``, ``font_family="sans-serif"``.

        Parameters
        ----------
        x, y : float
            The start of the baseline, in pixels.
        text : str
            The label (escaped for XML).
        **attrs : object
            SVG presentation attributes; an underscore becomes a hyphen, None leaves the attribute out.

        Returns
        -------
        SvgDocument
            This document, for chaining.
        """
        merged: dict[str, object] = {"font_size": 10, "font_family": "sans-serif"}
        merged.update(attrs)
        self._elements.append(f'<text x="{_num(x)}" y="{_num(y)}"{_attrs(merged)}>{escape(text)}</text>')
        return self

    def to_string(self) -> str:
        """The whole SVG document as text.

        Returns
        -------
        str
            The XML, with a declaration and a trailing newline.
        """
        head = (
            '<?xml version="1.0" encoding="UTF-8"?>\n'
            f'<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" '
            f'width="{self.width}" height="{self.height}" viewBox="-0.5 -0.5 {self.width} {self.height}">\n'
        )
        return head + "".join(e + "\n" for e in self._elements) + "</svg>\n"

    def write(self, path: str | os.PathLike[str]) -> Path:
        """Write the document to ``path`` atomically.

        Parameters
        ----------
        path : str or os.PathLike
            The SVG file.

        Returns
        -------
        Path
            ``path`` as a :class:`~pathlib.Path`.

        Raises
        ------
        MedialEditError
            When the file cannot be written.
        """
        return write_text_atomic(path, self.to_string())


def rings_svg(width: int, height: int, rings: Sequence[np.ndarray], **attrs: object) -> str:
    """An SVG of one set of rings on a white background (a shortcut of :class:`SvgDocument`).

    Parameters
    ----------
    width, height : int
        The image size in pixels.
    rings : sequence of ndarray (n, 2)
        The rings, as :meth:`SvgDocument.add_rings` takes them.
    **attrs : object
        Presentation attributes of the rings' path.

    Returns
    -------
    str
        The SVG document as text.
    """
    return SvgDocument(width, height, background="white").add_rings(rings, **attrs).to_string()
