"""The editor at photo size (issue 11 item 3, issue 10 item 5): after a bend, an undo or a redo only the changed
window of the picture is uploaded again, and what the canvas shows is the core's full render; a turn by 0 degrees
or a whole turn pushes no undo entry; the Binarization panel's Ignore alpha.

Oracles: the core's :func:`render` and :func:`changed_box` of the document shown (independent of the editor's
pictures), the pixels of the canvas's pixmap and of the grabbed viewport at 100 %, a count of the arrays the
canvas turns into images, and the undo stack.
"""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image
from PySide6.QtCore import QPoint, QPointF
from PySide6.QtGui import QImage
from PySide6.QtWidgets import QApplication, QMessageBox

from medialedit.core.edit import EditDocument, Rotation
from medialedit.core.output.render import changed_box, render
from medialedit.gui import image_layer
from medialedit.gui.image_layer import box_pixels
from medialedit.gui.pictures import make_picture
from tests.gui._gui import JOINT, T_SIZE, TIP, drag, left, open_and_wait, t_mask, view_point, wait_idle

SCALE = 6  # the T at 1560 x 960: large enough that a whole upload is far more than the changed window


def _rgba(image: QImage) -> np.ndarray:
    image = image.convertToFormat(QImage.Format.Format_RGBA8888)
    h, w = image.height(), image.width()
    data = np.frombuffer(bytes(image.constBits()), np.uint8, count=image.sizeInBytes())
    return data.reshape(h, image.bytesPerLine())[:, : 4 * w].reshape(h, w, 4).copy()


def _shown(window) -> np.ndarray:
    """The pixels of the canvas's picture (its pixmap), (H, W, 4)."""
    return _rgba(window.canvas.image_item.pixmap().toImage())


@pytest.fixture
def big_t(tmp_path):
    mask = np.repeat(np.repeat(t_mask(), SCALE, axis=0), SCALE, axis=1)
    path = tmp_path / "big-tee.png"
    Image.fromarray(np.where(mask, 0, 255).astype(np.uint8), mode="L").save(path)
    return str(path)


def _bend(qtbot, window, angle: float) -> None:
    (jx, jy), (tx, ty) = JOINT, TIP
    window.edits.apply_rotation(Rotation(jx * SCALE, jy * SCALE, tx * SCALE, ty * SCALE, angle))
    wait_idle(qtbot, window)


def test_a_bend_undo_and_redo_upload_only_the_changed_window(qtbot, window, big_t, monkeypatch):
    converted: list[tuple[int, ...]] = []
    real_qimage = image_layer.drawing.qimage
    monkeypatch.setattr(image_layer.drawing, "qimage", lambda a: converted.append(a.shape) or real_qimage(a))
    doc = open_and_wait(qtbot, window, big_t)
    layer = window.canvas.image_item
    w, h = T_SIZE[0] * SCALE, T_SIZE[1] * SCALE
    assert layer.full_uploads == 1 and layer.uploaded == w * h and converted == [(h, w)]  # grey: one channel
    assert np.array_equal(_shown(window), render(doc))

    _bend(qtbot, window, 40.0)
    bent = window.model.document
    assert bent is not doc and len(bent.operations) == 1
    box = changed_box(bent)
    assert box is not None
    assert layer.full_uploads == 1  # no whole upload again
    assert layer.uploaded == box_pixels(box) < (w * h) // 8  # the window only (nothing was changed before)
    assert converted[1:] == [(box[3] - box[1], box[2] - box[0], 4)]  # only the window became an image
    assert np.array_equal(_shown(window), render(bent))

    _bend(qtbot, window, -25.0)
    twice = window.model.document
    box2 = changed_box(twice)
    assert layer.full_uploads == 1 and layer.uploaded == box_pixels(box) + box_pixels(box2) < (w * h) // 4
    assert np.array_equal(_shown(window), render(twice))

    window.act_undo.trigger()
    wait_idle(qtbot, window)
    assert window.model.document is bent and layer.full_uploads == 1
    assert layer.uploaded == box_pixels(box2) + box_pixels(box)
    assert np.array_equal(_shown(window), render(bent))
    window.act_undo.trigger()
    wait_idle(qtbot, window)
    assert window.model.document is doc and layer.full_uploads == 1 and layer.uploaded == box_pixels(box)
    assert np.array_equal(_shown(window), render(doc))
    window.act_redo.trigger()
    wait_idle(qtbot, window)
    assert window.model.document is bent and layer.full_uploads == 1
    assert np.array_equal(_shown(window), render(bent))


def test_the_screen_shows_the_core_render_after_a_drag(qtbot, window, big_t):
    """The grabbed viewport at 100 %, image layer alone, equals the core's render under every pixel centre."""
    open_and_wait(qtbot, window, big_t)
    canvas = window.canvas
    jx, jy = JOINT[0] * SCALE, JOINT[1] * SCALE
    canvas.actual_size()
    canvas.centerOn(jx, jy)
    QApplication.processEvents()
    window.model.picking.select(jx, jy)
    tip = view_point(canvas, TIP[0] * SCALE, TIP[1] * SCALE)
    drag(qtbot, canvas, tip, tip + QPoint(-90, 40), steps=8)
    wait_idle(qtbot, window)
    doc = window.model.document
    assert len(doc.operations) == 1
    for name in ("outline", "pruned", "full", "circles"):
        window.model.view.set_layer(name, False)
    window.model.picking.clear()
    QApplication.processEvents()
    shot = _rgba(canvas.viewport().grab().toImage())
    expected = render(doc)
    to_scene = canvas.viewportTransform().inverted()[0]
    box = changed_box(doc)
    checked = 0
    for v in range(0, shot.shape[0], 3):
        for u in range(0, shot.shape[1], 3):
            s = to_scene.map(QPointF(u + 0.5, v + 0.5))
            c, r = int(np.floor(s.x() + 0.5)), int(np.floor(s.y() + 0.5))
            if 0 <= r < expected.shape[0] and 0 <= c < expected.shape[1]:
                assert tuple(shot[v, u, :3]) == tuple(expected[r, c, :3]), (u, v, r, c)
                checked += box[0] <= c < box[2] and box[1] <= r < box[3]
    assert checked > 1000  # many of them inside the changed window


@pytest.mark.parametrize("kind", ["grey", "rgb", "rgba", "drawing"])
def test_a_picture_is_the_core_render(tmp_path, kind):
    """The editor's picture (unedited pixels + the changed window) equals the core's full render."""
    mask = t_mask()
    if kind == "drawing":
        doc = EditDocument.from_polygon(np.array([[30, 100], [230, 100], [230, 120], [180, 120], [180, 40],
                                                  [160, 40], [160, 120], [30, 120]], float), size=T_SIZE)
    else:
        rng = np.random.default_rng(3)
        rgb = np.where(mask[..., None], (200, 60, 30), (20, 30, 60)).astype(np.uint8)
        rgb = np.clip(rgb + rng.integers(0, 12, rgb.shape), 0, 255).astype(np.uint8)
        if kind == "grey":
            image = Image.fromarray(rgb[..., 0], mode="L")
        elif kind == "rgb":
            image = Image.fromarray(rgb, mode="RGB")
        else:
            alpha = np.where(mask, 255, 90).astype(np.uint8)
            image = Image.fromarray(np.dstack([rgb, alpha]), mode="RGBA")
        path = tmp_path / f"{kind}.png"
        image.save(path)
        doc = EditDocument.from_image(path)
    assert np.array_equal(make_picture(doc).rgba(), render(doc))
    doc.apply(Rotation(*JOINT, *TIP, 35.0))
    picture = make_picture(doc)
    assert picture.box == changed_box(doc)
    assert np.array_equal(picture.rgba(), render(doc))
    r, c = 50, 170
    assert picture.pixel(r, c) == tuple(int(v) for v in render(doc)[r, c])


@pytest.mark.parametrize("angle", [0.0, 360.0, -360.0])
def test_a_zero_or_whole_turn_pushes_no_undo_entry(qtbot, window, t_png, angle):
    doc = open_and_wait(qtbot, window, t_png)
    window.model.picking.select(*JOINT)
    panel = window.panel
    panel.angle.setValue(30.0)
    qtbot.mouseClick(panel.apply_button, left())
    wait_idle(qtbot, window)
    bent = window.model.document
    assert len(bent.operations) == 1 and window.undo_stack.count() == 1
    panel.angle.setValue(angle)
    assert panel.apply_button.isEnabled()  # the joint stays selected after the bend
    qtbot.mouseClick(panel.apply_button, left())
    wait_idle(qtbot, window)
    assert window.undo_stack.count() == 1 and window.model.document is bent  # nothing pushed, nothing shown
    assert "nothing to do" in window.statusBar().currentMessage()
    window.act_undo.trigger()
    wait_idle(qtbot, window)
    assert window.model.document is doc and doc.operations == ()  # the one undo takes back the bend
    assert not window.undo_stack.canUndo()


@pytest.fixture
def clear_alpha_png(tmp_path):
    """The T in black on white, RGBA with the alpha 0 everywhere: only the colours tell the figure."""
    rgb = np.where(t_mask()[..., None], 0, 255).astype(np.uint8).repeat(3, axis=2)
    path = tmp_path / "clear-tee.png"
    Image.fromarray(np.dstack([rgb, np.zeros(t_mask().shape, np.uint8)]), mode="RGBA").save(path)
    return str(path)


def test_ignore_alpha_on_an_image_whose_alpha_is_all_zero(qtbot, window, clear_alpha_png, messages, monkeypatch):
    asked: list[str] = []

    def yes(parent, title, text, *args, **kwargs):
        asked.append(text)
        return QMessageBox.StandardButton.Yes

    monkeypatch.setattr(QMessageBox, "question", staticmethod(yes))
    doc = open_and_wait(qtbot, window, clear_alpha_png)  # offered with the colours, and accepted
    assert len(asked) == 1 and "alpha" in asked[0] and "Ignore alpha" in asked[0]
    assert doc.mask_options.ignore_alpha and np.array_equal(doc.mask, t_mask())
    panel = window.panel
    assert panel.ignore_alpha.isChecked() and panel.mask_box.isEnabled()

    panel.ignore_alpha.setChecked(False)  # the alpha alone tells nothing: refused, in the editor's words
    qtbot.mouseClick(panel.binarize_button, left())
    wait_idle(qtbot, window)
    assert window.model.document is doc and window.undo_stack.count() == 0
    assert len(messages) == 1 and "Ignore alpha" in messages[0][1] and "--" not in messages[0][1]

    panel.ignore_alpha.setChecked(True)
    panel.invert.setChecked(True)  # the white background becomes the figure: a new mask, through the checkbox
    qtbot.mouseClick(panel.binarize_button, left())
    wait_idle(qtbot, window)
    rebuilt = window.model.document
    assert rebuilt is not doc and window.undo_stack.count() == 1
    assert rebuilt.mask_options.ignore_alpha and rebuilt.mask_options.invert
    assert np.array_equal(rebuilt.mask, ~t_mask())


@pytest.mark.parametrize("scale", [0.1, 1.0, 8.0])
def test_strokes_join_and_simplify_within_a_fraction_of_a_screen_pixel(scale):
    """The side lines of a selection are drawn as joined polylines simplified for the zoom: every piece's point
    lies within the tolerance (in screen pixels) of the polyline of its run (shapely's distance as oracle)."""
    import shapely

    from medialedit.gui.drawing import STROKE_TOLERANCE_PX, Strokes

    t = np.linspace(0.0, 3.0, 400)
    wave = np.column_stack([200.0 * t, 40.0 * np.sin(4.0 * t)])
    other = np.column_stack([np.linspace(0, 50, 30), np.full(30, 300.0)])
    chords = np.vstack([np.hstack([wave[:-1], wave[1:]]), np.hstack([other[:-1], other[1:]])])
    strokes = Strokes(chords)
    polys = strokes.polylines(scale)
    assert len(polys) == 2  # the two runs, each joined
    lines = [shapely.linestrings([(p.x(), p.y()) for p in poly]) for poly in polys]
    assert sum(poly.size() for poly in polys) < len(chords)  # simplified
    for run, line in zip((wave, other), lines, strict=True):
        d = shapely.distance(shapely.points(run), line)
        assert float(d.max()) * scale <= STROKE_TOLERANCE_PX * 2.0 + 1e-9  # within the zoom's power of two
        assert np.allclose([line.coords[0], line.coords[-1]], [run[0], run[-1]])  # ends kept
