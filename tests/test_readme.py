"""The README stays true: its Python snippet and its command lines run as printed."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

from medialedit.cli import main

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def _block(lang: str) -> str:
    return re.search(rf"```{lang}\n(.*?)```", README, re.S).group(1)


def test_python_snippet_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    exec(compile(_block("python"), "README.md", "exec"), {})
    for name in ("hand-bent.png", "hand-bent.svg", "hand.json"):
        assert (tmp_path / name).stat().st_size > 0


def test_command_lines_run(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    block = README.split("## Command line", 1)[1]
    lines = [ln for ln in re.search(r"```\n(.*?)```", block, re.S).group(1).splitlines() if ln.strip()]
    assert len(lines) == 4
    for line in lines:
        argv = shlex.split(line.split("  #")[0])
        assert argv[0] == "medialedit"
        assert main(argv[1:]) == 0, capsys.readouterr().err
    for name in ("hand.json", "hand.svg", "s.json", "s.svg", "grazing.png", "grazing.json", "again.png", "grazing.gif"):
        assert (tmp_path / name).stat().st_size > 0


def test_pictures_the_readme_shows_exist():
    for target in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", README):
        assert (ROOT / target).is_file(), target
