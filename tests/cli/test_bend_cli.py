"""``medialedit deform --bend`` and ``--reach``: applied in the order given with ``--rotate``, one session entry
each, replayed the same, and every bad value or refusal as exit status 2 with one line on stderr."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from medialedit.cli import main
from medialedit.core.edit import Bend, EditDocument, Reach, Rotation
from medialedit.core.output import render


@pytest.fixture(scope="module")
def bar_png(tmp_path_factory):
    """A black bar 40 px wide on white: x 20..420, y 100..140."""
    path = tmp_path_factory.mktemp("bar") / "bar.png"
    img = np.full((480, 640), 255, np.uint8)
    img[100:141, 20:421] = 0
    Image.fromarray(img).save(path)
    return path


def run(capsys, *argv):
    status = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


def test_operations_apply_in_the_order_given(bar_png, tmp_path, capsys):
    out, session = tmp_path / "out.png", tmp_path / "s.json"
    status, stdout, err = run(
        capsys, "deform", bar_png, "--bend", "120,120,320,120,60", "--rotate", "60,120,20,120,10",
        "--reach", "110,120,70,120,40,200", "-o", out, "--session", session,
    )
    assert status == 0, err
    assert "rotations: 3" in stdout
    api = EditDocument.from_image(bar_png)
    api.apply(Bend(120, 120, 320, 120, 60))
    api.apply(Rotation(60, 120, 20, 120, 10))
    api.apply(Reach(110, 120, 70, 120, 40, 200))
    with Image.open(out) as im:
        assert np.array_equal(np.asarray(im.convert("RGBA")), render(api))
    kinds = [op.get("kind", "rotation") for op in json.loads(session.read_text())["operations"]]
    assert kinds == ["bend", "rotation", "reach"]
    again = tmp_path / "again.png"
    status, _, err = run(capsys, "replay", session, "-o", again, "--gif", tmp_path / "a.gif")
    assert status == 0, err
    assert again.read_bytes() == out.read_bytes()
    with Image.open(tmp_path / "a.gif") as gif:
        assert gif.n_frames > 3


def test_bend_takes_a_number_of_links(bar_png, tmp_path, capsys):
    session = tmp_path / "s.json"
    status, _, err = run(capsys, "deform", bar_png, "--bend", "120,120,320,120,90,12", "-o", tmp_path / "o.png",
                         "--session", session)
    assert status == 0, err
    assert json.loads(session.read_text())["operations"][0]["k"] == 12


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--bend", "120,120,320"], "--bend wants X,Y,EX,EY,DEG[,K]"),
        (["--bend", "120,120,320,120,nan"], "finite"),
        (["--bend", "120,120,320,120,30,2.5"], "whole number of links"),
        (["--bend", "120,120,320,120,400"], "at most 360"),
        (["--reach", "1,2,3,4,5"], "--reach wants X1,Y1,X2,Y2,TX,TY"),
        (["--rotate", "60,120,20,120,10", "--bend", "120,120,320,300,30"], "--bend 1 ("),
        (["--bend", "120,120,120,120,30"], "not on the part beyond"),
        (["--reach", "120,120,120,120,300,300"], "--reach 1 ("),
        ([], "--bend X,Y,EX,EY,DEG"),
    ],
)
def test_refusals_are_one_line_and_write_nothing(bar_png, tmp_path, capsys, args, words):
    out = tmp_path / "o.png"
    status, _, err = run(capsys, "deform", bar_png, *args, "-o", out)
    assert status == 2
    assert words in err and err.count("\n") == 1
    assert not out.exists()
