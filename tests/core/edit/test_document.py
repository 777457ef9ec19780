"""The edit document: construction, rotations, refusals, exact undo/redo, sessions, and a long random run."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import shapely
from PIL import Image
from skimage import data

from medialedit.core.deform import Cut
from medialedit.core.edit import SESSION_VERSION, EditDocument, Rotation
from medialedit.core.errors import DeformationError, MedialEditError, SessionError, SkeletonError
from medialedit.core.raster import MaskOptions, trace_boundary

TEE = [(20, 20), (100, 20), (100, 50), (180, 50), (180, 70), (100, 70), (100, 100), (20, 100)]


def wkb(geom) -> bytes:
    return shapely.to_wkb(geom)


def iou(a, b) -> float:
    return a.intersection(b).area / a.union(b).area


@pytest.fixture(scope="module")
def horse_png(tmp_path_factory):
    """skimage's horse as a PNG file (black horse on white)."""
    path = tmp_path_factory.mktemp("horse") / "horse.png"
    Image.fromarray(data.horse().astype(np.uint8) * 255).save(path)
    return path


def ring_png(path):
    """A thick square ring (a figure with one hole), black on white."""
    img = np.full((120, 120), 255, np.uint8)
    img[10:110, 10:110] = 0
    img[35:85, 35:85] = 255
    Image.fromarray(img).save(path)
    return path


# ------------------------------------------------------------------------------------------ construction


def test_from_polygon_gives_a_canvas_and_a_skeleton():
    doc = EditDocument.from_polygon(TEE)
    w, h = doc.size
    minx, miny, maxx, maxy = doc.figure.bounds
    assert w >= maxx + 1 and h >= maxy + 1 and w >= 256 and h >= 256
    assert doc.figure.area == pytest.approx(80 * 80 + 80 * 20)
    assert doc.source is None and np.array_equal(doc.drawn, np.asarray(TEE, float))
    assert doc.skeleton.figure.equals(doc.figure)
    assert doc.operations == () and not doc.can_undo and not doc.can_redo
    assert EditDocument.from_polygon(TEE, size=(500, 400)).size == (500, 400)


def test_from_image_masks_and_traces(horse_png):
    doc = EditDocument.from_image(horse_png)
    mask = ~data.horse().astype(bool)
    assert doc.size == (400, 328)
    assert np.array_equal(doc.mask, mask)
    assert doc.figure.is_valid
    assert wkb(doc.figure) == wkb(trace_boundary(mask).figure)
    ys, xs = np.nonzero(mask)
    assert shapely.intersects_xy(doc.figure, xs, ys).all()  # every figure pixel centre is in the figure
    assert doc.mask_options == MaskOptions()


# ---------------------------------------------------------------------------------------------- editing


def test_apply_turns_the_arm_and_records_it():
    doc = EditDocument.from_polygon(TEE)
    doc.apply(Rotation(140, 60, 175, 60, 90))
    # the arm beyond x = 140 now points up the screen from (140, 60): its tip is near (140, 20)
    assert doc.figure.covers(shapely.Point(140, 22)) and not doc.figure.covers(shapely.Point(175, 60))
    assert doc.operations == (Rotation(140, 60, 175, 60, 90),)
    assert doc.can_undo and not doc.can_redo
    doc.skeleton.check()
    assert doc.skeleton.figure.hausdorff_distance(doc.figure) < 1e-3  # the skeleton snaps to 1/1024 px


def test_preview_is_the_cut_that_apply_uses():
    doc = EditDocument.from_polygon(TEE)
    before = doc.figure
    cut = doc.begin_preview(140, 60, 175, 60)
    assert isinstance(cut, Cut) and doc.figure is before and doc.operations == ()
    preview = cut.figure_at(35.0)
    doc.apply(Rotation(140, 60, 175, 60, 35.0))
    assert iou(preview, doc.figure) >= 0.9999


@pytest.mark.parametrize(
    "rotation, error, words",
    [
        (dict(x=250, y=250, tx=175, ty=60, angle=30), SkeletonError, "no skeleton near"),
        (dict(x=140, y=60, tx=175, ty=60, angle=float("nan")), DeformationError, "finite"),
        (dict(x=140, y=60, tx=175, ty=60, angle=float("inf")), DeformationError, "finite"),
        (dict(x=float("nan"), y=60, tx=175, ty=60, angle=10), DeformationError, "finite"),
        (dict(x=140, y=60, tx=175, ty=60, angle="ten"), DeformationError, "number"),
    ],
)
def test_refusals_leave_the_document_as_it_was(rotation, error, words):
    doc = EditDocument.from_polygon(TEE)
    doc.apply(Rotation(140, 60, 175, 60, 20))
    doc.undo()
    figure, skeleton = doc.figure, doc.skeleton
    with pytest.raises(error, match=words):
        doc.apply(Rotation(**rotation))
    assert doc.figure is figure and doc.skeleton is skeleton
    assert doc.operations == () and doc.can_redo  # the redo history survives a refusal too


def test_loop_refusal_through_the_document(tmp_path):
    doc = EditDocument.from_image(ring_png(tmp_path / "ring.png"))
    assert doc.skeleton.cycle_count() == 1
    figure = doc.figure
    with pytest.raises(DeformationError, match="loop .*hole"):
        doc.apply(Rotation(60, 22, 95, 22, 20))
    assert doc.figure is figure and doc.operations == ()


def test_undo_redo_to_any_depth_restore_the_exact_states():
    doc = EditDocument.from_polygon(TEE)
    states = [(doc.figure, doc.skeleton)]
    for angle in (20.0, -35.0, 50.0):
        doc.apply(Rotation(140, 60, 175 if angle == 20.0 else 160, 60, angle))
        states.append((doc.figure, doc.skeleton))
    blobs = [wkb(f) for f, _ in states]
    assert doc.figure is states[3][0]
    for depth in (2, 1, 0):
        doc.undo()
        assert doc.figure is states[depth][0] and doc.skeleton is states[depth][1]
        assert wkb(doc.figure) == blobs[depth]
        assert len(doc.operations) == depth
    doc.undo()  # no-op at the start
    assert wkb(doc.figure) == blobs[0] and not doc.can_undo
    for depth in range(1, 4):
        doc.redo()
        assert wkb(doc.figure) == blobs[depth] and doc.skeleton is states[depth][1]
    doc.redo()  # no-op at the end
    assert len(doc.operations) == 3 and not doc.can_redo
    # a new rotation after undoing drops the redo history
    doc.undo()
    doc.undo()
    doc.apply(Rotation(140, 60, 175, 60, 10.0))
    assert len(doc.operations) == 2 and not doc.can_redo


# --------------------------------------------------------------------------------------------- sessions


def test_session_round_trip_from_an_image(horse_png, tmp_path):
    doc = EditDocument.from_image(horse_png)
    doc.apply(Rotation(268, 164, 269, 250, 30))
    doc.apply(Rotation(288, 84, 335, 45, -35))
    path = tmp_path / "s.json"
    doc.save_session(path)
    saved = json.loads(path.read_text())
    assert saved["version"] == SESSION_VERSION and len(saved["operations"]) == 2
    assert len(saved["source"]["sha256"]) == 64
    loaded = EditDocument.load_session(path)
    assert loaded.operations == doc.operations
    assert wkb(loaded.figure) == wkb(doc.figure)
    assert loaded.figure.equals_exact(doc.figure, 0.0)


def test_session_keeps_the_mask_options(tmp_path):
    """A session made with non-default threshold, invert and min_speck reloads the same mask and figure: each
    option changes the mask of this image, so a session that dropped any of them would reload another one."""
    import dataclasses

    img = np.full((120, 120), 255, np.uint8)
    img[20:80, 20:60] = 0  # a black block with a 2 x 2 white pinhole
    img[40:42, 40:42] = 255
    img[20:80, 70:100] = 150  # a grey block: figure or not depending on the threshold
    img[100:102, 100:102] = 0  # a 2 x 2 black speck
    png = tmp_path / "options.png"
    Image.fromarray(img, mode="L").save(png)
    options = MaskOptions(threshold=0.7, invert=True, min_speck=10)
    doc = EditDocument.from_image(png, options)
    for name in ("threshold", "invert", "min_speck"):
        default = dataclasses.replace(options, **{name: getattr(MaskOptions(), name)})
        assert not np.array_equal(EditDocument.from_image(png, default).mask, doc.mask), name
    path = tmp_path / "options.json"
    doc.save_session(path)
    saved = json.loads(path.read_text())["mask_options"]
    assert (saved["threshold"], saved["invert"], saved["min_speck"]) == (0.7, True, 10)
    loaded = EditDocument.load_session(path)
    assert loaded.mask_options == options
    assert np.array_equal(loaded.mask, doc.mask)
    assert wkb(loaded.figure) == wkb(doc.figure)


def test_session_keeps_only_the_applied_operations_and_the_drawn_polygon(tmp_path):
    doc = EditDocument.from_polygon(TEE, size=(300, 200))
    doc.apply(Rotation(140, 60, 175, 60, 30))
    doc.apply(Rotation(60, 60, 30, 30, -10))
    doc.undo()
    path = tmp_path / "drawn.json"
    doc.save_session(path)
    loaded = EditDocument.load_session(path)
    assert loaded.size == (300, 200) and loaded.source is None
    assert np.array_equal(loaded.drawn, doc.drawn)
    assert loaded.operations == doc.operations
    assert wkb(loaded.figure) == wkb(doc.figure)


def test_session_finds_a_moved_folder(horse_png, tmp_path):
    folder = tmp_path / "project"
    folder.mkdir()
    image = folder / "horse.png"
    image.write_bytes(horse_png.read_bytes())
    doc = EditDocument.from_image(image)
    doc.apply(Rotation(268, 164, 269, 250, 30))
    doc.save_session(folder / "s.json")
    moved = tmp_path / "moved"
    folder.rename(moved)
    loaded = EditDocument.load_session(moved / "s.json")
    assert wkb(loaded.figure) == wkb(doc.figure)


def _write(path, data):
    path.write_text(json.dumps(data) if not isinstance(data, str) else data)
    return path


@pytest.fixture()
def good_session(horse_png, tmp_path):
    doc = EditDocument.from_image(horse_png)
    doc.apply(Rotation(268, 164, 269, 250, 30))
    path = tmp_path / "good.json"
    doc.save_session(path)
    return json.loads(path.read_text())


@pytest.mark.parametrize(
    "change, words",
    [
        (lambda d: d.update(version=SESSION_VERSION + 1), "newer"),
        (lambda d: d.update(version="one"), "format version"),
        (lambda d: d.update(format="something else"), "not a medialedit session"),
        (lambda d: d.update(operations="none"), "operations"),
        (lambda d: d["operations"].append({"x": 1}), "operation 2 is broken"),
        (lambda d: d["operations"].append({"x": 1, "y": 2, "tx": 3, "ty": 4, "angle": "x"}), "non-numeric"),
        (lambda d: d["operations"].append({"x": 1, "y": 1, "tx": 3, "ty": 4, "angle": 5}), "cannot be replayed"),
        (lambda d: d["source"].update(sha256="0" * 64), "changed"),
        (lambda d: d["source"].update(path="/nowhere/x.png", relative="nowhere/x.png"), "missing"),
        (lambda d: d.update(mask_options={"colour": 3}), "mask options"),
        (lambda d: d.update(mask_options={"threshold": 7.0}), "mask options"),
        (lambda d: d.update(source=None), "neither"),
    ],
)
def test_bad_sessions_are_refused(good_session, tmp_path, change, words):
    change(good_session)
    path = _write(tmp_path / "bad.json", good_session)
    with pytest.raises(SessionError, match=words):
        EditDocument.load_session(path)


@pytest.mark.parametrize(
    "drawn, size, words",
    [
        ([["a", "b"], [1, 2], [3, 4]], [300, 200], "numeric"),
        ([[0, 0], [1, 1]], [300, 200], "three"),
        (7, [300, 200], "points"),
        ([[0, 0], [50, 0], [0, 50]], "big", "canvas size"),
    ],
)
def test_bad_drawn_sessions_are_refused(tmp_path, drawn, size, words):
    data = {"format": "medialedit-session", "version": 1, "size": size, "source": None, "mask_options": None,
            "drawn": drawn, "operations": []}
    with pytest.raises(SessionError, match=words):
        EditDocument.load_session(_write(tmp_path / "bad.json", data))


@pytest.mark.parametrize("text", ["", "{", "[1, 2]", "\xff\xfe"])
def test_broken_session_files_are_refused(tmp_path, text):
    path = tmp_path / "broken.json"
    path.write_bytes(text.encode("latin-1"))
    with pytest.raises(SessionError):
        EditDocument.load_session(path)
    with pytest.raises(SessionError, match="cannot read"):
        EditDocument.load_session(tmp_path / "absent.json")


def test_session_write_is_atomic(tmp_path):
    doc = EditDocument.from_polygon(TEE)
    path = tmp_path / "s.json"
    path.write_text("earlier")
    with pytest.raises(MedialEditError):
        doc.save_session(tmp_path / "no" / "such" / "folder.json")
    doc.save_session(path)
    assert json.loads(path.read_text())["format"] == "medialedit-session"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.json"]  # no temporary file left


# ------------------------------------------------------------------------------------ a long random run


@pytest.mark.slow
@pytest.mark.soak
@pytest.mark.parametrize("seeds", [(20261213, 1, 2)])
def test_two_hundred_random_rotations_on_the_horse(horse_png, seeds):
    """200 rotations at random joints (radius >= 3 px), towards random skeleton points, by random angles in
    [-60, 60] degrees, from each of three seeds. Allowed refusals: a joint on a loop around a hole (the overlaps
    make holes), which must leave the document as it was. The run is chaotic (a change of a hundredth of a pixel
    anywhere sends it down another path), so the bound of fewer than 100 refusals in 200 holds for the mean over
    the seeds, not for each seed alone. About 2 s a seed."""
    refused = [_random_run_on_the_horse(horse_png, seed) for seed in seeds]
    assert sum(refused) < 100 * len(seeds), refused


def _random_run_on_the_horse(horse_png, seed: int) -> int:
    doc = EditDocument.from_image(horse_png)
    first = wkb(doc.figure)
    rng = np.random.default_rng(seed)
    refused = 0
    for _ in range(200):
        pts = doc.skeleton.points
        j = rng.choice(np.flatnonzero(pts[:, 2] >= 3.0))
        k = rng.integers(len(pts))
        rotation = Rotation(pts[j, 0], pts[j, 1], pts[k, 0], pts[k, 1], float(rng.uniform(-60, 60)))
        before, ops = doc.figure, doc.operations
        try:
            doc.apply(rotation)
        except DeformationError as err:
            assert "loop" in str(err), str(err)
            assert doc.figure is before and doc.operations == ops
            refused += 1
            continue
        assert doc.figure.is_valid and not doc.figure.is_empty
        assert math.isfinite(doc.figure.area)
    doc.skeleton.check()
    assert doc.skeleton.cycle_count() == sum(len(p.interiors) for p in shapely.get_parts(doc.figure))
    while doc.can_undo:
        doc.undo()
    assert wkb(doc.figure) == first
    return refused


def test_a_rotation_that_merges_components_stays_consistent(tmp_path):
    img = np.full((160, 240), 255, np.uint8)
    img[20:101, 20:101] = 0  # body
    img[50:71, 100:181] = 0  # arm along y = 60
    img[110:150, 120:200] = 0  # a separate block below the arm's reach
    Image.fromarray(img).save(tmp_path / "two.png")
    doc = EditDocument.from_image(tmp_path / "two.png")
    assert len(shapely.get_parts(doc.figure)) == 2
    assert len(set(doc.skeleton.components().tolist())) == 2
    doc.apply(Rotation(130, 60, 175, 60, -70))  # swing the arm down onto the block
    assert doc.figure.geom_type == "Polygon" and doc.figure.is_valid
    doc.skeleton.check()
    assert len(set(doc.skeleton.components().tolist())) == 1
    assert doc.skeleton.cycle_count() == len(doc.figure.interiors)
    doc.undo()
    assert len(shapely.get_parts(doc.figure)) == 2
