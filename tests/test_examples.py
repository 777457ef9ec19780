"""The bundled examples: the images, their suggested joints (examples/README.md) and the two API scripts.

Oracles are independent of the code under test: the figure is recomputed straight from the pixels (dark pixels
of the binary images, pixels unlike the border colour in the colour one), holes and components by
``scipy.ndimage.label``, distances to the boundary by ``scipy.ndimage.distance_transform_edt``, the skeleton's
position by ``skimage.morphology.medial_axis``, and where a limb goes by an analytic rotation.
"""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from scipy import ndimage
from skimage.morphology import medial_axis

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
BINARY = ["horse.png", "hand.png", "person.png", "dog.png", "scissors.png", "key.png"]
COLOUR = ["lizard.png"]
HOLES = {"scissors.png": 2, "key.png": 1}  # the objects with holes; every other figure has none
ALL = BINARY + COLOUR
EIGHT = np.ones((3, 3), bool)

_NUM = r"(-?\d+(?:\.\d+)?)"
_ROTATE = re.compile(r"--rotate\s+" + ",".join([_NUM] * 5))


# ------------------------------------------------------------------------------------------------ oracles
def pixels(name: str) -> np.ndarray:
    return np.asarray(Image.open(EXAMPLES / name))


def oracle_mask(name: str) -> np.ndarray:
    """True = figure, from the pixels alone: dark in the binary images, unlike the border in the colour one."""
    a = pixels(name).astype(np.int64)
    if a.ndim == 2:
        return a < 128
    return np.abs(a - a[0, 0]).max(axis=2) > 40


def holes_of(mask: np.ndarray) -> int:
    """Background components (4-connected, as the figure is 8-connected) that do not touch the image border."""
    labels, n = ndimage.label(~mask)
    border = set(np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]])))
    return sum(1 for k in range(1, n + 1) if k not in border)


def suggestions() -> dict[str, list[tuple[float, ...]]]:
    """Parse examples/README.md here, independently of examples/suggestions.py."""
    text = (EXAMPLES / "README.md").read_text(encoding="utf-8")
    out: dict[str, list[tuple[float, ...]]] = {}
    current = None
    for line in text.splitlines():
        head = re.match(r"^##\s+`?([\w.-]+\.png)`?\s*$", line)
        if head:
            current = head.group(1)
            out[current] = []
        elif current is not None:
            out[current] += [tuple(map(float, m.groups())) for m in _ROTATE.finditer(line)]
    return out


SUGGESTED = [(name, rot) for name, rots in suggestions().items() for rot in rots]


def screen_rotate(px: float, py: float, cx: float, cy: float, angle: float) -> tuple[float, float]:
    """Rotate (px, py) about (cx, cy) by ``angle`` degrees counter-clockwise on screen (y grows downwards)."""
    t = np.radians(angle)
    dx, dy = px - cx, py - cy
    return cx + dx * np.cos(t) + dy * np.sin(t), cy - dx * np.sin(t) + dy * np.cos(t)


# ----------------------------------------------------------------------------------------------- the files
@pytest.mark.parametrize("name", ALL)
def test_example_exists_small_and_of_sensible_size(name):
    path = EXAMPLES / name
    assert path.is_file()
    assert path.stat().st_size < 300 * 1024
    with Image.open(path) as img:
        assert img.format == "PNG"
        assert 300 <= img.width <= 600 and 300 <= img.height <= 600


@pytest.mark.parametrize("name", BINARY)
def test_binary_example_is_strictly_two_valued(name):
    a = pixels(name)
    assert a.ndim == 2
    assert set(np.unique(a).tolist()) == {0, 255}


@pytest.mark.parametrize("name", ALL)
def test_figure_is_one_component_of_sensible_size_away_from_the_border(name):
    mask = oracle_mask(name)
    _, n = ndimage.label(mask, structure=EIGHT)
    assert n == 1
    assert 0.05 < mask.mean() < 0.6
    # a margin all round: the figure touches no image edge
    assert not (mask[:3].any() or mask[-3:].any() or mask[:, :3].any() or mask[:, -3:].any())


@pytest.mark.parametrize("name", ALL)
def test_holes_only_where_meant(name):
    assert holes_of(oracle_mask(name)) == HOLES.get(name, 0)


def test_colour_example_is_textured_colour_on_a_uniform_border():
    a = pixels("lizard.png")
    assert a.ndim == 3 and a.shape[2] == 3
    border = np.concatenate([a[0], a[-1], a[:, 0], a[:, -1]])
    assert (border == border[0]).all()
    inside = ndimage.binary_erosion(oracle_mask("lizard.png"), iterations=2)
    colours = np.unique(a[inside].reshape(-1, 3), axis=0)
    assert len(colours) > 200  # a texture, not a flat fill
    r, g, b = (a[inside][:, k].astype(float).mean() for k in range(3))
    assert g > r + 20 and g > b + 20  # it is green, not grey


def test_make_examples_regenerates_the_committed_images(tmp_path):
    spec = importlib.util.spec_from_file_location("make_examples", EXAMPLES / "make_examples.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.main(["--out", str(tmp_path)]) == 0
    made = sorted(p.name for p in tmp_path.glob("*.png"))
    assert made == sorted(ALL)
    for name in ALL:
        with Image.open(tmp_path / name) as new, Image.open(EXAMPLES / name) as old:
            assert new.mode == old.mode
            assert np.array_equal(np.asarray(new), np.asarray(old)), name


# ------------------------------------------------------------------------------------------ through the core
@pytest.mark.parametrize("name", ALL)
def test_example_reads_and_masks_like_the_pixels_say(name):
    image_mod = pytest.importorskip("medialedit.core.raster.image")
    img = image_mod.read_image(str(EXAMPLES / name))
    oracle = oracle_mask(name)
    assert (img.height, img.width) == oracle.shape
    assert img.is_colour == (name in COLOUR)
    mask = image_mod.figure_mask(img)
    if name in COLOUR:
        # the antialiased rim may go either way; the certain figure and certain background may not
        sure_bg = ~ndimage.binary_dilation(oracle, iterations=1) & (pixels(name) == pixels(name)[0, 0]).all(2)
        sure_fg = ndimage.binary_erosion(oracle, iterations=1)
        assert mask[sure_fg].all() and not mask[sure_bg].any()
    else:
        assert np.array_equal(mask, oracle)


@pytest.mark.parametrize("name", ALL)
def test_traced_boundary_has_one_component_and_the_holes(name):
    image_mod = pytest.importorskip("medialedit.core.raster.image")
    boundary_mod = pytest.importorskip("medialedit.core.raster.boundary")
    mask = image_mod.figure_mask(image_mod.read_image(str(EXAMPLES / name)))
    b = boundary_mod.trace_boundary(mask)
    assert b.components == 1
    assert b.holes == holes_of(mask)
    assert b.dropped_pixels == 0


# --------------------------------------------------------------------------------------- suggested joints
def test_every_example_has_a_suggested_joint():
    found = suggestions()
    assert set(found) == set(ALL)
    assert all(found[name] for name in ALL)


def test_the_scripts_read_the_same_suggestions():
    spec = importlib.util.spec_from_file_location("suggestions_mod", EXAMPLES / "suggestions.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.read_suggestions() == suggestions()


@pytest.mark.parametrize(("name", "rot"), SUGGESTED, ids=[f"{n}-{i}" for i, (n, _) in enumerate(SUGGESTED)])
def test_suggested_joint_lies_on_the_medial_axis_inside_the_figure(name, rot):
    x, y, tx, ty, angle = rot
    mask = oracle_mask(name)
    h, w = mask.shape
    assert 0 <= x < w and 0 <= y < h and 0 <= tx < w and 0 <= ty < h
    skel, dist = medial_axis(mask, return_distance=True)
    xi, yi, txi, tyi = (int(round(v)) for v in (x, y, tx, ty))
    # the joint: well inside the figure and on (within a few px of) its medial axis
    assert mask[yi, xi] and dist[yi, xi] >= 6
    sy, sx = np.nonzero(skel)
    assert np.hypot(sx - x, sy - y).min() <= 3
    # the target: inside the limb, beyond the joint's inscribed circle, so it names one side clearly
    assert mask[tyi, txi] and dist[tyi, txi] >= 5
    assert np.hypot(tx - x, ty - y) > dist[yi, xi]
    assert 0 < abs(angle) <= 90


@pytest.mark.parametrize(("name", "rot"), SUGGESTED, ids=[f"{n}-{i}" for i, (n, _) in enumerate(SUGGESTED)])
def test_suggested_rotation_works_and_moves_the_limb(name, rot):
    document = pytest.importorskip("medialedit.core.edit.document")
    x, y, tx, ty, angle = rot
    doc = document.EditDocument.from_image(str(EXAMPLES / name))
    before = doc.figure
    point = doc.skeleton.nearest_point(x, y)
    assert point.distance <= 3  # the joint is on the project's own skeleton too
    doc.apply(document.Rotation(x, y, tx, ty, angle))
    after = doc.figure
    # a rigid turn of one part plus the joint's disk: the area barely changes, the figure does
    assert after.area == pytest.approx(before.area, rel=0.08)
    assert after.symmetric_difference(before).area > 50
    # the limb went where the analytic rotation about the snapped joint sends it
    from shapely.geometry import Point

    nx, ny = screen_rotate(tx, ty, point.x, point.y, angle)
    assert after.contains(Point(nx, ny))
    # and stays on the canvas: nothing of the bent figure is cut off by the image edge
    width, height = doc.size
    minx, miny, maxx, maxy = after.bounds
    assert minx >= -0.5 and miny >= -0.5 and maxx <= width - 0.5 and maxy <= height - 0.5


# -------------------------------------------------------------------------------------------- the scripts
def _run(script: str, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(EXAMPLES / script), *args], cwd=cwd, capture_output=True,
                          text=True, timeout=300)


def test_bend_limb_script_bends_the_horse(tmp_path):
    pytest.importorskip("medialedit.core.edit.document")
    out = tmp_path / "deep" / "bent.png"
    done = _run("bend_limb.py", str(EXAMPLES / "horse.png"), "-o", str(out), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert str(out) in done.stdout
    bent = np.asarray(Image.open(out).convert("L"))
    src = pixels("horse.png")
    assert bent.shape == src.shape
    assert ((bent < 128) != (src < 128)).sum() > 200
    # the forelegs' target, turned about the joint, is now horse
    x, y, tx, ty, angle = suggestions()["horse.png"][0]
    nx, ny = screen_rotate(tx, ty, x, y, angle)
    assert bent[int(round(ny)), int(round(nx))] < 128


def test_bend_limb_script_default_output_and_explicit_rotation(tmp_path):
    pytest.importorskip("medialedit.core.edit.document")
    x, y, tx, ty, angle = suggestions()["hand.png"][0]
    done = _run("bend_limb.py", str(EXAMPLES / "hand.png"), "--rotate", f"{x:g},{y:g},{tx:g},{ty:g},{angle:g}",
                cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    bent = np.asarray(Image.open(tmp_path / "out" / "bent.png").convert("L"))
    assert ((bent < 128) != (pixels("hand.png") < 128)).sum() > 200


def test_bend_limb_script_refuses_a_joint_off_the_figure(tmp_path):
    pytest.importorskip("medialedit.core.edit.document")
    out = tmp_path / "bent.png"
    done = _run("bend_limb.py", str(EXAMPLES / "horse.png"), "--rotate", "5,5,10,10,30", "-o", str(out),
                cwd=tmp_path)
    assert done.returncode == 2
    assert "Traceback" not in done.stderr and done.stderr.strip()
    assert not out.exists()


def test_replay_session_script_matches_editing_in_process(tmp_path):
    document = pytest.importorskip("medialedit.core.edit.document")
    export = pytest.importorskip("medialedit.core.output.export")
    out = tmp_path / "replayed.png"
    session = tmp_path / "horse.session"
    done = _run("replay_session.py", str(EXAMPLES / "horse.png"), "-o", str(out), "--session", str(session),
                cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert session.is_file() and out.is_file()
    replayed = np.asarray(Image.open(out).convert("L"))
    src = pixels("horse.png")
    assert ((replayed < 128) != (src < 128)).sum() > 200
    # the same two rotations applied here, without a session, give the same picture
    doc = document.EditDocument.from_image(str(EXAMPLES / "horse.png"))
    for rot in suggestions()["horse.png"][:2]:
        doc.apply(document.Rotation(*rot))
    direct = tmp_path / "direct.png"
    export.export_png(doc, str(direct))
    assert np.array_equal(np.asarray(Image.open(direct).convert("L")), replayed)


def test_bend_limb_script_moves_the_colour_texture_with_the_limb(tmp_path):
    pytest.importorskip("medialedit.core.edit.document")
    out = tmp_path / "lizard.png"
    done = _run("bend_limb.py", str(EXAMPLES / "lizard.png"), "-o", str(out), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    src = pixels("lizard.png").astype(float)
    bent = np.asarray(Image.open(out).convert("RGB")).astype(float)
    assert bent.shape == src.shape
    assert (bent[0, 0] == src[0, 0]).all()  # the plain background stays plain
    x, y, tx, ty, angle = suggestions()["lizard.png"][0]
    nx, ny = screen_rotate(tx, ty, x, y, angle)
    yy, xx = np.mgrid[0:src.shape[0], 0:src.shape[1]]
    before = src[np.hypot(xx - tx, yy - ty) <= 4].mean(axis=0)
    after = bent[np.hypot(xx - nx, yy - ny) <= 4].mean(axis=0)
    # the leg's own green came along (not the sand colour, not a flat fill)
    assert np.abs(after - before).max() < 30
    assert np.abs(after - src[0, 0]).max() > 60


def test_a_joint_on_a_scissors_ring_is_refused_as_the_readme_says():
    document = pytest.importorskip("medialedit.core.edit.document")
    errors = pytest.importorskip("medialedit.core.errors")
    mask = oracle_mask("scissors.png")
    skel, dist = medial_axis(mask, return_distance=True)
    # a point in the middle of the upper ring's left side (the ring is about 15 px thick)
    ys, xs = np.nonzero(skel & (dist >= 6))
    pick = (xs < 80) & (ys < 110)
    assert pick.any()
    x, y = float(xs[pick][0]), float(ys[pick][0])
    doc = document.EditDocument.from_image(str(EXAMPLES / "scissors.png"))
    before = doc.figure
    with pytest.raises(errors.DeformationError):
        doc.apply(document.Rotation(x, y, x, y - 30, 20))
    assert doc.figure.equals(before) and doc.operations == ()
