"""Fixtures of the editor tests: a window with its own settings file, captured message boxes, test images."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image
from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QMessageBox

from tests.gui._gui import BACKGROUND, BAR_COLOUR, STEM_COLOUR, t_mask


@pytest.fixture
def t_png(tmp_path):
    path = tmp_path / "tee.png"
    Image.fromarray(np.where(t_mask(), 0, 255).astype(np.uint8), mode="L").save(path)
    return str(path)


@pytest.fixture
def messages(monkeypatch):
    """Every message box the editor would show, as (kind, text); none of them blocks. A question offering
    Discard (unsaved changes) is answered Discard, any other box Ok."""
    shown: list[tuple[str, str]] = []

    def fake(kind):
        def box(parent, title, text, buttons=None, *args, **kwargs):
            shown.append((kind, text))
            if buttons is not None and buttons & QMessageBox.StandardButton.Discard:
                return QMessageBox.StandardButton.Discard
            return QMessageBox.StandardButton.Ok

        return staticmethod(box)

    for kind in ("warning", "critical", "information", "question"):
        monkeypatch.setattr(QMessageBox, kind, fake(kind))
    return shown


@pytest.fixture
def window(qtbot, tmp_path, messages):
    from medialedit.gui.window import MainWindow

    w = MainWindow(QSettings(str(tmp_path / "settings.ini"), QSettings.Format.IniFormat))
    qtbot.addWidget(w)
    w.resize(1000, 700)
    w.show()
    qtbot.waitExposed(w)
    yield w
    qtbot.waitUntil(lambda: w.idle, timeout=30_000)


@pytest.fixture
def colour_png(tmp_path):
    """The T in colour on a dark blue background: a yellow stem with a gradient, a bar close to the background."""
    mask = t_mask()
    rgb = np.zeros((*mask.shape, 3), dtype=np.uint8)
    rgb[:] = BACKGROUND
    rgb[100:121, 30:231] = BAR_COLOUR
    stem = np.zeros_like(mask)
    stem[40:100, 160:181] = True
    shade = np.linspace(0, 25, 60).astype(np.uint8)[:, None]
    for c, v in enumerate(STEM_COLOUR):
        rgb[40:100, 160:181, c] = np.clip(v - shade, 0, 255)
    path = tmp_path / "tee-colour.png"
    Image.fromarray(rgb, mode="RGB").save(path)
    return str(path)


@pytest.fixture
def ring_png(tmp_path):
    """An annulus (outer radius 50, inner 25, centre (60, 60)) on 120 x 120: its skeleton is a loop."""
    yy, xx = np.mgrid[0:120, 0:120]
    r = np.hypot(xx - 60, yy - 60)
    mask = (r <= 50) & (r >= 25)
    path = tmp_path / "ring.png"
    Image.fromarray(np.where(mask, 0, 255).astype(np.uint8), mode="L").save(path)
    return str(path)
