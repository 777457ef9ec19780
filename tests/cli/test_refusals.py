"""Hostile input that used to end in a traceback or a misleading message (issue #12, sections 2 and 3): each case
through the command line (exit status 2, one line on stderr, nothing written) and through the API."""

from __future__ import annotations

import io
import json
import os
import re
import threading

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image

from medialedit.cli import build_parser, main
from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.edit.session import MAX_SESSION_BYTES
from medialedit.core.errors import DeformationError, ImageError, SessionError
from medialedit.core.raster import MaskOptions, figure_mask, read_image

SENTINEL = b"an earlier result that must survive"


def _disc_mask(n: int = 64, r: float = 20.0) -> np.ndarray:
    yy, xx = np.mgrid[:n, :n]
    return (xx - n / 2) ** 2 + (yy - n / 2) ** 2 <= r * r


def _png_bytes(image: Image.Image) -> bytes:
    buf = io.BytesIO()
    image.save(buf, format="PNG")
    return buf.getvalue()


def _disc_image() -> Image.Image:
    return Image.fromarray(np.where(_disc_mask(), 0, 255).astype(np.uint8))


def _run_cli(argv: list[str], capsys) -> tuple[int, str, str]:
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _assert_one_line_refusal(code: int, err: str) -> None:
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("medialedit: error: "), err
    assert "Traceback" not in err


# ------------------------------------------------- clear refusals instead of internal errors (#12, section 2)


def _float_tiff(path, values: np.ndarray) -> None:
    Image.fromarray(values.astype(np.float32), "F").save(path)


def _disc_values() -> np.ndarray:
    return np.where(_disc_mask(), 0.2, 0.9)


def _session(tmp_path, name: str, data: dict | str) -> str:
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return str(path)


def _drawn_session(**changes) -> dict:
    data = {
        "format": "medialedit-session", "version": 1, "size": [140, 70], "source": None, "mask_options": None,
        "drawn": [[10, 10], [70, 10], [70, 23], [120, 23], [120, 37], [70, 37], [70, 50], [10, 50]],
        "operations": [{"x": 85, "y": 30, "tx": 110, "ty": 30, "angle": 30}],
    }
    data.update(changes)
    return data


def test_a_float_tiff_with_an_infinite_pixel_is_refused(tmp_path, capsys):
    values = _disc_values()
    values[3, 5] = np.inf
    _float_tiff(tmp_path / "inf.tiff", values)
    with pytest.raises(ImageError, match="infinite"):
        read_image(tmp_path / "inf.tiff")
    code, _, err = _run_cli(["boundary", str(tmp_path / "inf.tiff")], capsys)
    _assert_one_line_refusal(code, err)
    assert "infinite" in err


def test_a_nan_pixel_counts_as_missing_and_the_rest_works(tmp_path, capsys):
    values = _disc_values()
    _float_tiff(tmp_path / "clean.tiff", values)
    values[0, 0] = values[32, 32] = np.nan  # one on the background, one inside the disc
    _float_tiff(tmp_path / "nan.tiff", values)
    mask = figure_mask(read_image(tmp_path / "nan.tiff"))
    expected = figure_mask(read_image(tmp_path / "clean.tiff"))
    # Missing pixels take the background's value: the disc loses its centre pixel, nothing else changes.
    assert np.count_nonzero(mask != expected) == 1 and not mask[32, 32] and not mask[0, 0]
    code, out, err = _run_cli(["boundary", str(tmp_path / "nan.tiff")], capsys)
    assert code == 0, err
    assert "components: 1" in out and "filled pixels: 1 (" in out  # the centre: a one-pixel pinhole, filled
    values[:] = np.nan
    _float_tiff(tmp_path / "all-nan.tiff", values)
    with pytest.raises(ImageError, match="NaN"):
        read_image(tmp_path / "all-nan.tiff")


@pytest.mark.parametrize("rotate", ["1e300,32,40,40,30", "32,32,1e300,40,30", "-1e300,1e300,1,1,5"])
def test_rotate_with_huge_coordinates_is_refused(tmp_path, capsys, rotate):
    src = tmp_path / "disc.png"
    src.write_bytes(_png_bytes(_disc_image()))
    code, _, err = _run_cli(["deform", str(src), f"--rotate={rotate}", "-o", str(tmp_path / "o.png")], capsys)
    _assert_one_line_refusal(code, err)
    assert "must lie within" in err and not (tmp_path / "o.png").exists()
    with pytest.raises(DeformationError, match="within"):
        Rotation(*[float(v) for v in rotate.split(",")])


@pytest.mark.parametrize(
    "changes, words",
    [
        ({"version": 10**400}, "version"),
        ({"operations": [{"x": 10**400, "y": 30, "tx": 110, "ty": 30, "angle": 30}]}, "float range"),
        ({"operations": [{"x": 85, "y": 30, "tx": 110, "ty": 30, "angle": -(10**400)}]}, "float range"),
        ({"size": [10**400, 70]}, "limit"),
        ({"size": [200_000, 200_000]}, "limit"),
    ],
)
def test_session_numbers_beyond_the_float_range_are_refused_and_never_echoed_in_full(
    tmp_path, capsys, changes, words
):
    path = _session(tmp_path, "s.json", _drawn_session(**changes))
    with pytest.raises(SessionError, match=words) as info:
        EditDocument.load_session(path)
    assert len(str(info.value)) < 250
    out = tmp_path / "o.png"
    out.write_bytes(SENTINEL)
    code, _, err = _run_cli(["replay", path, "-o", str(out)], capsys)
    _assert_one_line_refusal(code, err)
    assert len(err) < 300 and "0" * 50 not in err and out.read_bytes() == SENTINEL


def test_deeply_nested_and_overlong_session_json_is_refused(tmp_path, capsys):
    cases = {
        "deep.json": ("[" * 100_000 + "]" * 100_000, "nested too deeply"),
        "deep-drawn.json": (json.dumps(_drawn_session(drawn=None)).replace('"drawn": null', '"drawn": '
                                                                            + "[" * 900 + "]" * 900), "session"),
        "digits.json": ('{"format": "medialedit-session", "version": ' + "9" * 5000 + "}", "too many digits"),
    }
    for name, (text, words) in cases.items():
        path = _session(tmp_path, name, text)
        with pytest.raises(SessionError, match=words):
            EditDocument.load_session(path)
        code, _, err = _run_cli(["replay", path, "-o", str(tmp_path / "o.png")], capsys)
        _assert_one_line_refusal(code, err)
    assert not (tmp_path / "o.png").exists()


def test_a_session_that_is_a_device_or_too_long_is_refused_without_reading_it(tmp_path, capsys):
    with pytest.raises(SessionError, match="device node, not a session file"):
        EditDocument.load_session("/dev/zero")
    huge = tmp_path / "huge.json"
    with open(huge, "wb") as f:
        f.truncate(MAX_SESSION_BYTES + 1)  # sparse: gigabytes would cost nothing more to make
    with pytest.raises(SessionError, match="above the limit of 67,108,864 bytes"):
        EditDocument.load_session(huge)
    code, _, err = _run_cli(["replay", "/dev/zero", "-o", str(tmp_path / "o.png")], capsys)
    _assert_one_line_refusal(code, err)


def test_drawn_canvases_have_the_image_pixel_limit():
    points = [[10, 10], [90, 10], [50, 80]]
    with pytest.raises(DeformationError, match="200000 x 200000 pixels is above the limit"):
        EditDocument.from_polygon(points, size=(200_000, 200_000))
    with pytest.raises(DeformationError, match="limit"):
        EditDocument.from_polygon([[0, 0], [9000, 0], [0, 9000]])  # its default canvas: 9032 x 9032
    with pytest.raises(DeformationError, match="limit of 1,000 pixels"):
        EditDocument.from_polygon(points, size=(100, 100), max_pixels=1000)
    assert EditDocument.from_polygon(points, size=(8000, 8000)).size == (8000, 8000)


def _finishes(call, seconds: float = 20.0) -> BaseException | None:
    """Run ``call`` in a thread; fail if it does not finish (a blocked open), else return what it raised."""
    raised: list[BaseException] = []

    def target() -> None:
        try:
            call()
        except BaseException as err:  # noqa: BLE001 - handed back to the test
            raised.append(err)

    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    thread.join(seconds)
    assert not thread.is_alive(), "blocked: the FIFO was opened"
    return raised[0] if raised else None


def test_a_fifo_is_refused_before_it_is_opened(tmp_path, capsys):
    fifo = tmp_path / "image.png"
    os.mkfifo(fifo)
    err = _finishes(lambda: read_image(fifo))
    assert isinstance(err, ImageError) and "FIFO" in str(err)
    err = _finishes(lambda: EditDocument.load_session(fifo))
    assert isinstance(err, SessionError) and "FIFO" in str(err)
    holder: dict = {}
    assert _finishes(lambda: holder.update(result=_run_cli(["boundary", str(fifo)], capsys))) is None
    code, _, err_text = holder["result"]
    _assert_one_line_refusal(code, err_text)


def test_a_symlink_loop_is_called_a_loop(tmp_path, capsys):
    (tmp_path / "a.png").symlink_to("b.png")
    (tmp_path / "b.png").symlink_to("a.png")
    with pytest.raises(ImageError, match="symlink loop"):
        read_image(tmp_path / "a.png")
    with pytest.raises(SessionError, match="symlink loop"):
        EditDocument.load_session(tmp_path / "a.png")
    for argv in (["boundary", str(tmp_path / "a.png")], ["replay", str(tmp_path / "a.png"), "-o", "o.png"]):
        code, _, err = _run_cli(argv, capsys)
        _assert_one_line_refusal(code, err)
        assert "symlink loop" in err and "no such file" not in err


# ----------------------------------------------------------------------- messages that mislead (#12, section 3)


def _alpha_zero_image(path) -> np.ndarray:
    """The disc in RGB, alpha 0 everywhere (as some exporters write it); returns the expected mask."""
    rgba = np.zeros((64, 64, 4), np.uint8)
    rgba[..., :3] = np.where(_disc_mask()[..., None], 0, 255)
    Image.fromarray(rgba, "RGBA").save(path)
    return _disc_mask()


def test_an_empty_alpha_channel_says_so_and_ignore_alpha_works(tmp_path, capsys):
    src = tmp_path / "alpha0.png"
    expected = _alpha_zero_image(src)
    image = read_image(src)
    with pytest.raises(ImageError, match="alpha channel is empty.*--ignore-alpha"):
        figure_mask(image)
    with pytest.raises(ImageError, match="alpha channel is empty"):
        figure_mask(image, invert=True)  # --invert would not help either: the message does not suggest it
    assert np.array_equal(figure_mask(image, ignore_alpha=True), expected)
    code, _, err = _run_cli(["boundary", str(src)], capsys)
    _assert_one_line_refusal(code, err)
    assert "use --ignore-alpha" in err and "--invert" not in err
    code, out, err = _run_cli(["boundary", str(src), "--ignore-alpha"], capsys)
    assert code == 0 and "components: 1" in out, err


def test_ignore_alpha_is_stored_in_sessions_and_replayed(tmp_path, capsys):
    src = tmp_path / "alpha0.png"
    _alpha_zero_image(src)
    session = tmp_path / "s.json"
    code, _, err = _run_cli(["deform", str(src), "--ignore-alpha", "--rotate", "32,32,52,32,30",
                             "-o", str(tmp_path / "a.png"), "--session", str(session)], capsys)
    assert code == 0, err
    data = json.loads(session.read_text())
    assert data["mask_options"]["ignore_alpha"] is True
    code, _, err = _run_cli(["replay", str(session), "-o", str(tmp_path / "b.png")], capsys)
    assert code == 0, err
    assert (tmp_path / "a.png").read_bytes() == (tmp_path / "b.png").read_bytes()
    # A session without the key (written before the option existed) reads as ignore_alpha false.
    assert MaskOptions.from_dict({"threshold": None, "invert": False, "min_speck": 0}).ignore_alpha is False
    data["mask_options"]["ignore_alpha"] = False
    session.write_text(json.dumps(data))
    with pytest.raises(SessionError, match="alpha channel is empty.* with the session's mask options"):
        EditDocument.load_session(session)


def test_an_empty_output_name_is_not_device_busy(tmp_path, capsys):
    src = tmp_path / "disc.png"
    src.write_bytes(_png_bytes(_disc_image()))
    code, _, err = _run_cli(["deform", str(src), "--rotate", "32,32,52,32,30", "-o", ""], capsys)
    _assert_one_line_refusal(code, err)
    assert "file name is empty" in err and "busy" not in err.lower()


def _options_of(command: str) -> set[str]:
    parser = build_parser()
    sub = next(a for a in parser._subparsers._group_actions if getattr(a, "choices", None))
    return set(sub.choices[command]._option_string_actions)


def test_advice_names_only_options_the_subcommand_takes(tmp_path, capsys):
    src = tmp_path / "disc.png"
    src.write_bytes(_png_bytes(_disc_image()))
    alpha0 = tmp_path / "alpha0.png"
    _alpha_zero_image(alpha0)
    session = tmp_path / "s.json"
    assert main(["deform", str(src), "--rotate", "32,32,52,32,30", "-o", str(tmp_path / "a.png"),
                 "--session", str(session)]) == 0
    data = json.loads(session.read_text())
    data["mask_options"]["threshold"] = 1.0  # the checksum matches, but this mask is empty
    session.write_text(json.dumps(data))
    alpha_session = tmp_path / "alpha.json"
    assert main(["deform", str(alpha0), "--ignore-alpha", "--rotate", "32,32,52,32,30",
                 "-o", str(tmp_path / "b.png"), "--session", str(alpha_session)]) == 0
    data = json.loads(alpha_session.read_text())
    data["mask_options"]["ignore_alpha"] = False
    alpha_session.write_text(json.dumps(data))
    capsys.readouterr()
    cases = [
        ["boundary", str(src), "--threshold", "1"],
        ["skeleton", str(alpha0)],
        ["deform", str(src), "-o", str(tmp_path / "o.png")],
        ["deform", str(alpha0), "--rotate", "1,1,1,1,1", "-o", str(tmp_path / "o.png")],
        ["boundary", str(src), "--max-pixels", "10"],
        ["replay", str(session), "-o", str(tmp_path / "o.png")],
        ["replay", str(alpha_session), "-o", str(tmp_path / "o.png")],
        ["replay", str(session), "-o", str(tmp_path / "o.png"), "--max-pixels", "10"],
    ]
    for argv in cases:
        code, _, err = _run_cli(argv, capsys)
        _assert_one_line_refusal(code, err)
        named = set(re.findall(r"(?<![\w-])--?[a-z][a-z-]*", err.split(": error: ", 1)[1]))
        assert named <= _options_of(argv[0]), (argv, err)


# ---------------------------------------------------------------------- the structure of session JSON (#12)


_JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.integers(min_value=10**300, max_value=10**400)
    | st.floats(allow_nan=False) | st.text(max_size=8),
    lambda children: st.lists(children, max_size=5) | st.dictionaries(st.text(max_size=6), children, max_size=5),
    max_leaves=20,
)
_KEYS = ["format", "version", "size", "source", "mask_options", "drawn", "operations"]


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    replaced=st.dictionaries(st.sampled_from(_KEYS), _JSON, max_size=3),
    dropped=st.sets(st.sampled_from(_KEYS), max_size=2),
    op_field=st.sampled_from(["x", "y", "tx", "ty", "angle"]),
    op_value=_JSON,
)
def test_any_session_structure_loads_or_is_one_session_error(tmp_path, replaced, dropped, op_field, op_value):
    data = _drawn_session()
    data["operations"][0][op_field] = op_value
    data.update(replaced)
    for key in dropped:
        data.pop(key, None)
    path = tmp_path / "s.json"
    path.write_text(json.dumps(data))
    try:
        doc = EditDocument.load_session(path)
    except SessionError as err:
        text = str(err)
        assert "\n" not in text and len(text) < 400, text
    else:
        assert doc.figure.area > 0 and len(doc.operations) <= len(data["operations"])
