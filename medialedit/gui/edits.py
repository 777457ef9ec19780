"""The work of the editor's jobs, as plain functions of immutable inputs (no Qt, no model, no widgets).

Each runs on a pool thread and returns new documents; the document shown is only read. The UI thread then
shows the result in its place (an undo entry swaps documents, see :mod:`medialedit.gui.commands`). This is the
one path by which the editor applies a rotation, a bend or a reach: :func:`apply_rotation`.

Every function takes an optional ``progress(fraction)`` callable, called between the stages (read, trace,
skeleton, picture); the job's one raises when the user cancels, which stops the work there and drops it.
"""

from __future__ import annotations

import hashlib
import math
import os
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from medialedit.core.edit import Bend, EditDocument, Reach, Rotation
from medialedit.core.files import write_atomic
from medialedit.core.raster import MaskOptions
from medialedit.gui.pictures import Picture, make_picture

Progress = Callable[[float], None]
#: What the editor applies: one step of the history each.
Operation = Rotation | Bend | Reach
#: The share of a job's progress bar given to building the document when its picture is rendered too.
BUILD_SHARE = 0.75


def _quiet(_fraction: float) -> None:
    return None


@dataclass(frozen=True)
class Built:
    """A document made by a job.

    Parameters
    ----------
    document : EditDocument
        The new document (never shown before, so nothing else reads it yet).
    ms : float
        How long the core took to build it, milliseconds (the window reports the job's total time).
    image : Picture or None
        Its picture, when the job rendered it (only the changed window is rendered).
    history : tuple of EditDocument
        For a session: the documents before each of its rotations, first the original (may be empty).
    changed : bool
        False when the edit changed nothing (a turn by 0 degrees or a whole turn): no undo entry then.
    """

    document: EditDocument
    ms: float
    image: Picture | None = None
    history: tuple[EditDocument, ...] = ()
    changed: bool = True


@dataclass(frozen=True)
class TooBig:
    """An image above the pixel limit, not opened: the window offers to open it reduced by ``factor``.

    Parameters
    ----------
    path : str
        The image file.
    width, height : int
        Its size in pixels.
    limit : int
        The pixel limit (width x height).
    factor : int
        The smallest whole factor that brings it within the limit.
    """

    path: str
    width: int
    height: int
    limit: int
    factor: int


def apply_rotation(
    document: EditDocument, rotation: Operation, *, with_image: bool = True, progress: Progress | None = None
) -> Built:
    """``document`` with ``rotation`` applied, made on a snapshot (``document`` itself does not change).

    A bend or a reach reuses the cut its drag made (kept on the document, see
    :func:`~medialedit.core.edit.begin_bend`).

    Parameters
    ----------
    document : EditDocument
        The document shown.
    rotation : Rotation, Bend or Reach
        What to apply.
    with_image : bool
        Also render the new document's picture.
    progress : callable, optional
        Called with the fraction done after the rebuild and the picture.

    Returns
    -------
    Built
        The new document, the time the core took and its picture; ``changed`` is False (and no picture is
        rendered) when the core recorded no step (a turn by 0 degrees or a whole turn).

    Raises
    ------
    MedialEditError
        The core's refusal.
    """
    report = progress or _quiet
    t0 = time.perf_counter()
    new = document.snapshot()
    report(0.02)
    if not new.apply(rotation):
        report(1.0)
        return Built(document, (time.perf_counter() - t0) * 1000.0, None, changed=False)
    report(BUILD_SHARE if with_image else 1.0)
    image = make_picture(new) if with_image else None
    report(1.0)
    return Built(new, (time.perf_counter() - t0) * 1000.0, image)


def build(
    make: Callable[[Progress], EditDocument], *, with_image: bool = False, progress: Progress | None = None
) -> Built:
    """A new document from ``make(report)`` (an image traced, a polygon drawn, a session replayed).

    Parameters
    ----------
    make : callable
        Builds the document through the core, reporting its progress (0 to 1) to the callable it is given.
    with_image : bool
        Also render its picture.
    progress : callable, optional
        Called with the fraction done of the whole (the build, then the picture).

    Returns
    -------
    Built
        The document, the time it took, its picture, and for a session with rotations the documents
        before each of them (:func:`session_history`).
    """
    report = progress or _quiet
    share = BUILD_SHARE if with_image else 1.0
    t0 = time.perf_counter()
    document = make(lambda f: report(share * f))
    report(share)
    image = make_picture(document) if with_image else None
    report(1.0)
    return Built(document, (time.perf_counter() - t0) * 1000.0, image, session_history(document))


def render_picture(document: EditDocument, progress: Progress | None = None) -> Picture:
    """The picture of ``document`` (the core's render, as its changed window), for a job that reports its
    progress."""
    report = progress or _quiet
    report(0.0)
    picture = make_picture(document)
    report(1.0)
    return picture


def session_history(document: EditDocument) -> tuple[EditDocument, ...]:
    """The documents before each applied rotation of ``document``, oldest first (snapshots undone one by one),
    so that a loaded session's rotations can be undone as if made just now."""
    before = []
    current = document
    for _ in document.operations:
        current = current.snapshot()
        current.undo()
        before.append(current)
    return tuple(reversed(before))


def image_size(path: str) -> tuple[int, int] | None:
    """The (width, height) in an image file's header, or None when it is not an image Pillow opens (opening it
    for real then gives the proper message)."""
    from PIL import Image, UnidentifiedImageError

    saved = Image.MAX_IMAGE_PIXELS
    try:
        Image.MAX_IMAGE_PIXELS = None  # only the header is read here
        with Image.open(path) as im:
            return int(im.size[0]), int(im.size[1])
    except (OSError, UnidentifiedImageError, ValueError, SyntaxError, EOFError):
        return None
    finally:
        Image.MAX_IMAGE_PIXELS = saved


def reduction_factor(width: int, height: int, limit: int) -> int:
    """The smallest whole factor k with ceil(width / k) x ceil(height / k) within ``limit`` pixels."""
    k = max(1, math.ceil(math.sqrt(width * height / max(limit, 1))))
    while math.ceil(width / k) * math.ceil(height / k) > limit:
        k += 1
    return k


def reduced_copy(path: str, factor: int) -> str:
    """A PNG of the image at ``path`` reduced by ``factor`` (Pillow's box reduction), in the temporary folder
    (named after the file, its size and date, so it is made once); returns its path."""
    from PIL import Image, ImageOps

    st = os.stat(path)
    key = hashlib.sha256(f"{os.path.abspath(path)}:{st.st_size}:{st.st_mtime_ns}:{factor}".encode()).hexdigest()
    folder = Path(tempfile.gettempdir()) / "medialedit-reduced"
    folder.mkdir(parents=True, exist_ok=True)
    target = folder / f"{Path(path).stem}-reduced-{factor}x-{key[:10]}.png"
    if not target.is_file():
        saved = Image.MAX_IMAGE_PIXELS
        try:
            Image.MAX_IMAGE_PIXELS = None  # the user chose to open it reduced
            with Image.open(path) as im:
                frame = ImageOps.exif_transpose(im)
                if frame.mode not in ("1", "L", "LA", "RGB", "RGBA", "I", "I;16", "F"):
                    frame = frame.convert("RGBA")
                small = frame.reduce(factor)
        finally:
            Image.MAX_IMAGE_PIXELS = saved
        write_atomic(target, lambda f: small.save(f, format="PNG"))
    return str(target)


def open_document(path: str, progress: Progress | None = None, *, max_pixels: int | None = None,
                  reduce: int = 1, mask_options: MaskOptions | None = None) -> EditDocument:
    """The document of an image file (reduced by ``reduce`` first when above 1, its mask made with
    ``mask_options``), or of a saved session."""
    if path.lower().endswith(".json"):
        return EditDocument.load_session(path, max_pixels=max_pixels)
    if reduce > 1:
        path = reduced_copy(path, reduce)
        if progress is not None:
            progress(0.15)
    return EditDocument.from_image(path, max_pixels=max_pixels, progress=progress, mask_options=mask_options)


def probe_and_open(
    path: str, limit: int, *, reduce: int = 1, progress: Progress | None = None,
    mask_options: MaskOptions | None = None,
) -> Built | TooBig:
    """Open ``path`` (with its picture) unless it is an image above ``limit`` pixels: then only its size.

    Parameters
    ----------
    path : str
        An image or a session file.
    limit : int
        The pixel limit (the editor's preference).
    reduce : int
        Open the image reduced by this factor (after the user agreed).
    progress : callable, optional
        The job's progress.
    mask_options : MaskOptions, optional
        How to make the image's mask (default: the core's).
    """
    if reduce <= 1 and not path.lower().endswith(".json"):
        size = image_size(path)
        if size is not None and size[0] * size[1] > limit:
            return TooBig(path, size[0], size[1], limit, reduction_factor(size[0], size[1], limit))
    return build(lambda report: open_document(path, report, max_pixels=limit, reduce=reduce,
                                              mask_options=mask_options),
                 with_image=True, progress=progress)


__all__ = [
    "Built", "Operation", "TooBig", "apply_rotation", "build", "image_size", "open_document", "probe_and_open",
    "reduced_copy", "reduction_factor", "render_picture", "session_history",
]
