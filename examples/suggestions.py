"""Read the suggested joints out of ``examples/README.md``.

Each example has a section headed ``## name.png``; every ``--rotate X,Y,TX,TY,DEG`` in that section is one
suggested rotation: the joint (X, Y) on the skeleton, a point (TX, TY) on the limb to turn, and the angle in
degrees (counter-clockwise on screen). Coordinates are pixels, x = column, y = row.
"""

from __future__ import annotations

import re
from pathlib import Path

README = Path(__file__).resolve().parent / "README.md"
_NUMBER = r"(-?\d+(?:\.\d+)?)"
_ROTATE = re.compile(r"--rotate\s+" + ",".join([_NUMBER] * 5))
_SECTION = re.compile(r"^##\s+`?([\w.-]+\.png)`?\s*$", re.MULTILINE)


def read_suggestions(path: str | Path = README) -> dict[str, list[tuple[float, float, float, float, float]]]:
    """Map each example's file name to its suggested rotations ``(x, y, tx, ty, angle)``, in README order."""
    text = Path(path).read_text(encoding="utf-8")
    heads = list(_SECTION.finditer(text))
    out: dict[str, list[tuple[float, float, float, float, float]]] = {}
    for head, nxt in zip(heads, [*heads[1:], None], strict=True):
        body = text[head.end():nxt.start() if nxt else len(text)]
        out[head.group(1)] = [tuple(float(v) for v in m.groups()) for m in _ROTATE.finditer(body)]
    return out
