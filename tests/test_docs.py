"""The core's documentation: numpydoc sections on every public name, and ``docs/method.md``.

Every public function, class, method and property of :mod:`medialedit.core` goes through numpydoc's own
validation (:func:`numpydoc.validate.validate`), restricted to the checks in :data:`ENFORCED`. "Public" is a
name listed in a package's ``__all__``, or a name without a leading underscore defined in a module of
``medialedit.core`` (and, for a public class, its methods and properties without a leading underscore).
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
from functools import cached_property
from pathlib import Path

import pytest

numpydoc_validate = pytest.importorskip("numpydoc.validate")
numpydoc_docscrape = pytest.importorskip("numpydoc.docscrape")

import medialedit.core  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]

#: The numpydoc checks every public core name must pass.
#:
#: Enforced: a docstring at all (GL08); a summary (SS01) that ends with a period (SS03), has no leading
#: whitespace (SS04) and fits on one line (SS06); the layout rules (GL03 double blank lines, GL05 tabs, GL06
#: unknown sections, GL07 section order, GL10 reST directives); every parameter documented (PR01), none unknown
#: (PR02), in signature order (PR03), each with a type (PR04) and a description (PR07), "name : type" spacing
#: (PR10); a Returns section for functions that return (RT01) with a description (RT03); a Yields section for
#: generators (YD01).
#:
#: Left out, on purpose:
#:
#: - SS02 (capital first letter) and PR08/RT04 (capital descriptions): summaries and descriptions here often
#:   start with a code name (````mask```` without specks ...), which is clearer than a paraphrase.
#: - SS05 (summary starts with an infinitive verb): this codebase describes what a function *gives* ("The
#:   joint that a click at (x, y) picks"), the convention of a geometry library whose functions are mostly
#:   values; forcing "Return the joint ..." would add a word to every summary and no information.
#: - GL01/GL02 (where the quotes go): a formatting matter ruff already owns.
#: - PR05/PR06 (type spelling), PR09/RT05 (final period on every description), RT02 (a single return may be
#:   named, which numpydoc's format allows and the named tuples of this code use): wording, not content.
#: - ES01 (extended summary), SA01-SA04 (See Also), EX01 (Examples): useful where they help, noise where
#:   they do not; required nowhere.
ENFORCED = frozenset(
    {
        "GL03", "GL05", "GL06", "GL07", "GL08", "GL10",
        "SS01", "SS03", "SS04", "SS06",
        "PR01", "PR02", "PR03", "PR04", "PR07", "PR10",
        "RT01", "RT03",
        "YD01",
    }
)  # fmt: skip


def _modules() -> list[str]:
    names = [medialedit.core.__name__]
    for info in pkgutil.walk_packages(medialedit.core.__path__, prefix="medialedit.core."):
        if not any(part.startswith("_") for part in info.name.split(".")):
            names.append(info.name)
    return sorted(names)


def _members(cls: type) -> list[str]:
    """The public methods and properties a class defines itself (not inherited, not dataclass fields)."""
    out = []
    for name, value in vars(cls).items():
        if name.startswith("_"):
            continue
        if isinstance(value, staticmethod | classmethod):
            value = value.__func__
        if inspect.isfunction(value) or isinstance(value, property | cached_property):
            out.append(name)
    return out


def public_names() -> list[str]:
    """The import path of every public function, class, method and property of ``medialedit.core``."""
    seen: set[int] = set()
    paths: set[str] = set()

    def add(obj: object) -> None:
        if not (inspect.isfunction(obj) or inspect.isclass(obj)) or id(obj) in seen:
            return
        module = getattr(obj, "__module__", "") or ""
        if not module.startswith("medialedit.core"):
            return
        seen.add(id(obj))
        path = f"{module}.{obj.__qualname__}"
        paths.add(path)
        if inspect.isclass(obj):
            paths.update(f"{path}.{member}" for member in _members(obj))

    for module_name in _modules():
        module = importlib.import_module(module_name)
        for name in getattr(module, "__all__", ()):
            add(getattr(module, name))
        for name, obj in vars(module).items():
            if not name.startswith("_") and getattr(obj, "__module__", None) == module_name:
                add(obj)
    return sorted(paths)


PUBLIC = public_names()


def _errors(path: str) -> list[tuple[str, str]]:
    result = numpydoc_validate.validate(path)
    return [(code, message) for code, message in result["errors"] if code in ENFORCED]


def test_the_walk_finds_the_core() -> None:
    """The enumeration itself: it must see every stage and the main entry points."""
    stages = {p.split(".")[2] for p in PUBLIC}
    assert {"errors", "files", "shape", "raster", "medial", "deform", "edit", "output"} <= stages
    for needed in (
        "medialedit.core.deform.pick.pick",
        "medialedit.core.deform.pick.Selection",
        "medialedit.core.edit.document.EditDocument.apply",
        "medialedit.core.raster.image.read_image",
    ):
        assert needed in PUBLIC
    assert not [p for p in PUBLIC if "._" in p]


@pytest.mark.parametrize("path", PUBLIC)
def test_numpydoc(path: str) -> None:
    errors = _errors(path)
    assert not errors, path + ":\n" + "\n".join(f"  {code} {message}" for code, message in errors)


def test_validation_catches_a_missing_parameter() -> None:
    """The checker is live: a function with an undocumented parameter and no Returns section fails it."""
    errors = {code for code, _ in _errors(f"{__name__}._badly_documented")}
    assert {"PR01", "RT01"} <= errors


def _badly_documented(a: int, b: int) -> int:
    """Add two numbers.

    Parameters
    ----------
    a : int
        The first.
    """
    return a + b


#: Where the method is cited: the public names whose docstring must carry a References section naming the source.
REFERENCES = {
    "medialedit.core.raster.lattice.shortest_closed_path": ("Lee", "Hershberger"),
    "medialedit.core.raster.boundary.trace_boundary": ("Mestetskii",),
    "medialedit.core.medial.voronoi.voronoi_diagram": ("Boost",),
    "medialedit.core.medial.build.build_skeleton": ("Mestetskii", "Boost"),
    "medialedit.core.medial.reconstruct.reconstruct": ("Mestetskii",),
    "medialedit.core.deform.cut.cut_fragment": ("Mestetskii",),
    "medialedit.core.deform.cut.rotate_fragment": ("Mestetskii",),
}


@pytest.mark.parametrize("path", sorted(REFERENCES))
def test_references(path: str) -> None:
    module_name, name = path.rsplit(".", 1)
    obj = getattr(importlib.import_module(module_name), name)
    section = " ".join(numpydoc_docscrape.FunctionDoc(obj)["References"])
    missing = [source for source in REFERENCES[path] if source not in section]
    assert not missing, f"{path}: the References section does not cite {', '.join(missing)}"


def test_method_doc_exists() -> None:
    text = (ROOT / "docs" / "method.md").read_text(encoding="utf-8")
    assert text.startswith("# ")
    for module in ("raster", "shape", "medial", "deform", "edit", "output"):
        assert f"medialedit/core/{module}" in text or f"medialedit.core.{module}" in text, module


def test_docstrings_cite_docs_method_md() -> None:
    """Every mention of method.md in the package names it by its place, docs/method.md."""
    bare = re.compile(r"(?<![\w/.-])method\.md")
    offenders = []
    for source in sorted((ROOT / "medialedit").rglob("*.py")):
        for number, line in enumerate(source.read_text(encoding="utf-8").splitlines(), 1):
            if bare.search(line):
                offenders.append(f"{source.relative_to(ROOT)}:{number}: {line.strip()}")
    assert not offenders, "\n".join(offenders)
