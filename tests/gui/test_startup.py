"""The first start (issue "the editor in real use", item 1): before the QApplication exists, a missing system
library or display gives one line naming what to install, and exit status 2, instead of Qt's abort.

Oracles: the ELF dependency list read back by ``ldd``-free means (the plugin's own file), Debian's naming rule on
known sonames, a simulated loader (``can_load``) and displays that cannot answer (none, a bogus one, a socket
number nobody listens on).
"""

from __future__ import annotations

import sys

import pytest

from medialedit.gui import app as app_module
from medialedit.gui import startup

XCB = {"QT_QPA_PLATFORM": "xcb", "DISPLAY": ":0"}


def test_the_xcb_plugin_needs_the_libraries_the_issue_found():
    plugin = startup.xcb_plugin_path()
    if plugin is None:
        pytest.skip("this PySide6 has no xcb plugin")
    needed = startup.elf_needed(plugin) + startup.elf_needed(plugin.parents[2] / "lib" / "libQt6XcbQpa.so.6")
    assert {"libxcb-icccm.so.4", "libxcb-keysyms.so.1"} <= set(needed)
    assert startup.elf_needed(__file__) == []  # not an ELF file


@pytest.mark.parametrize(
    ("soname", "package"),
    [("libxcb-icccm.so.4", "libxcb-icccm4"), ("libxcb-keysyms.so.1", "libxcb-keysyms1"),
     ("libxkbcommon-x11.so.0", "libxkbcommon-x11-0"), ("libxcb-cursor.so.0", "libxcb-cursor0"),
     ("libEGL.so.1", "libegl1"), ("libfontconfig.so.1", "libfontconfig1")],
)
def test_debian_package_names(soname, package):
    assert startup.debian_package(soname) == package
    assert package in startup.DESKTOP_PACKAGES


def test_a_missing_library_names_its_package(monkeypatch):
    if startup.xcb_plugin_path() is None:
        pytest.skip("this PySide6 has no xcb plugin")
    missing = {"libxcb-icccm.so.4", "libxcb-keysyms.so.1"}
    problem = startup.window_problem(XCB, can_load=lambda name: name not in missing)
    assert problem is not None and "\n" not in problem
    assert "sudo apt-get install libxcb-icccm4 libxcb-keysyms1" in problem
    assert "xcb-cursor" not in problem  # not the package Qt's own message wrongly names


def test_no_display_and_a_bogus_display(tmp_path):
    always = lambda _name: True  # noqa: E731 - every library loads
    assert "DISPLAY is not set" in startup.window_problem({"QT_QPA_PLATFORM": "xcb"}, can_load=always)
    assert "not of the form" in startup.window_problem({**XCB, "DISPLAY": "nonsense"}, can_load=always)
    free = next(n for n in range(900, 999) if not (tmp_path / f"X{n}").exists())
    assert "nothing answers" in startup.window_problem({**XCB, "DISPLAY": f":{free}"}, can_load=always)


def test_offscreen_and_other_platforms_skip_the_check():
    never = lambda _name: False  # noqa: E731 - no library at all
    for platform in ("offscreen", "minimal", "wayland"):
        assert startup.window_problem({"QT_QPA_PLATFORM": platform}, can_load=never) is None
    assert startup.qt_platform({"QT_QPA_PLATFORM": "offscreen;xcb"}) == "offscreen"


def test_run_editor_says_one_line_and_exits_2_before_any_window(monkeypatch, capsys):
    created = []
    monkeypatch.setattr(app_module, "window_problem", lambda: "cannot open a window: libfoo.so.1 is missing")
    from medialedit.gui import window as window_module

    monkeypatch.setattr(window_module, "MainWindow", lambda *a: created.append(a))
    assert app_module.run_editor(None) == 2
    err = capsys.readouterr().err
    assert err == "medialedit: error: cannot open a window: libfoo.so.1 is missing\n" and created == []


def test_a_start_up_error_shows_a_box_when_a_window_can_open(qtbot, monkeypatch, capsys, messages):
    monkeypatch.setattr(app_module, "qt_platform", lambda *args: "xcb")  # a real display (the tests run offscreen)
    monkeypatch.setattr(app_module, "window_problem", lambda: None)
    assert app_module.startup_error("missing.png: no such file") == 2
    assert messages == [("critical", "missing.png: no such file")]
    assert "missing.png: no such file" in capsys.readouterr().err
    monkeypatch.setattr(app_module, "window_problem", lambda: "no display: DISPLAY is not set")
    assert app_module.startup_error("missing.png: no such file") == 2 and len(messages) == 1  # no box then


def test_readme_lists_the_desktop_packages():
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    setup = readme[readme.index("## Set up"):]
    setup = setup[: setup.index("\n## ", 4)]
    for package in startup.DESKTOP_PACKAGES:
        assert package in setup, package
    assert sys.platform  # (the check runs on Linux only; the list is for Debian and Ubuntu desktops)
