"""Start the editor: ``run_editor(path)`` is what ``medialedit [FILE]`` calls.

Before the QApplication exists, :func:`~medialedit.gui.startup.window_problem` checks that a window can open
here (the platform plugin's system libraries, the display); when it cannot, one line on standard error names
what to install, and the exit status is 2 (instead of Qt's abort, status 134).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

from medialedit.core.files import write_atomic
from medialedit.gui.startup import qt_platform, window_problem

REPO_EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PROG = "medialedit"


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


def cannot_open_window() -> bool:
    """Say on standard error, in one line, why no window can open here; True when that is so."""
    problem = window_problem()
    if problem is None:
        return False
    sys.stderr.write(f"{PROG}: error: {problem}\n")
    return True


def startup_error(message: str) -> int:
    """A start-up failure (``medialedit missing.png``): ``message`` on standard error and, when a window can
    open (started from a file manager, standard error goes nowhere), in a message box too; returns 2.

    Parameters
    ----------
    message : str
        One line for the user.
    """
    sys.stderr.write(f"{PROG}: error: {message}\n")
    # a box only on a real display: offscreen or minimal platforms have nobody to click it away
    if qt_platform() in ("xcb", "wayland", "native") and window_problem() is None:
        from PySide6.QtWidgets import QApplication, QMessageBox

        app = QApplication.instance() or QApplication(sys.argv[:1])
        app.setApplicationName(PROG)
        QMessageBox.critical(None, PROG, message)
    return 2


def run_editor(path: str | None) -> int:
    """Open the editor window on ``path`` (an image or a saved session ``.json``), or on the default example
    when ``path`` is None; returns the exit status of the event loop (2 when no window can open here)."""
    if cannot_open_window():
        return 2
    from PySide6.QtWidgets import QApplication

    from medialedit.gui.window import APP_NAME, MainWindow

    app = QApplication.instance() or QApplication(sys.argv[:1])
    app.setApplicationName(APP_NAME)
    app.setOrganizationName(APP_NAME)
    window = MainWindow()
    window.show()
    window.open_path(path if path is not None else default_example())
    return int(app.exec())


__all__ = ["cannot_open_window", "default_example", "run_editor", "startup_error"]
