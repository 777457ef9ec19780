"""The architecture's rules (issue #9), checked: the import layers, the size of modules and functions, and the
curated surface of ``medialedit.core``.

- The layers are import-linter contracts in ``pyproject.toml`` (gui and cli above core; inside core each stage
  uses only earlier ones; core never imports Qt); ``lint-imports`` must keep them all. Nothing is skipped: a
  missing import-linter is a failure, not a skip.
- No module over :data:`MAX_MODULE_LINES` lines and no function over :data:`MAX_FUNCTION_LINES`, found by
  walking the AST of every module under ``medialedit/``. A module counts its physical lines (``wc -l``: code,
  docstrings, comments and blank lines alike). A function's docstring does not count (the numpydoc sections
  that the same issue asks for should not push code apart); its code, comments and blank lines do.
"""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "medialedit"
MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 60

# Offenders of today, each at its current size: an entry may only shrink (the test fails when an entry grows,
# and when it is no longer an offender, so that it is removed), and no new entry may be added. Only the
# applications (gui/, cli/) may appear here; core keeps the limits outright.
MODULE_ALLOWANCE: dict[str, int] = {}
FUNCTION_ALLOWANCE: dict[str, int] = {}


def _docstring_lines(tree: ast.AST) -> set[int]:
    """Line numbers of the docstrings of the module, its classes and its functions."""
    lines: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef) and node.body:
            first = node.body[0]
            if (
                isinstance(first, ast.Expr)
                and isinstance(first.value, ast.Constant)
                and isinstance(first.value.value, str)
            ):
                lines.update(range(first.lineno, first.end_lineno + 1))
    return lines


def measure(source: str, name: str) -> tuple[int, dict[str, int]]:
    """(physical lines of the module, {qualified function name: lines without its docstrings}) for one module.

    Parameters
    ----------
    source : str
        The module's text.
    name : str
        Its path relative to the repository, the prefix of the function names (``path::Class.method``).

    Returns
    -------
    tuple
        The module's physical line count (docstrings included), and every function's (nested ones included),
        docstrings not counted.
    """
    tree = ast.parse(source)
    doc = _docstring_lines(tree)
    module_lines = len(source.splitlines())
    functions: dict[str, int] = {}

    def visit(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
                qualified = f"{prefix}.{child.name}" if prefix else child.name
                if not isinstance(child, ast.ClassDef):
                    span = range(child.lineno, child.end_lineno + 1)
                    functions[f"{name}::{qualified}"] = len(span) - len(doc.intersection(span))
                visit(child, qualified)
            else:
                visit(child, prefix)

    visit(tree, "")
    return module_lines, functions


def _sizes() -> tuple[dict[str, int], dict[str, int]]:
    modules: dict[str, int] = {}
    functions: dict[str, int] = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        name = path.relative_to(ROOT).as_posix()
        modules[name], found = measure(path.read_text(encoding="utf-8"), name)
        functions.update(found)
    return modules, functions


def _over(sizes: dict[str, int], limit: int, allowance: dict[str, int]) -> list[str]:
    """Descriptions of the sizes over the limit that the allowance does not cover, and of stale allowances."""
    problems = []
    for name, size in sorted(sizes.items()):
        allowed = allowance.get(name, limit)
        if size > allowed:
            problems.append(f"{name}: {size} lines (limit {allowed})")
    for name, allowed in sorted(allowance.items()):
        if sizes.get(name, 0) <= limit:
            problems.append(f"{name}: within {limit} lines now; remove it from the allowance")
        elif sizes[name] < allowed:
            problems.append(f"{name}: down to {sizes[name]} lines; lower its allowance from {allowed}")
    return problems


def test_measure_counts_physical_module_lines_and_function_code():
    source = 'def f():\n    """Doc.\n\n    More.\n    """\n    x = 1\n\n    # note\n    return x\n'
    module_lines, functions = measure(source, "m.py")
    assert functions == {"m.py::f": 5}  # def, x = 1, blank, comment, return
    assert module_lines == 9  # every physical line, the docstring's included (as wc -l counts)
    assert measure('"""Module.\n\nMore.\n"""\n\nX = 1\n', "d.py")[0] == 6
    nested = "class A:\n    def g(self):\n        def h():\n            return 1\n        return h\n"
    assert measure(nested, "n.py")[1] == {"n.py::A.g": 4, "n.py::A.g.h": 2}


def test_allowances_cover_only_the_applications():
    for name in [*MODULE_ALLOWANCE, *FUNCTION_ALLOWANCE]:
        assert name.startswith(("medialedit/gui/", "medialedit/cli/")), name


def test_no_module_over_the_limit():
    modules, _ = _sizes()
    assert len(modules) > 50  # the walk found the package
    assert _over(modules, MAX_MODULE_LINES, MODULE_ALLOWANCE) == []


def test_no_function_over_the_limit():
    _, functions = _sizes()
    assert "medialedit/core/raster/boundary.py::trace_boundary" in functions
    assert _over(functions, MAX_FUNCTION_LINES, FUNCTION_ALLOWANCE) == []


def test_over_reports_growth_new_offenders_and_stale_allowances():
    sizes = {"a": 70, "b": 90, "c": 10, "d": 80}
    problems = _over(sizes, 60, {"b": 85, "c": 70, "d": 95})
    assert problems == [
        "a: 70 lines (limit 60)",
        "b: 90 lines (limit 85)",
        "c: within 60 lines now; remove it from the allowance",
        "d: down to 80 lines; lower its allowance from 95",
    ]


def _lint_imports_command() -> list[str]:
    exe = shutil.which("lint-imports")
    if exe is not None:
        return [exe, "--no-cache"]
    return [sys.executable, "-c", "import sys; from importlinter.cli import lint_imports_command as c; sys.exit(c())",
            "--no-cache"]


def test_import_layers_hold():
    """``lint-imports`` keeps every contract of pyproject.toml (see the module docstring)."""
    done = subprocess.run(_lint_imports_command(), cwd=ROOT, capture_output=True, text=True, timeout=300)
    report = done.stdout + done.stderr
    assert done.returncode == 0, report
    for contract in (
        "gui and cli use core, never the other way round KEPT",
        "each core stage uses only earlier stages KEPT",
        "core never imports Qt KEPT",
    ):
        assert contract in report, report


def _run_python(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)


def test_core_import_is_cheap_and_free_of_qt():
    """``import medialedit.core`` loads no stage (they load on first use of a name) and never Qt."""
    done = _run_python(
        "import sys, medialedit.core\n"
        "print(sorted(m for m in sys.modules if m.startswith('medialedit.core.')))\n"
        "print(any(m.split('.')[0] in ('PySide6', 'shiboken6') for m in sys.modules))\n"
    )
    assert done.returncode == 0, done.stderr
    loaded, qt = done.stdout.splitlines()
    assert loaded == "['medialedit.core.errors']"
    assert qt == "False"


def test_core_surface_resolves():
    """Every name of ``medialedit.core.__all__`` resolves, to the object of its stage package, without Qt."""
    done = _run_python(
        "import sys, importlib, medialedit.core as core\n"
        "names = core.__all__\n"
        "required = {'read_image', 'figure_mask', 'trace_boundary', 'build_skeleton', 'prune', 'reconstruct',\n"
        "            'EditDocument', 'Rotation', 'render', 'export_png', 'export_svg', 'pick', 'Selection',\n"
        "            'MedialEditError', 'FigureError', 'ImageError', 'SkeletonError', 'DeformationError',\n"
        "            'SessionError'}\n"
        "assert required <= set(names), required - set(names)\n"
        "assert len(set(names)) == len(names)\n"
        "for n in names:\n"
        "    getattr(core, n)\n"
        "for n, stage in core._STAGE_OF.items():\n"
        "    assert getattr(core, n) is getattr(importlib.import_module('medialedit.core.' + stage), n), n\n"
        "assert set(core._STAGE_OF) <= set(names)\n"
        "assert callable(core.render) and callable(core.prune) and callable(core.pick)\n"
        "assert not any(m.split('.')[0] in ('PySide6', 'shiboken6') for m in sys.modules)\n"
        "print('ok')\n"
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "ok"
    with pytest.raises(AttributeError, match="no attribute 'no_such_name'"):
        import medialedit.core as core

        _ = core.no_such_name


@pytest.mark.parametrize("stage", ["shape", "raster", "medial", "deform", "edit", "output"])
def test_stage_surfaces_are_listed(stage):
    """Each stage package lists its public names in ``__all__``, each once, and every one of them exists."""
    done = _run_python(
        f"import medialedit.core.{stage} as s\n"
        "assert len(set(s.__all__)) == len(s.__all__)\n"
        "missing = [n for n in s.__all__ if not hasattr(s, n)]\n"
        "assert not missing, missing\n"
        "print(len(s.__all__))\n"
    )
    assert done.returncode == 0, done.stderr
    assert int(done.stdout) >= 3
