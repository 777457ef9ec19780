"""The core type-checks: mypy, configured in pyproject.toml ([tool.mypy]), reports no error on medialedit/core."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("mypy")

ROOT = Path(__file__).resolve().parents[1]


def _mypy(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "mypy", "--config-file", str(ROOT / "pyproject.toml"), *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )


def test_core_is_mypy_clean() -> None:
    result = _mypy("medialedit/core")
    assert result.returncode == 0, result.stdout + result.stderr


def test_mypy_catches_an_error(tmp_path: Path) -> None:
    """The check is live: with the project's settings, a wrong call inside an unannotated function fails."""
    bad = tmp_path / "bad.py"
    bad.write_text(
        "from medialedit.core.shape.geometry import wrap_angle\n\n\ndef f():\n    return wrap_angle('ninety')\n",
        encoding="utf-8",
    )
    result = _mypy("--no-incremental", str(bad))
    assert result.returncode != 0
    assert "arg-type" in result.stdout, result.stdout
