"""The work of the editor's jobs, as plain functions of immutable inputs (no Qt, no model, no widgets).

Each runs on a pool thread and returns new documents; the document shown is only read. The UI thread then
shows the result in its place (an undo entry swaps documents, see :mod:`medialedit.gui.commands`). This is the
one path by which the editor applies a rotation: :func:`apply_rotation`.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from medialedit.core.edit.document import EditDocument, Rotation
from medialedit.core.output.render import render


@dataclass(frozen=True)
class Built:
    """A document made by a job.

    Parameters
    ----------
    document : EditDocument
        The new document (never shown before, so nothing else reads it yet).
    ms : float
        How long the core took to build it, milliseconds.
    image : (H, W, 4) uint8 array or None
        Its picture, when the job rendered it.
    history : tuple of EditDocument
        For a session: the documents before each of its rotations, first the original (may be empty).
    """

    document: EditDocument
    ms: float
    image: np.ndarray | None = None
    history: tuple[EditDocument, ...] = ()


def apply_rotation(document: EditDocument, rotation: Rotation, *, with_image: bool = True) -> Built:
    """``document`` with ``rotation`` applied, made on a snapshot (``document`` itself does not change).

    Parameters
    ----------
    document : EditDocument
        The document shown.
    rotation : Rotation
        What to apply.
    with_image : bool
        Also render the new document's picture.

    Returns
    -------
    Built
        The new document, the time the core took and its picture.

    Raises
    ------
    MedialEditError
        The core's refusal.
    """
    t0 = time.perf_counter()
    new = document.snapshot()
    new.apply(rotation)
    ms = (time.perf_counter() - t0) * 1000.0
    return Built(new, ms, render(new) if with_image else None)


def build(make: Callable[[], EditDocument], *, with_image: bool = False) -> Built:
    """A new document from ``make()`` (an image traced, a polygon drawn, a session replayed).

    Parameters
    ----------
    make : callable
        Builds the document through the core.
    with_image : bool
        Also render its picture.

    Returns
    -------
    Built
        The document, the time ``make`` took, its picture, and for a session with rotations the documents
        before each of them (:func:`session_history`).
    """
    t0 = time.perf_counter()
    document = make()
    ms = (time.perf_counter() - t0) * 1000.0
    return Built(document, ms, render(document) if with_image else None, session_history(document))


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


def open_document(path: str) -> EditDocument:
    """The document of an image file, or of a saved session (``.json``)."""
    if path.lower().endswith(".json"):
        return EditDocument.load_session(path)
    return EditDocument.from_image(path)


__all__ = ["Built", "apply_rotation", "build", "open_document", "session_history"]
