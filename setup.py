"""Build of the optional native core, ``medialedit._native._core`` (C++17, pybind11, Boost.Polygon's headers).

Everything else about the package is in ``pyproject.toml``. The extension is optional, as LibYAML is for PyYAML:
when there is no C++ compiler, or pybind11 or boost-headers cannot be imported, or the compilation fails, the
build says so and goes on without it, and medialedit runs on its pure path (pyvoronoi and the Python funnel).
``MEDIALEDIT_BUILD_NATIVE=0`` skips the extension on purpose; ``MEDIALEDIT_BUILD_NATIVE=1`` makes a failed
build an error instead (for CI).
"""

from __future__ import annotations

import os
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCES = [
    "voronoi.cpp", "kept.cpp", "funnel.cpp", "loops.cpp", "trace.cpp", "chains.cpp", "sampling.cpp", "pairs.cpp",
    "segments.cpp", "module.cpp",
]
HEADERS = ["native.hpp", "diagram.hpp"]
SOURCE_DIR = os.path.join("medialedit", "_native", "src")


def _required() -> bool:
    return os.environ.get("MEDIALEDIT_BUILD_NATIVE", "") == "1"


def _say(message: str) -> None:
    sys.stderr.write(f"medialedit: {message}\n")


class OptionalBuildExt(build_ext):
    """``build_ext`` whose failure leaves the pure path instead of failing the install."""

    def run(self) -> None:
        try:
            super().run()
        except Exception as err:  # noqa: BLE001 - any failure of the optional build falls back
            if _required():
                raise
            _say(f"the native core was not built ({err}); the pure path will be used")

    def build_extension(self, ext: Extension) -> None:
        try:
            super().build_extension(ext)
        except Exception as err:  # noqa: BLE001
            if _required():
                raise
            _say(f"the native core was not built ({err}); the pure path will be used")


def _extensions() -> list[Extension]:
    if os.environ.get("MEDIALEDIT_BUILD_NATIVE", "") == "0":
        _say("MEDIALEDIT_BUILD_NATIVE=0: the native core is not built")
        return []
    try:
        import boost_headers
        import pybind11
    except ImportError as err:
        if _required():
            raise
        _say(f"the native core is not built ({err}); the pure path will be used")
        return []
    return [
        Extension(
            "medialedit._native._core",
            sources=[os.path.join(SOURCE_DIR, name) for name in SOURCES],
            depends=[os.path.join(SOURCE_DIR, name) for name in HEADERS],
            include_dirs=[pybind11.get_include(), str(boost_headers.get_include())],
            language="c++",
            extra_compile_args=["-std=c++17", "-O2", "-g0", "-fvisibility=hidden", "-ffp-contract=off"],
            extra_link_args=["-s"],
        )
    ]


setup(ext_modules=_extensions(), cmdclass={"build_ext": OptionalBuildExt})
