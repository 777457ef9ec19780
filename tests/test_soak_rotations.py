"""Soak: 500 random rotations in a row on three examples, the skeleton checks at the end, then undo to the start.

Refusals (a joint on a loop, a cut the geometry does not allow) are part of the game: each must leave the
document exactly as it was. ``MEDIALEDIT_SOAK`` sets the number of rotations (default 500).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.errors import MedialEditError

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
ROTATIONS = int(os.environ.get("MEDIALEDIT_SOAK", "500"))


def _random_rotation(doc: EditDocument, rng: np.random.Generator) -> Rotation:
    pts = doc.skeleton.points
    inner = pts[pts[:, 2] > 2.0]
    joint = inner[rng.integers(len(inner))]
    target = pts[rng.integers(len(pts))]
    return Rotation(float(joint[0]), float(joint[1]), float(target[0]), float(target[1]), float(rng.uniform(-60, 60)))


@pytest.mark.parametrize("name", ["horse.png", "hand.png", "scissors.png"])
def test_many_random_rotations_then_undo_everything(name):
    doc = EditDocument.from_image(EXAMPLES / name)
    first = doc.figure.wkb
    rng = np.random.default_rng(sum(map(ord, name)))
    applied = loops = other = 0
    for _ in range(ROTATIONS):
        rotation = _random_rotation(doc, rng)
        before = (doc.figure.wkb, len(doc.operations))
        try:
            doc.apply(rotation)
        except MedialEditError as err:
            # Random bends fold limbs into the body and make holes; joints on their loops are refused.
            loops += "loop" in str(err)
            other += "loop" not in str(err)
            assert (doc.figure.wkb, len(doc.operations)) == before
            continue
        applied += 1
        assert doc.figure.is_valid and doc.figure.area > 0
    assert other <= ROTATIONS // 20, f"{other} refusals other than loops ({applied} applied, {loops} loops)"
    # The scissors start with two rings, so more of their random joints land on loops than the animals'.
    assert applied >= ROTATIONS // 10, f"only {applied} of {ROTATIONS} random rotations applied ({loops} loops)"
    doc.skeleton.check()
    while doc.can_undo:
        doc.undo()
    assert doc.figure.wkb == first and doc.operations == ()
