"""Can a window open here? Checked before the QApplication exists, so that a missing library or display gives
one line naming what to install, instead of Qt's abort (exit status 134) with advice that names the wrong package.

Qt's xcb platform plugin links against a dozen system libraries (the ``libxcb-*`` family among them) and loads
``libxcb-cursor.so.0`` at run time; the PySide6 wheels ship Qt but none of those. This module reads the plugin's
ELF dependency list itself (no ``ldd``), tries to load each system library, and maps a missing soname to its
Debian/Ubuntu package by Debian's naming rule (``libxcb-icccm.so.4`` -> ``libxcb-icccm4``). It imports no Qt.
"""

from __future__ import annotations

import ctypes
import os
import socket
import struct
import sys
from collections.abc import Callable
from importlib.util import find_spec
from pathlib import Path

#: Libraries Qt's xcb plugin opens with dlopen at run time (not in its ELF dependency list).
RUNTIME_XCB_LIBRARIES = ("libxcb-cursor.so.0",)
#: The Debian/Ubuntu packages a desktop needs for the editor's window (README, "Set up").
DESKTOP_PACKAGES = (
    "libxcb-cursor0", "libxcb-icccm4", "libxcb-keysyms1", "libxkbcommon-x11-0", "libxcb-image0",
    "libxcb-render-util0", "libxcb-shape0", "libxcb-randr0", "libxcb-xinerama0", "libegl1", "libfontconfig1",
)
# Libraries of Qt and PySide6 themselves: found through the plugin's RPATH, shipped by the wheel.
_BUNDLED_PREFIXES = ("libQt6", "libpyside6", "libshiboken6", "libicu")


def qt_platform(environ: dict[str, str] | None = None) -> str:
    """The platform plugin Qt will try first: ``QT_QPA_PLATFORM``'s first entry, else xcb on Linux."""
    env = os.environ if environ is None else environ
    chosen = env.get("QT_QPA_PLATFORM", "").split(";")[0].split(":")[0].strip()
    if chosen:
        return chosen
    return "xcb" if sys.platform.startswith("linux") else "native"


def elf_needed(path: str | os.PathLike) -> list[str]:
    """The DT_NEEDED entries (sonames) of a 64- or 32-bit little-endian ELF shared object.

    Returns an empty list for anything that is not such a file.
    """
    try:
        data = Path(path).read_bytes()
    except OSError:
        return []
    if data[:4] != b"\x7fELF" or data[5] != 1:
        return []
    wide = data[4] == 2
    ehdr = "<16xHHIQQQIHHHHHH" if wide else "<16xHHIIIIIHHHHHH"
    fields = struct.unpack_from(ehdr, data)
    shoff, shentsize, shnum = fields[5], fields[10], fields[11]
    sections = []
    for i in range(shnum):
        off = shoff + i * shentsize
        if wide:
            _n, kind, _f, _a, s_off, s_size, link, _i, _al, _es = struct.unpack_from("<IIQQQQIIQQ", data, off)
        else:
            _n, kind, _f, _a, s_off, s_size, link, _i, _al, _es = struct.unpack_from("<IIIIIIIIII", data, off)
        sections.append((kind, s_off, s_size, link))
    names = []
    for kind, s_off, s_size, link in sections:
        if kind != 6:  # SHT_DYNAMIC
            continue
        strtab = sections[link][1]
        step, fmt = (16, "<qQ") if wide else (8, "<iI")
        for off in range(s_off, s_off + s_size, step):
            tag, value = struct.unpack_from(fmt, data, off)
            if tag == 0:
                break
            if tag == 1:  # DT_NEEDED
                end = data.index(b"\0", strtab + value)
                names.append(data[strtab + value : end].decode("ascii", "replace"))
    return names


def debian_package(soname: str) -> str:
    """The Debian/Ubuntu package that ships ``soname`` by Debian's library naming rule.

    ``libxcb-icccm.so.4`` -> ``libxcb-icccm4``, ``libxkbcommon-x11.so.0`` -> ``libxkbcommon-x11-0``.
    """
    base, _, version = soname.partition(".so")
    version = version.lstrip(".").split(".")[0]
    base = base.lower()
    if not version:
        return base
    return f"{base}-{version}" if base[-1].isdigit() else f"{base}{version}"


def _can_load(soname: str) -> bool:
    try:
        ctypes.CDLL(soname, mode=getattr(os, "RTLD_LAZY", 1))
    except OSError:
        return False
    return True


def xcb_plugin_path() -> Path | None:
    """The xcb platform plugin of the installed PySide6, or None when it is not there."""
    spec = find_spec("PySide6")
    if spec is None or not spec.submodule_search_locations:
        return None
    root = Path(next(iter(spec.submodule_search_locations)))
    plugin = root / "Qt" / "plugins" / "platforms" / "libqxcb.so"
    return plugin if plugin.is_file() else None


def missing_libraries(plugin: Path | None = None, can_load: Callable[[str], bool] = _can_load) -> list[str]:
    """The system libraries (sonames) that the xcb plugin needs and that cannot be loaded here."""
    plugin = plugin if plugin is not None else xcb_plugin_path()
    if plugin is None:
        return []
    needed = list(elf_needed(plugin))
    qpa = plugin.parents[2] / "lib" / "libQt6XcbQpa.so.6"
    needed += elf_needed(qpa)
    needed += RUNTIME_XCB_LIBRARIES
    seen: list[str] = []
    for name in needed:
        if name.startswith(_BUNDLED_PREFIXES) or name in seen:
            continue
        seen.append(name)
    return [name for name in seen if not can_load(name)]


def display_problem(display: str | None) -> str | None:
    """Why no X display can be reached at ``display`` (the DISPLAY value), or None when one answers."""
    if not display:
        return "no display: DISPLAY is not set (start medialedit from a desktop session, or under xvfb-run)"
    host, _, rest = display.rpartition(":")
    number = rest.split(".")[0]
    if not number.isdigit():
        return f"no display: DISPLAY={display!r} is not of the form [host]:number"
    try:
        if host in ("", "unix"):
            with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
                s.settimeout(2.0)
                s.connect(f"/tmp/.X11-unix/X{number}")
        else:
            with socket.create_connection((host, 6000 + int(number)), timeout=2.0):
                pass
    except OSError:
        return f"no display: nothing answers at DISPLAY={display}"
    return None


def window_problem(environ: dict[str, str] | None = None,
                   can_load: Callable[[str], bool] = _can_load, plugin: Path | None = None) -> str | None:
    """One line saying why the editor's window cannot open here, or None when it can (as far as we can tell).

    Only the xcb platform is examined; offscreen, minimal, wayland and the others are left to Qt.
    """
    env = os.environ if environ is None else environ
    if qt_platform(dict(env)) != "xcb":
        return None
    missing = missing_libraries(plugin, can_load)
    if missing:
        packages = " ".join(dict.fromkeys(debian_package(m) for m in missing))
        return (f"cannot open a window: the system libraries {', '.join(missing)} are missing; "
                f"install them with: sudo apt-get install {packages}")
    return display_problem(env.get("DISPLAY"))


__all__ = [
    "DESKTOP_PACKAGES", "debian_package", "display_problem", "elf_needed", "missing_libraries", "qt_platform",
    "window_problem", "xcb_plugin_path",
]
