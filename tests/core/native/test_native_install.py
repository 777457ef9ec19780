"""Which core is in use: ``medialedit --version`` says it, ``MEDIALEDIT_CORE`` forces it, and the build falls
back to the pure path without a C++ compiler (as PyYAML does without LibYAML)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from medialedit import _native

ROOT = Path(__file__).resolve().parents[3]


def _python(code: str, **env: str) -> subprocess.CompletedProcess:
    full = {k: v for k, v in os.environ.items() if k != _native.ENV}
    full.update(env)
    return subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120,
                          env=full)


def test_version_names_the_native_core(native):
    done = _python("from medialedit.cli import main; main(['--version'])")
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == f"medialedit 0.1.0, native core (C++, Boost {native.BOOST_VERSION.replace('_', '.')})"


def test_pure_is_forced_by_the_environment_and_still_builds_skeletons():
    code = (
        "import shapely\n"
        "from medialedit import _native\n"
        "from medialedit.core.medial import build_skeleton\n"
        "from medialedit.core.raster import trace_boundary\n"
        "import numpy as np\n"
        "assert _native.core is None\n"
        "m = np.zeros((20, 30), bool); m[5:15, 3:27] = True\n"
        "sk = build_skeleton(trace_boundary(m).figure); sk.check()\n"
        "print(_native.description())\n"
        "from medialedit.cli import main; main(['--version'])\n"
    )
    done = _python(code, MEDIALEDIT_CORE="pure")
    assert done.returncode == 0, done.stderr
    pure = "pure core (MEDIALEDIT_CORE=pure)"
    assert done.stdout.splitlines() == [pure, f"medialedit 0.1.0, {pure}"]


def test_a_missing_core_falls_back_unless_native_is_required():
    hide = "import sys; sys.modules['medialedit._native._core'] = None\n"
    done = _python(hide + "from medialedit import _native; print(_native.core, _native.description())")
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "None pure core (native core not built)"
    done = _python(hide + "import medialedit._native", MEDIALEDIT_CORE="native")
    assert done.returncode != 0 and "MEDIALEDIT_CORE=native but the native core cannot be loaded" in done.stderr
    done = _python("from medialedit import _native; print(_native.description())", MEDIALEDIT_CORE="sideways")
    assert done.returncode == 0 and "is not 'pure', 'native' or 'auto'" in done.stderr


def test_the_build_falls_back_without_a_compiler(tmp_path):
    for name in ("setup.py", "pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, tmp_path / name)
    shutil.copytree(ROOT / "medialedit" / "_native" / "src", tmp_path / "medialedit" / "_native" / "src")
    env = {k: v for k, v in os.environ.items() if k != "MEDIALEDIT_BUILD_NATIVE"}
    env.update(CC="/bin/false", CXX="/bin/false")
    done = subprocess.run(
        [sys.executable, "setup.py", "-q", "build_ext", "--build-lib", "lib", "--build-temp", "tmp"],
        cwd=tmp_path, capture_output=True, text=True, timeout=300, env=env,
    )
    assert done.returncode == 0, done.stderr
    assert "the pure path will be used" in done.stderr
    assert not list(tmp_path.rglob("*.so"))
    env["MEDIALEDIT_BUILD_NATIVE"] = "1"
    done = subprocess.run(
        [sys.executable, "setup.py", "-q", "build_ext", "--build-lib", "lib", "--build-temp", "tmp"],
        cwd=tmp_path, capture_output=True, text=True, timeout=300, env=env,
    )
    assert done.returncode != 0
