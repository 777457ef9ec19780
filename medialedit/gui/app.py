"""Start the editor: ``run_editor(path)`` is what ``medialedit [FILE]`` calls."""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

from medialedit.core.files import write_atomic

REPO_EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def default_example() -> str:
    """The bundled example: ``examples/horse.png`` of the repository, or, where it is missing (an installed
    package), scikit-image's horse silhouette written once to a PNG in the temporary folder."""
    bundled = REPO_EXAMPLES / "horse.png"
    if bundled.is_file():
        return str(bundled)
    target = Path(tempfile.gettempdir()) / "medialedit-horse.png"
    if not target.is_file():
        from PIL import Image
        from skimage import data

        pixels = np.where(data.horse(), 255, 0).astype(np.uint8)  # horse() is True on the background
        write_atomic(target, lambda f: Image.fromarray(pixels, mode="L").save(f, format="PNG"))
    return str(target)


def run_editor(path: str | None) -> int:
    """Open the editor window on ``path`` (an image or a saved session ``.json``), or on the default example
    when ``path`` is None; returns the exit status of the event loop."""
    from PySide6.QtWidgets import QApplication

    from medialedit.gui.window import APP_NAME, MainWindow

    app = QApplication.instance() or QApplication(sys.argv[:1])
    app.setApplicationName(APP_NAME)
    app.setOrganizationName(APP_NAME)
    window = MainWindow()
    window.show()
    window.open_path(path if path is not None else default_example())
    return int(app.exec())
