"""Bend one limb of an example image with the Python API and export the result as a PNG.

    python examples/bend_limb.py                                  # the horse's forelegs, into out/bent.png
    python examples/bend_limb.py examples/hand.png --rotate 115,332,77,293,-25 -o out/thumb.png

Without ``--rotate`` the first suggested joint of that example in ``examples/README.md`` is used.
Coordinates are pixels (x = column, y = row); the angle is in degrees, counter-clockwise on screen.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from medialedit.core import EditDocument, MedialEditError, Rotation, export_png

HERE = Path(__file__).resolve().parent

# sibling modules in examples/ (the script's folder is on sys.path when run as a script)
from suggestions import read_suggestions  # noqa: E402


def parse_rotation(text: str) -> Rotation:
    """``X,Y,TX,TY,DEG`` -> :class:`Rotation`."""
    try:
        x, y, tx, ty, angle = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y,TX,TY,DEG (five numbers), got {text!r}") from None
    return Rotation(x, y, tx, ty, angle)


def default_rotation(image: Path) -> Rotation:
    """The first suggested rotation of a bundled example."""
    found = read_suggestions().get(image.name)
    if not found:
        raise SystemExit(f"no suggested joint for {image.name} in {HERE / 'README.md'}: give --rotate")
    return Rotation(*found[0])


def main(argv: list[str] | None = None) -> int:
    """Open the image, apply one rotation, export a PNG; print what was done."""
    parser = argparse.ArgumentParser(description="Bend one limb of an image and export a PNG.")
    parser.add_argument("image", nargs="?", default=str(HERE / "horse.png"), help="image (default: the horse)")
    parser.add_argument("--rotate", type=parse_rotation, metavar="X,Y,TX,TY,DEG",
                        help="joint, point on the limb, angle (default: the example's suggestion)")
    parser.add_argument("-o", "--output", default="out/bent.png", help="PNG to write (default: out/bent.png)")
    args = parser.parse_args(argv)

    image = Path(args.image)
    rotation = args.rotate or default_rotation(image)
    output = Path(args.output)
    output.parent.mkdir(parents=True, exist_ok=True)
    try:
        doc = EditDocument.from_image(str(image))
        doc.apply(rotation)
        export_png(doc, str(output))
    except MedialEditError as err:
        print(f"bend_limb: {err}", file=sys.stderr)
        return 2
    width, height = doc.size
    print(f"opened {image} ({width} x {height})")
    print(f"turned the limb at ({rotation.x:g}, {rotation.y:g}) towards ({rotation.tx:g}, {rotation.ty:g}) "
          f"by {rotation.angle:g} degrees")
    print(f"wrote {output}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
