import subprocess
import sys

from medialedit.cli import main


def test_help_lists_subcommands(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert "SUBCOMMAND" in out


def test_missing_file_for_the_editor_is_one_line_exit_2(capsys):
    assert main(["/nonexistent/file.png"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no such file" in err


def test_unknown_option_is_one_line_exit_2(capsys):
    assert main(["--no-such-option"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error" in err


def test_module_entry_point_runs_as_a_process():
    proc = subprocess.run(
        [sys.executable, "-m", "medialedit", "--version"], capture_output=True, text=True, timeout=60
    )
    assert proc.returncode == 0 and proc.stdout.startswith("medialedit ")


SUBCOMMANDS = ("boundary", "skeleton", "deform", "replay")


def _bar_image(folder):
    import numpy as np
    from PIL import Image

    img = np.full((60, 120), 255, np.uint8)
    img[20:40, 10:110] = 0  # a bar: one joint anywhere along its middle line
    path = folder / "bar.png"
    Image.fromarray(img).save(path)
    return path


def test_help_lists_every_subcommand_and_each_one_runs(tmp_path, capsys):
    # Fails when a subcommand module is left unregistered (its register() removed or never called).
    assert main(["--help"]) == 0
    listed = capsys.readouterr().out
    for name in SUBCOMMANDS:
        assert f"    {name} " in listed, name
        assert main([name, "--help"]) == 0
        assert f"usage: medialedit {name}" in capsys.readouterr().out
    bar = _bar_image(tmp_path)
    session = tmp_path / "s.json"
    runs = {
        "boundary": ["boundary", str(bar)],
        "skeleton": ["skeleton", str(bar), "--prune", "1.5"],
        "deform": ["deform", str(bar), "--rotate", "80,30,105,30,20", "-o", str(tmp_path / "d.png"),
                   "--session", str(session)],
        "replay": ["replay", str(session), "-o", str(tmp_path / "r.png")],
    }
    expected = {"boundary": "components: 1", "skeleton": "skeleton nodes:", "deform": "rotations: 1",
                "replay": "rotations: 1"}
    for name in SUBCOMMANDS:
        assert main(runs[name]) == 0, capsys.readouterr().err
        assert expected[name] in capsys.readouterr().out
    assert (tmp_path / "d.png").read_bytes() == (tmp_path / "r.png").read_bytes()


def test_the_editor_refuses_a_fifo_and_a_symlink_loop_at_once(tmp_path, capsys):
    import os

    os.mkfifo(tmp_path / "fifo.png")
    assert main([str(tmp_path / "fifo.png")]) == 2
    assert "FIFO" in capsys.readouterr().err
    (tmp_path / "a").symlink_to("b")
    (tmp_path / "b").symlink_to("a")
    assert main([str(tmp_path / "a")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "symlink loop" in err
