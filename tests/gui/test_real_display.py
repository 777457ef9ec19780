"""The editor on a real X display, as a user starts and drives it (issue "the editor in real use").

A private Xvfb server on a free display number; ``medialedit FILE`` started as a subprocess (no offscreen
platform: Qt's xcb plugin, with its system libraries); real X events from xdotool (move, click, drag, keys,
typing into the file dialog); the screen read back with ImageMagick's ``import`` (or ``xwd``). Oracles: the
pixels of the screen (the T's black pixels where the image shows it, the hover colour at the joint), the window's
geometry against the screen, the title, and the exported file read with Pillow. Skipped only when Xvfb or
xdotool are missing (``.ci/run`` installs them).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tests.gui._gui import JOINT, T_SIZE, TIP, t_mask

pytestmark = [
    pytest.mark.gui,
    pytest.mark.slow,
    pytest.mark.skipif(not (shutil.which("Xvfb") and shutil.which("xdotool")), reason="needs Xvfb and xdotool"),
]
CANVAS_BG = (96, 96, 100)
HOVER = (255, 170, 0)
SCREEN = (1280, 800)


class Display:
    """A private Xvfb server and the commands that drive and read it."""

    def __init__(self, tmp: Path, size: tuple[int, int] = SCREEN) -> None:
        self.tmp = tmp
        self.number = next(n for n in range(120, 400) if not Path(f"/tmp/.X11-unix/X{n}").exists()
                           and not Path(f"/tmp/.X{n}-lock").exists())
        self.name = f":{self.number}"
        self.server = subprocess.Popen(
            ["Xvfb", self.name, "-screen", "0", f"{size[0]}x{size[1]}x24", "-nolisten", "tcp"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )
        deadline = time.monotonic() + 20
        while not Path(f"/tmp/.X11-unix/X{self.number}").exists():
            assert time.monotonic() < deadline and self.server.poll() is None, "Xvfb did not start"
            time.sleep(0.05)
        self.env = {k: v for k, v in os.environ.items() if not k.startswith("QT_")}
        self.env.update(DISPLAY=self.name, HOME=str(tmp), XDG_CONFIG_HOME=str(tmp / "config"),
                        XDG_RUNTIME_DIR=str(tmp), MEDIALEDIT_DEBUG="1")
        self.shots = 0

    def xdo(self, *args: str) -> str:
        out = subprocess.run(["xdotool", *args], env=self.env, capture_output=True, text=True, timeout=30)
        return out.stdout.strip()

    def screen(self) -> np.ndarray:
        """The whole screen, (H, W, 3) uint8, also saved as ``screen-N.png`` in the test's folder."""
        self.shots += 1
        path = self.tmp / f"screen-{self.shots}.png"
        if shutil.which("import"):
            subprocess.run(["import", "-window", "root", str(path)], env=self.env, check=True, timeout=30)
            return np.asarray(Image.open(path).convert("RGB"))
        raw = subprocess.run(["xwd", "-root", "-silent"], env=self.env, check=True, capture_output=True).stdout
        rgb = _xwd_rgb(raw)
        Image.fromarray(rgb).save(path)
        return rgb

    def close(self) -> None:
        self.server.terminate()
        self.server.wait(10)


def _xwd_rgb(raw: bytes) -> np.ndarray:
    """The pixels of a 24/32-bit ZPixmap XWD dump (what ``xwd -root`` writes for a TrueColor screen)."""
    head = np.frombuffer(raw[:100], dtype=">u4")
    header_size, width, height, bpp, bpl, ncolors = (int(head[i]) for i in (0, 4, 5, 11, 12, 19))
    data = np.frombuffer(raw[header_size + 12 * ncolors:], dtype=np.uint8)[: bpl * height]
    pixels = data.reshape(height, bpl)[:, : width * bpp // 8].reshape(height, width, bpp // 8)
    return np.ascontiguousarray(pixels[..., 2::-1][..., :3])  # BGRX, little-endian


class Editor:
    """``medialedit FILE`` on a :class:`Display`, and where the image's pixels are on the screen."""

    def __init__(self, display: Display, path: str, extra_env: dict[str, str] | None = None) -> None:
        self.display = display
        env = dict(display.env, **(extra_env or {}))
        self.log = open(display.tmp / "editor.log", "w")  # noqa: SIM115 - closed in close()
        self.process = subprocess.Popen(
            [sys.executable, "-c", "import sys; from medialedit.cli import main; sys.exit(main())", path],
            env=env, cwd=display.tmp, stdout=self.log, stderr=subprocess.STDOUT,
        )
        self.window = self.wait_window(Path(path).name)

    def wait_window(self, title: str, timeout: float = 60.0) -> str:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            assert self.process.poll() is None, self.output()
            found = self.display.xdo("search", "--onlyvisible", "--name", title).split()
            if found:
                return found[-1]
            time.sleep(0.2)
        raise AssertionError(f"no window {title!r}: {self.output()}")

    def output(self) -> str:
        self.log.flush()
        return (self.display.tmp / "editor.log").read_text()

    def title(self) -> str:
        return self.display.xdo("getwindowname", self.window)

    def geometry(self) -> dict[str, int]:
        out = self.display.xdo("getwindowgeometry", "--shell", self.window)
        return {k: int(v) for k, v in (line.split("=") for line in out.splitlines()) if k in "XYWIDTHEIGHT"}

    def settle(self, seconds: float = 0.8) -> None:
        time.sleep(seconds)

    def image_box(self, screen: np.ndarray) -> tuple[float, float, float]:
        """(x0, y0, scale): where image pixel (x, y) shows: (x0 + (x + 0.5) * scale, y0 + (y + 0.5) * scale).

        Found on the screen: the image's white margins inside the canvas's grey background."""
        bg = np.all(np.abs(screen.astype(int) - CANVAS_BG) <= 2, axis=2)
        rows, cols = np.flatnonzero(bg.sum(axis=1) > 60), np.flatnonzero(bg.sum(axis=0) > 60)
        r0, r1, c0, c1 = rows.min(), rows.max(), cols.min(), cols.max()
        canvas = screen[r0 : r1 + 1, c0 : c1 + 1]
        sheet = np.all(canvas >= 250, axis=2)  # the T's picture is white all around the T
        sr, sc = np.nonzero(sheet)
        scale = (sc.max() - sc.min() + 1) / T_SIZE[0]
        return float(c0 + sc.min()), float(r0 + sr.min()), float(scale)

    def at(self, box, x: float, y: float) -> tuple[int, int]:
        x0, y0, s = box
        return int(round(x0 + (x + 0.5) * s)), int(round(y0 + (y + 0.5) * s))

    def move(self, xy) -> None:
        self.display.xdo("mousemove", str(xy[0]), str(xy[1]))

    def keys(self, *keys: str) -> None:
        self.display.xdo("windowfocus", "--sync", self.window)
        self.display.xdo("key", "--clearmodifiers", *keys)

    def close(self) -> None:
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(10)
            except subprocess.TimeoutExpired:
                self.process.kill()
        self.log.close()


def black_in(screen: np.ndarray, editor: Editor, box, mask: np.ndarray) -> float:
    """The share of the image pixels in ``mask`` that show the figure on the screen (their centres): not the
    white background (the figure is black, with the skeleton's coloured lines on it)."""
    rows, cols = np.nonzero(mask)
    pts = [editor.at(box, c, r) for r, c in zip(rows.tolist(), cols.tolist(), strict=True)]
    values = np.array([screen[y, x] for x, y in pts], dtype=int)
    return float(np.mean(~np.all(values >= 200, axis=1)))


@pytest.fixture
def display(tmp_path):
    d = Display(tmp_path)
    yield d
    d.close()


@pytest.fixture
def t_file(tmp_path):
    path = tmp_path / "tee.png"
    Image.fromarray(np.where(t_mask(), 0, 255).astype(np.uint8), mode="L").save(path)
    return str(path)


def _stem_masks() -> tuple[np.ndarray, np.ndarray]:
    """The stem beyond the joint (rows 44..64, inside columns 163..177), and the bar (away from the joint)."""
    stem = np.zeros((T_SIZE[1], T_SIZE[0]), dtype=bool)
    stem[44:64:2, 163:178:2] = True
    bar = np.zeros_like(stem)
    bar[104:118:2, 40:140:4] = True
    return stem, bar


def _hover_pick_and_drag(display: Display, editor: Editor, box, stem, bar) -> np.ndarray:
    """Hover at the joint (its circle in the hover colour), click it, drag the stem's tip a quarter turn to the
    right with the button held, release; returns the mask of the tip's new place."""
    editor.move(editor.at(box, *JOINT))
    editor.settle()
    shot = display.screen()
    x, y = editor.at(box, *JOINT)
    r = int(12 * box[2])
    near = shot[y - r : y + r, x - r : x + r].astype(int)
    assert np.any(np.all(np.abs(near - HOVER) <= 30, axis=2)), "no hover circle at the joint"
    display.xdo("click", "1")
    editor.settle(0.5)
    start, end = editor.at(box, *TIP), editor.at(box, JOINT[0] + 30, JOINT[1])
    editor.move(start)
    display.xdo("mousedown", "1")
    for k in range(1, 11):
        editor.move((start[0] + (end[0] - start[0]) * k // 10, start[1] + (end[1] - start[1]) * k // 10))
        time.sleep(0.05)
    display.xdo("mouseup", "1")
    editor.settle(2.0)
    shot = display.screen()
    assert black_in(shot, editor, box, stem) < 0.2, "the stem did not turn"
    assert black_in(shot, editor, box, bar) > 0.95
    turned = np.zeros_like(stem)
    turned[63:77:2, 190:200:2] = True  # the tip, now to the right of the joint
    assert black_in(shot, editor, box, turned) > 0.9
    return turned


def _export_with_a_typed_name(display: Display, editor: Editor, tmp_path: Path) -> np.ndarray:
    """Ctrl+E, a name without extension typed into the file dialog, Return: the PNG written (grey values)."""
    editor.keys("ctrl+e")
    editor.settle(1.5)
    display.xdo("key", "--clearmodifiers", "ctrl+a")
    display.xdo("type", "--delay", "20", str(tmp_path / "typed-name"))
    display.xdo("key", "Return")
    exported = tmp_path / "typed-name.png"  # the format's extension is added
    deadline = time.monotonic() + 30
    while not exported.is_file() and time.monotonic() < deadline:
        time.sleep(0.2)
    assert exported.is_file(), list(tmp_path.iterdir())
    editor.settle(0.5)
    return np.asarray(Image.open(exported).convert("L"))


def test_open_hover_pick_drag_undo_draw_export(display, t_file, tmp_path):
    editor = Editor(display, t_file)
    try:
        editor.settle(1.5)
        shot = display.screen()
        box = editor.image_box(shot)
        stem, bar = _stem_masks()
        assert black_in(shot, editor, box, stem) > 0.95 and black_in(shot, editor, box, bar) > 0.95
        assert "tee.png" in editor.title()
        turned = _hover_pick_and_drag(display, editor, box, stem, bar)
        editor.keys("ctrl+z")  # the stem is back
        editor.settle(1.5)
        shot = display.screen()
        assert black_in(shot, editor, box, stem) > 0.95 and black_in(shot, editor, box, turned) < 0.2
        editor.keys("ctrl+shift+z")  # redo: bent again, then exported
        editor.settle(1.5)
        png = _export_with_a_typed_name(display, editor, tmp_path)
        assert png.shape == (T_SIZE[1], T_SIZE[0])
        assert (png[44:58, 163:178] > 128).mean() > 0.95 and (png[66:74, 190:200] < 128).mean() > 0.9
        # draw mode: a triangle over the image becomes a document of its own
        editor.keys("d")
        editor.settle(0.3)
        for corner in [(20, 20), (120, 20), (70, 120)]:
            editor.move(editor.at(box, *corner))
            display.xdo("click", "1")
            time.sleep(0.15)
        editor.keys("Return")
        editor.settle(2.0)
        assert "Untitled drawing" in editor.title()
        shot = display.screen()
        triangle = np.zeros_like(stem)
        triangle[30:40:2, 60:80:2] = True
        bar_end = np.zeros_like(stem)
        bar_end[104:118:2, 150:228:4] = True  # the T's bar, away from the triangle: the T is gone
        assert black_in(shot, editor, box, triangle) > 0.95 and black_in(shot, editor, box, bar_end) < 0.05
    finally:
        editor.close()


def test_high_dpi_window_fits_the_screen_and_lines_keep_their_width(display, t_file):
    widths = {}
    for factor in ("1", "2"):
        editor = Editor(display, t_file, {"QT_SCALE_FACTOR": factor})
        try:
            editor.settle(1.5)
            g = editor.geometry()
            assert g["X"] + g["WIDTH"] <= SCREEN[0] and g["Y"] + g["HEIGHT"] <= SCREEN[1], g
            shot = display.screen()
            box = editor.image_box(shot)
            # the outline's width across the stem's left edge (column 159.5), in screen pixels
            y = editor.at(box, 165, 55)[1]
            x_edge = int(round(box[0] + 160 * box[2]))
            row = shot[y, x_edge - 12 : x_edge + 12].astype(int)
            red = (row[:, 0] > 150) & (row[:, 1] < 90) & (row[:, 2] < 90)
            widths[factor] = int(red.sum())
        finally:
            editor.close()
            time.sleep(0.5)
    assert widths["1"] >= 1 and widths["2"] >= 2 * widths["1"] - 1, widths


def test_a_missing_file_shows_its_error_in_a_box(display, tmp_path):
    """``medialedit missing.png`` as a file manager starts it: the error in a box as well as on stderr."""
    missing = tmp_path / "missing.png"
    code = "import sys; from medialedit.cli import main; sys.exit(main(sys.argv[1:]))"
    process = subprocess.Popen([sys.executable, "-c", code, str(missing)], env=display.env,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60  # a loaded 2-core machine starts Qt slowly
        found = ""
        while not found and time.monotonic() < deadline:
            found = display.xdo("search", "--onlyvisible", "--name", "medialedit")
            time.sleep(0.2)
        assert found, "no message box"
        display.screen()
        display.xdo("windowfocus", "--sync", found.split()[-1])
        display.xdo("key", "Return")
        assert process.wait(20) == 2
        assert f"no such file: {missing}" in process.stderr.read()
    finally:
        if process.poll() is None:
            process.kill()


def test_no_display_and_missing_libraries_give_one_line_and_status_2(tmp_path):
    env = {k: v for k, v in os.environ.items() if not k.startswith("QT_")}
    for display in ("", ":999"):
        env["DISPLAY"] = display
        out = subprocess.run([sys.executable, "-c", "import sys; from medialedit.cli import main; sys.exit(main())"],
                             env=env, capture_output=True, text=True, timeout=60)
        assert out.returncode == 2, out
        lines = out.stderr.strip().splitlines()
        assert len(lines) == 1 and "display" in lines[0], out.stderr
