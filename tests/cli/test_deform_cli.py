"""``medialedit deform`` and ``medialedit replay``: outputs, sessions, and every refusal as exit status 2
with one line on stderr."""

from __future__ import annotations

import json

import numpy as np
import pytest
import shapely
from PIL import Image
from skimage import data

from medialedit.cli import main
from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.output import render


@pytest.fixture(scope="module")
def images(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cli")
    horse = folder / "horse.png"
    Image.fromarray(data.horse().astype(np.uint8) * 255).save(horse)
    ring = folder / "ring.png"
    img = np.full((120, 120), 255, np.uint8)
    img[10:110, 10:110] = 0
    img[35:85, 35:85] = 255
    Image.fromarray(img).save(ring)
    return horse, ring


def run(capsys, *argv):
    status = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


def test_deform_writes_every_output(images, tmp_path, capsys):
    horse, _ = images
    out = tmp_path / "out.png"
    status, stdout, err = run(
        capsys, "deform", horse, "--rotate", "268,164,269,250,30", "--rotate", "288,84,335,45,-35", "-o", out,
        "--svg", tmp_path / "o.svg", "--json", tmp_path / "o.json", "--session", tmp_path / "s.json",
    )
    assert status == 0, err
    assert "rotations: 2" in stdout
    api = EditDocument.from_image(horse)
    api.apply(Rotation(268, 164, 269, 250, 30))
    api.apply(Rotation(288, 84, 335, 45, -35))
    with Image.open(out) as im:
        assert np.array_equal(np.asarray(im.convert("RGBA")), render(api))
    assert (tmp_path / "o.svg").read_text().startswith("<?xml")
    doc = json.loads((tmp_path / "o.json").read_text())
    assert len(doc["skeleton"]["edges"]) == len(api.skeleton.edge_nodes)
    session = json.loads((tmp_path / "s.json").read_text())
    assert [op["angle"] for op in session["operations"]] == [30.0, -35.0]


def test_replay_gives_the_same_result(images, tmp_path, capsys):
    horse, _ = images
    first, second = tmp_path / "a.png", tmp_path / "b.png"
    status, _, err = run(capsys, "deform", horse, "--rotate", "268,164,269,250,30", "-o", first,
                         "--session", tmp_path / "s.json")
    assert status == 0, err
    status, stdout, err = run(capsys, "replay", tmp_path / "s.json", "-o", second, "--gif", tmp_path / "a.gif")
    assert status == 0, err
    assert "rotations: 1" in stdout
    assert first.read_bytes() == second.read_bytes()
    loaded = EditDocument.load_session(tmp_path / "s.json")
    api = EditDocument.from_image(horse)
    api.apply(Rotation(268, 164, 269, 250, 30))
    assert shapely.to_wkb(loaded.figure) == shapely.to_wkb(api.figure)


@pytest.mark.parametrize(
    "rotate, words",
    [
        ("1,1,2,2,30", "no skeleton near"),
        ("268,164,269,250", "five numbers"),
        ("268,164,269,250,abc", "five numbers"),
        ("268,164,269,250,nan", "finite"),
        ("268,164,269,250,inf", "finite"),
    ],
)
def test_deform_refusals(images, tmp_path, capsys, rotate, words):
    horse, _ = images
    out = tmp_path / "x.png"
    status, _, err = run(capsys, "deform", horse, f"--rotate={rotate}", "-o", out)
    assert status == 2
    assert err.count("\n") == 1 and words in err and "Traceback" not in err
    assert not out.exists()


def test_deform_refuses_a_joint_on_a_loop(images, tmp_path, capsys):
    _, ring = images
    status, _, err = run(capsys, "deform", ring, "--rotate", "60,22,95,22,20", "-o", tmp_path / "x.png")
    assert status == 2 and err.count("\n") == 1 and "loop" in err and "hole" in err


def test_deform_needs_a_rotation_and_a_readable_image(images, tmp_path, capsys):
    horse, _ = images
    status, _, err = run(capsys, "deform", horse, "-o", tmp_path / "x.png")
    assert status == 2 and "--rotate" in err and err.count("\n") == 1
    (tmp_path / "bad.png").write_bytes(b"not an image")
    status, _, err = run(capsys, "deform", tmp_path / "bad.png", "--rotate", "1,1,1,1,1", "-o", tmp_path / "x.png")
    assert status == 2 and err.count("\n") == 1


def test_replay_refusals(images, tmp_path, capsys):
    horse, _ = images
    (tmp_path / "broken.json").write_text("{not json")
    status, _, err = run(capsys, "replay", tmp_path / "broken.json", "-o", tmp_path / "x.png")
    assert status == 2 and err.count("\n") == 1 and "JSON" in err
    doc = EditDocument.from_image(horse)
    doc.save_session(tmp_path / "s.json")
    data_ = json.loads((tmp_path / "s.json").read_text())
    data_["version"] = 99
    (tmp_path / "newer.json").write_text(json.dumps(data_))
    status, _, err = run(capsys, "replay", tmp_path / "newer.json", "-o", tmp_path / "x.png")
    assert status == 2 and "newer" in err and err.count("\n") == 1
    status, _, err = run(capsys, "replay", tmp_path / "absent.json", "-o", tmp_path / "x.png")
    assert status == 2 and err.count("\n") == 1
    assert not (tmp_path / "x.png").exists()
