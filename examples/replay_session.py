"""Save an editing session of two rotations, load it back, replay it and export the result as a PNG.

    python examples/replay_session.py                     # the horse: forelegs, then head; out/replayed.png
    python examples/replay_session.py examples/dog.png -o out/dog.png --session out/dog.session.json

Without ``--rotate`` the first two suggested joints of that example in ``examples/README.md`` are used.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from medialedit.core import EditDocument, MedialEditError, Rotation, export_png

HERE = Path(__file__).resolve().parent

# sibling modules in examples/ (the script's folder is on sys.path when run as a script)
from bend_limb import parse_rotation  # noqa: E402
from suggestions import read_suggestions  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    """Apply the rotations, save the session, load it into a fresh document, export; print what was done."""
    parser = argparse.ArgumentParser(description="Save a session of rotations, load it back and export it.")
    parser.add_argument("image", nargs="?", default=str(HERE / "horse.png"), help="image (default: the horse)")
    parser.add_argument("--rotate", type=parse_rotation, action="append", metavar="X,Y,TX,TY,DEG",
                        help="a rotation; repeat for more (default: the example's first two suggestions)")
    parser.add_argument("--session", default=None, help="session file (default: beside the output, .json)")
    parser.add_argument("-o", "--output", default="out/replayed.png", help="PNG (default: out/replayed.png)")
    args = parser.parse_args(argv)

    image = Path(args.image)
    rotations = args.rotate or [Rotation(*r) for r in read_suggestions().get(image.name, [])[:2]]
    if not rotations:
        parser.error(f"no suggested joints for {image.name}: give --rotate")
    output = Path(args.output)
    session = Path(args.session) if args.session else output.with_suffix(".session.json")
    output.parent.mkdir(parents=True, exist_ok=True)
    session.parent.mkdir(parents=True, exist_ok=True)
    try:
        doc = EditDocument.from_image(str(image))
        for r in rotations:
            doc.apply(r)
            print(f"applied: joint ({r.x:g}, {r.y:g}), limb towards ({r.tx:g}, {r.ty:g}), {r.angle:g} degrees")
        doc.save_session(str(session))
        print(f"saved the session of {len(doc.operations)} rotations to {session}")

        loaded = EditDocument.load_session(str(session))
        if loaded.operations != doc.operations:
            print("replay_session: the loaded session holds other rotations than were saved", file=sys.stderr)
            return 1
        # the replayed figure must be the one built while editing (same input, same operations)
        mismatch = loaded.figure.symmetric_difference(doc.figure).area
        print(f"loaded it back: {len(loaded.operations)} rotations replayed, "
              f"figure differs from the edited one by {mismatch:.3g} px^2")
        export_png(loaded, str(output))
    except MedialEditError as err:
        print(f"replay_session: {err}", file=sys.stderr)
        return 2
    print(f"wrote {output}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
