"""Soak: long sessions on the hand (issue #12, "Long sessions"), sized for CI unless asked for the full run.

- Random rotations in a row (angles within +-25 degrees, random joints, random targets): the figure's vertex
  count after them is at most 2x the count after the first 50; the time per rotation over the last 50 is at
  most 1.5x its time over the first 50; the history takes at most 150 kB a step (150 MB for 1000 steps) and holds
  no more than a few skeletons; undo to the start and redo to the end give the very figures back, and the
  skeletons built again equal the first ones array for array.
- Alternating +1/-1 degree turns at one joint (net zero) keep the area within 1e-4 (relative), through the exact
  undo of :meth:`~medialedit.core.edit.document.EditDocument.apply`, and also when no turn is recognised as an
  undo (alternating, and in +1, +1, -1, -1 cycles).
- A figure with 10^5 tiny holes is traced and skeletonized within 5 s: it keeps its 1000 largest holes.

Sizes: 250 random rotations and 400 turns by default (about a minute on 2 cores); ``MEDIALEDIT_LONG=full`` runs
the issue's 1000 rotations and 2000 turns (a few minutes). Each test prints its numbers (``pytest -s``).
"""

from __future__ import annotations

import ctypes
import gc
import hashlib
import os
import time
from pathlib import Path

import numpy as np
import pytest
import shapely
from PIL import Image
from scipy import ndimage

import medialedit.core.edit.document as document_module
from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.edit.history import KEEP_SKELETONS
from medialedit.core.errors import MedialEditError
from medialedit.core.raster import trace_boundary
from medialedit.core.raster.boundary import MAX_HOLES
from medialedit.core.shape import rotate_points

pytestmark = [pytest.mark.soak, pytest.mark.slow]

HAND = Path(__file__).resolve().parents[1] / "examples" / "hand.png"
FULL = os.environ.get("MEDIALEDIT_LONG", "") == "full"
#: The random session's seed (another one: MEDIALEDIT_LONG_SEED=99).
SEED = int(os.environ.get("MEDIALEDIT_LONG_SEED", "12"))
ROTATIONS = 1000 if FULL else 250
TURNS = 2000 if FULL else 400
WINDOW = 50
#: The knuckle of the middle finger and a point on that finger (examples/README.md).
KNUCKLE, FINGER = (208.0, 215.0), (203.0, 130.0)


def _rss_mb() -> float | None:
    """The resident memory of this process after a collection (and giving freed heap back), or None."""
    gc.collect()
    try:
        ctypes.CDLL("libc.so.6").malloc_trim(0)
    except (OSError, AttributeError):
        pass
    try:
        with open("/proc/self/statm") as f:
            pages = int(f.read().split()[1])
    except OSError:
        return None
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def _digest(skeleton) -> str:
    arrays = (skeleton.points, skeleton.nodes, skeleton.edge_nodes, skeleton.piece_sites, skeleton.sites)
    return hashlib.sha256(b"".join(np.ascontiguousarray(a).tobytes() for a in arrays)).hexdigest()


def _random_rotation(doc: EditDocument, rng: np.random.Generator) -> Rotation:
    pts = doc.skeleton.points
    inner = pts[pts[:, 2] > 2.0]
    joint, target = inner[rng.integers(len(inner))], pts[rng.integers(len(pts))]
    angle = float(rng.uniform(-25.0, 25.0))
    return Rotation(float(joint[0]), float(joint[1]), float(target[0]), float(target[1]), angle)


@pytest.fixture(scope="module")
def session():
    """One long random session: the document and what was measured on the way."""
    doc = EditDocument.from_image(HAND)
    rss0 = _rss_mb()
    rng = np.random.default_rng(SEED)
    vertices, seconds, digests = [], [], []
    refused = 0
    while len(vertices) < ROTATIONS:
        rotation = _random_rotation(doc, rng)
        before = doc.figure
        start = time.process_time()
        try:
            doc.apply(rotation)
        except MedialEditError:
            assert doc.figure is before
            refused += 1
            continue
        seconds.append(time.process_time() - start)
        vertices.append(int(shapely.get_num_coordinates(doc.figure)))
        digests.append(_digest(doc.skeleton))
    doc._preview = None  # the last cut is the editor's, not the history's
    rss1 = _rss_mb()
    return {"doc": doc, "vertices": vertices, "seconds": seconds, "digests": digests, "refused": refused,
            "history_mb": None if rss0 is None or rss1 is None else rss1 - rss0}


def test_the_vertex_count_stays_bounded(session):
    v = session["vertices"]
    print(f"\nvertices: initial {shapely.get_num_coordinates(session['doc'].initial_figure)}, after {WINDOW} "
          f"{v[WINDOW - 1]}, after {len(v)} {v[-1]} (max {max(v)}); {session['refused']} refusals")
    assert v[-1] <= 2 * v[WINDOW - 1]
    assert max(v[WINDOW - 1 :]) <= 2 * v[WINDOW - 1]


def _apply_time(doc: EditDocument, k: int) -> float:
    """The CPU time of applying rotation k again on a copy of the document as it was before it."""
    twin = doc.snapshot()
    while len(twin.operations) > k:
        twin.undo()
    rotation = doc.operations[k]
    _ = twin.skeleton  # built again outside the timing when it is no longer held
    start = time.process_time()
    twin.apply(rotation)
    elapsed = time.process_time() - start
    assert twin.figure.equals_exact(doc.steps[k].figure, 0.0)  # the same result: replaying is deterministic
    return elapsed


def test_the_time_per_rotation_stays_flat(session):
    """The first and the last 50 rotations are timed again interleaved (best of two), so that the load of a
    shared machine weighs on both alike; the times taken during the run are printed beside them."""
    doc, n = session["doc"], len(session["vertices"])
    early, late = np.full(WINDOW, np.inf), np.full(WINDOW, np.inf)
    for _ in range(2):
        for i in range(WINDOW):
            early[i] = min(early[i], _apply_time(doc, i))
            late[i] = min(late[i], _apply_time(doc, n - WINDOW + i))
    ratio = late.mean() / early.mean()
    run = session["seconds"]
    print(f"\nms per rotation: first {WINDOW} {1000 * early.mean():.1f}, last {WINDOW} {1000 * late.mean():.1f} "
          f"(ratio {ratio:.2f}); during the run {1000 * np.mean(run[:WINDOW]):.1f} and "
          f"{1000 * np.mean(run[-WINDOW:]):.1f} (ratio {np.mean(run[-WINDOW:]) / np.mean(run[:WINDOW]):.2f})")
    assert ratio <= 1.5


def test_the_history_is_small(session):
    doc = session["doc"]
    steps = doc.steps
    alive = sum(1 for s in steps if s.cell._ref is not None and s.cell._ref() is not None)
    wkb = sum(len(s.figure.wkb) + len(s.cut.moving.wkb) + len(s.cut.rest.wkb) for s in steps)
    mb = session["history_mb"]
    print(f"\nhistory of {len(steps)} steps: {'?' if mb is None else f'{mb:.1f}'} MB resident, "
          f"{wkb / 2**20:.1f} MB of geometry as WKB, {alive} skeletons alive")
    assert alive <= KEEP_SKELETONS + 1
    assert wkb <= 150e3 * len(steps)
    if mb is not None:
        assert mb <= 150.0 * len(steps) / 1000


def test_undo_and_redo_stay_exact(session):
    doc = session["doc"]
    figures = [s.figure for s in doc.steps]
    n = len(figures)
    while doc.can_undo:
        doc.undo()
    assert doc.figure is doc.initial_figure and doc.operations == ()
    for k in range(n):
        doc.redo()
        assert doc.figure is figures[k]
    # skeletons that are no longer held are built again, array for array the same as the first time
    for k in (n - 1, n // 2, 0, n // 3):
        while len(doc.operations) > k + 1:
            doc.undo()
        while len(doc.operations) < k + 1:
            doc.redo()
        assert _digest(doc.skeleton) == session["digests"][k]
    while doc.can_redo:
        doc.redo()
    assert doc.figure is figures[-1]


# ------------------------------------------------------------------------------------- turns at one joint


def _turns(doc: EditDocument, signs: list[int], count: int) -> None:
    total = 0.0
    for i in range(count):
        sign = signs[i % len(signs)]
        # the target follows the finger: turned by the angle so far
        tx, ty = rotate_points(np.array([FINGER]), KNUCKLE, total)[0]
        assert doc.apply(Rotation(KNUCKLE[0], KNUCKLE[1], float(tx), float(ty), float(sign)))
        total += sign


def _drift(doc: EditDocument) -> float:
    a0 = doc.initial_figure.area
    return (doc.figure.area - a0) / a0


def test_alternating_turns_come_back_exactly():
    doc = EditDocument.from_image(HAND)
    _turns(doc, [1, -1], TURNS)
    print(f"\n{TURNS} alternating turns, each -1 an exact undo: relative area drift {_drift(doc):.2e}")
    assert abs(_drift(doc)) <= 1e-4
    assert doc.figure is doc.initial_figure and len(doc.operations) == TURNS


@pytest.mark.parametrize("signs", [[1, -1], [1, 1, -1, -1]], ids=["alternating", "pairs"])
def test_turns_that_are_not_undos_keep_the_area(signs, monkeypatch):
    """With the undo recognition switched off every turn is a real cut, rotation and union."""
    monkeypatch.setattr(document_module, "undoing_step", lambda *args: None)
    doc = EditDocument.from_image(HAND)
    _turns(doc, signs, TURNS)
    sym = doc.figure.symmetric_difference(doc.initial_figure).area
    print(f"\n{TURNS} turns {signs}, none an exact undo: relative area drift {_drift(doc):.2e}, "
          f"symmetric difference {sym:.2f} px^2, vertices {shapely.get_num_coordinates(doc.initial_figure)} -> "
          f"{shapely.get_num_coordinates(doc.figure)}")
    assert doc.figure is not doc.initial_figure
    assert abs(_drift(doc)) <= 1e-4


# ------------------------------------------------------------------------------------------ many holes


def test_a_figure_with_many_tiny_holes_keeps_the_largest(tmp_path):
    """A 1284 px square with 315^2 holes of 2 x 2 px, ten of them widened to 4 x 4: the ten and the first 990
    small ones in reading order are kept, the rest filled and counted (scipy's labels are the oracle); the whole
    document (read, mask, trace, skeleton) takes at most 5 s of CPU."""
    n = 316
    img = np.full((4 * n + 20, 4 * n + 20), 255, dtype=np.uint8)
    img[10:-10, 10:-10] = 0
    cells = 12 + 4 * np.arange(n)
    for dy in (0, 1):
        for dx in (0, 1):
            img[np.ix_(cells + dy, cells + dx)] = 255
    big = [(12 + 40 * i, 612) for i in range(10)]
    for x, y in big:
        img[y - 1 : y + 3, x - 1 : x + 3] = 255
    path = tmp_path / "holes.png"
    Image.fromarray(img).save(path)
    labels, count = ndimage.label(img == 255)
    sizes = np.delete(np.bincount(labels.ravel())[1:], labels[0, 0] - 1)  # the holes: all but the outside
    assert len(sizes) > 90_000 and sorted(sizes)[-10:] == [16] * 10
    expected_filled = int(np.sort(sizes)[::-1][MAX_HOLES:].sum())

    start = time.process_time()
    doc = EditDocument.from_image(path)
    elapsed = time.process_time() - start
    kept = [shapely.Polygon(h) for p in shapely.get_parts(doc.figure) for h in p.interiors]
    print(f"\n{len(sizes)} holes: {len(kept)} kept, {len(sizes) - len(kept)} filled ({doc.filled_pixels} px), "
          f"document in {elapsed:.2f} s of CPU")
    assert len(kept) == MAX_HOLES and doc.skeleton.cycle_count() == MAX_HOLES
    assert doc.filled_pixels == expected_filled
    assert trace_boundary(img < 128).holes_filled == len(sizes) - MAX_HOLES
    for x, y in big:  # every big hole is kept
        assert sum(h.contains(shapely.Point(x + 0.5, y + 0.5)) and h.area > 4 for h in kept) == 1
    small = [h for h in kept if h.area <= 1.0 + 1e-9]
    assert len(small) == MAX_HOLES - len(big)
    assert max(h.centroid.y for h in small) < cells[4]  # the first ones in reading order: the top rows
    assert elapsed <= 5.0
