"""Every output of every subcommand: only regular files, never an input or another output, modes kept, all or
none, and ``-`` for standard output (issue #12, section 1), through the command line."""

from __future__ import annotations

import io
import json
import os
import stat
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from medialedit.cli import EXIT_BROKEN_PIPE, main

SENTINEL = b"an earlier result that must survive"
ROTATE = ["--rotate", "80,30,105,30,20"]


@pytest.fixture()
def bar(tmp_path):
    img = np.full((60, 120), 255, np.uint8)
    img[20:40, 10:110] = 0
    path = tmp_path / "bar.png"
    Image.fromarray(img).save(path)
    return path


def _refused(capsys, argv) -> str:
    code = main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("medialedit: error: ") and "Traceback" not in err, err
    return err


def _snapshot(folder) -> dict[str, tuple[int, bytes | None]]:
    """Every entry of the folder: its type bits and, for regular files, the content."""
    out = {}
    for name in sorted(os.listdir(folder)):
        st = os.lstat(folder / name)
        out[name] = (stat.S_IFMT(st.st_mode), (folder / name).read_bytes() if stat.S_ISREG(st.st_mode) else None)
    return out


@pytest.mark.parametrize("kind", ["fifo", "folder", "device"])
def test_only_regular_files_are_written(tmp_path, capsys, bar, kind):
    special = tmp_path / "special"
    if kind == "fifo":
        os.mkfifo(special)
    elif kind == "folder":
        special.mkdir()
    else:
        if os.geteuid() != 0:
            pytest.skip("making a device node needs root")
        os.mknod(special, stat.S_IFCHR | 0o666, os.makedev(1, 3))  # a copy of /dev/null
    before = _snapshot(tmp_path)
    for argv in (
        ["boundary", bar, "--json", special],
        ["skeleton", bar, "--svg", special],
        ["deform", bar, *ROTATE, "-o", tmp_path / "o.png", "--session", special],
    ):
        err = _refused(capsys, argv)
        assert "not a regular file" in err
        assert _snapshot(tmp_path) == before


def test_outputs_may_not_overwrite_the_input_or_each_other(tmp_path, capsys, bar):
    (tmp_path / "alias.png").symlink_to(bar.name)
    before = _snapshot(tmp_path)
    cases = [
        (["deform", bar, *ROTATE, "-o", tmp_path / "o.png", "--session", bar], "input"),
        (["deform", bar, *ROTATE, "-o", bar, "--session", tmp_path / "s.json"], "input"),
        (["deform", bar, *ROTATE, "-o", tmp_path / "alias.png"], "input"),
        (["boundary", bar, "--json", tmp_path / "x", "--svg", tmp_path / "x"], "same file"),
        (["deform", bar, *ROTATE, "-o", tmp_path / "x", "--json", tmp_path / "x"], "same file"),
    ]
    for argv, words in cases:
        assert words in _refused(capsys, argv)
        assert _snapshot(tmp_path) == before


def test_replay_may_not_overwrite_its_session_or_its_image(tmp_path, capsys, bar):
    session = tmp_path / "s.json"
    assert main(["deform", str(bar), *ROTATE, "-o", str(tmp_path / "o.png"), "--session", str(session)]) == 0
    capsys.readouterr()
    before = _snapshot(tmp_path)
    assert "input" in _refused(capsys, ["replay", session, "-o", session])
    assert "input" in _refused(capsys, ["replay", session, "-o", tmp_path / "r.png", "--svg", bar])
    assert _snapshot(tmp_path) == before


def test_a_symlinked_output_replaces_its_target_and_keeps_the_link(tmp_path, capsys, bar):
    target = tmp_path / "real.json"
    target.write_bytes(SENTINEL)
    (tmp_path / "link.json").symlink_to(target.name)
    assert main(["boundary", str(bar), "--json", str(tmp_path / "link.json")]) == 0
    assert (tmp_path / "link.json").is_symlink()
    assert json.loads(target.read_text())["figure"]["components"] == 1
    (tmp_path / "a").symlink_to("b")
    (tmp_path / "b").symlink_to("a")
    assert "symlink loop" in _refused(capsys, ["boundary", bar, "--json", tmp_path / "a"])


def test_modes_owner_and_read_only_files(tmp_path, capsys, bar):
    old = os.umask(0o027)
    try:
        assert main(["deform", str(bar), *ROTATE, "-o", str(tmp_path / "o.png"), "--svg", str(tmp_path / "o.svg")]) == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "o.png").st_mode) == 0o640
    assert stat.S_IMODE(os.stat(tmp_path / "o.svg").st_mode) == 0o640
    (tmp_path / "o.png").chmod(0o604)
    if os.geteuid() == 0:
        os.chown(tmp_path / "o.png", 12345, 23456)
    assert main(["deform", str(bar), "--rotate", "80,30,105,30,-20", "-o", str(tmp_path / "o.png")]) == 0
    st = os.stat(tmp_path / "o.png")
    assert stat.S_IMODE(st.st_mode) == 0o604
    if os.geteuid() == 0:
        assert (st.st_uid, st.st_gid) == (12345, 23456)
    ro = tmp_path / "ro.json"
    ro.write_bytes(SENTINEL)
    ro.chmod(0o444)
    assert "read-only" in _refused(capsys, ["boundary", bar, "--json", ro])
    assert ro.read_bytes() == SENTINEL
    capsys.readouterr()


def test_a_later_failing_output_leaves_nothing_new_and_earlier_files_intact(tmp_path, capsys, bar):
    (tmp_path / "o.png").write_bytes(SENTINEL)
    before = _snapshot(tmp_path)
    err = _refused(capsys, ["deform", bar, *ROTATE, "-o", tmp_path / "o.png", "--svg", tmp_path / "o.svg",
                            "--session", tmp_path / "s.json", "--json", tmp_path / "missing" / "o.json"])
    assert "does not exist" in err
    assert _snapshot(tmp_path) == before


def test_a_failure_while_staging_a_later_output_removes_the_earlier_staged_ones(tmp_path, capsys, bar, monkeypatch):
    # The folder checks pass, then the third file cannot be staged (the disk fills up): all or none.
    (tmp_path / "o.png").write_bytes(SENTINEL)
    before = _snapshot(tmp_path)
    real_fsync, calls = os.fsync, []

    def third_fills_the_disk(fd):
        calls.append(fd)
        if len(calls) == 3:
            raise OSError(28, "No space left on device")
        return real_fsync(fd)

    monkeypatch.setattr(os, "fsync", third_fills_the_disk)
    err = _refused(capsys, ["deform", bar, *ROTATE, "-o", tmp_path / "o.png", "--svg", tmp_path / "o.svg",
                            "--gif", tmp_path / "o.gif"])
    assert "No space left" in err and len(calls) == 3
    assert _snapshot(tmp_path) == before


def test_an_empty_output_name_is_a_clear_message(tmp_path, capsys, bar):
    err = _refused(capsys, ["deform", bar, *ROTATE, "-o", ""])
    assert "-o: the file name is empty" in err and "busy" not in err
    assert "--json: the file name is empty" in _refused(capsys, ["boundary", bar, "--json", ""])


def test_dash_is_standard_output_for_every_output(tmp_path, capsys, bar, monkeypatch):
    monkeypatch.chdir(tmp_path)
    cases = {
        ("deform", "-o"): lambda data: Image.open(io.BytesIO(data)).size == (120, 60),
        ("deform", "--svg"): lambda data: data.startswith(b"<?xml"),
        ("deform", "--json"): lambda data: "skeleton" in json.loads(data),
        ("deform", "--gif"): lambda data: data.startswith(b"GIF8"),
        ("deform", "--session"): lambda data: json.loads(data)["format"] == "medialedit-session",
        ("boundary", "--json"): lambda data: json.loads(data)["figure"]["components"] == 1,
        ("boundary", "--svg"): lambda data: data.startswith(b"<?xml"),
        ("skeleton", "--json"): lambda data: "skeleton" in json.loads(data),
        ("skeleton", "--svg"): lambda data: data.startswith(b"<?xml"),
    }
    for (command, option), check in cases.items():
        argv = [command, str(bar), option, "-"]
        if command == "deform":
            argv += ROTATE + ([] if option == "-o" else ["-o", "o.png"])
        stdout = io.BytesIO()
        wrapper = io.TextIOWrapper(stdout, encoding="utf-8")
        monkeypatch.setattr(sys, "stdout", wrapper)
        assert main(argv) == 0, (command, option)
        wrapper.flush()
        data = stdout.getvalue()
        monkeypatch.undo()
        monkeypatch.chdir(tmp_path)
        assert check(data), (command, option)
        assert not (tmp_path / "-").exists()
    capsys.readouterr()
    assert "only one output" in _refused(capsys, ["deform", bar, *ROTATE, "-o", "-", "--json", "-"])


ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _pipeline(command: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        f"set -o pipefail; {sys.executable} -m medialedit {command}",
        shell=True, capture_output=True, timeout=120, cwd=ROOT, executable="/bin/bash",
    )


@pytest.mark.parametrize(
    "command",
    [
        "skeleton examples/horse.png --json - | head -c 20",
        # 'true' never reads: every write meets the closed pipe, the JSON's, the PNG's and the summary's
        "skeleton examples/horse.png --json - | true",
        "deform examples/horse.png --rotate 288,84,335,45,-35 -o - | true",
        "boundary examples/horse.png | true",
    ],
)
def test_a_closed_pipe_ends_quietly(command):
    proc = _pipeline(command)
    for word in (b"Traceback", b"BrokenPipe", b"Exception ignored", b"internal error"):
        assert word not in proc.stderr, proc.stderr
    assert proc.returncode in (0, EXIT_BROKEN_PIPE)
    if "head" in command:
        assert proc.stdout == b'{"image":{"width":40'
    else:
        assert proc.returncode == EXIT_BROKEN_PIPE
