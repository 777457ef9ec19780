"""Session files: what is written, and the checks made before a session is replayed.

A session file is read only when it is a regular file (checked with ``os.stat`` before it is opened, so that a
FIFO cannot block) of at most :data:`MAX_SESSION_BYTES`; its JSON may not nest deeper than Python parses nor
hold numbers of more digits than Python converts. The
source image is found beside the session or at its absolute path, and checked by its SHA-256. The document's
session methods (:meth:`~medialedit.core.edit.document.EditDocument.session_dict`, ``save_session``,
``load_session``) are made of the functions here.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from medialedit.core.edit.history import Rotation
from medialedit.core.edit.operations import operation_from_dict
from medialedit.core.errors import MedialEditError, SessionError, shorten
from medialedit.core.files import check_regular_file, write_text_atomic

if TYPE_CHECKING:
    from medialedit.core.edit.document import EditDocument
    from medialedit.core.raster.image import MaskOptions

#: Format name and the newest session format version this code reads and writes.
SESSION_FORMAT = "medialedit-session"
SESSION_VERSION = 1

#: The largest session file read, in bytes (64 MiB).
MAX_SESSION_BYTES = 64 * 1024 * 1024


def read_session_json(name: str) -> Any:
    """The parsed JSON of a session file.

    Parameters
    ----------
    name : str
        The session file.

    Returns
    -------
    object
        What the JSON holds (not checked further).

    Raises
    ------
    SessionError
        With one line for a missing file, anything but a regular file, a file above :data:`MAX_SESSION_BYTES`,
        text that is not UTF-8 or not JSON, JSON nested too deeply, or a number of too many digits.
    """
    if not os.path.lexists(name):
        raise SessionError(f"cannot read session {name}: no such file")
    st = check_regular_file(name, SessionError, what="a session file")
    limit = MAX_SESSION_BYTES
    if st.st_size > limit:
        raise SessionError(f"session {name} is {st.st_size:,} bytes, above the limit of {limit:,} bytes")
    try:
        with open(name, "rb") as f:
            raw = f.read(limit + 1)  # the size may have lied (a growing file)
        if len(raw) > limit:
            raise SessionError(f"session {name} is above the limit of {limit:,} bytes")
        text = raw.decode("utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise SessionError(f"cannot read session {name}: {getattr(err, 'strerror', None) or err}") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise SessionError(f"session {name} is not valid JSON (line {err.lineno}): {err.msg}") from None
    except RecursionError:
        raise SessionError(f"session {name} is nested too deeply to be a session") from None
    except ValueError:  # a number of more digits than Python converts to int
        raise SessionError(f"session {name} holds a number with too many digits") from None


def sha256_of_file(path: str | os.PathLike[str]) -> str:
    """The SHA-256 of a file's bytes, as hexadecimal text.

    Parameters
    ----------
    path : str or os.PathLike
        The file.

    Returns
    -------
    str
        64 hexadecimal digits.
    """
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def find_source(source: Any, session: Path) -> str:
    """The source image file of a session, checked against its stored checksum.

    Parameters
    ----------
    source : object
        The session's ``"source"`` entry: ``{"path", "relative", "sha256"}``.
    session : Path
        The session file (the relative path starts from its folder).

    Returns
    -------
    str
        The path of the image whose checksum matches, the relative one first.

    Raises
    ------
    SessionError
        For a broken entry, a missing image, or an image that changed since the session was saved.
    """
    if not isinstance(source, dict) or not isinstance(source.get("sha256"), str):
        raise SessionError(f"session {session} has a broken source entry")
    candidates = []
    if isinstance(source.get("relative"), str):
        candidates.append(session.resolve().parent / source["relative"])
    if isinstance(source.get("path"), str):
        candidates.append(Path(source["path"]))
    existing = [c for c in candidates if c.is_file()]
    if not existing:
        name = source.get("path") or source.get("relative")
        raise SessionError(f"session {session}: the source image {shorten(name, 200)} is missing")
    for candidate in existing:
        if sha256_of_file(candidate) == source["sha256"]:
            return str(candidate)
    raise SessionError(
        f"session {session}: the source image {existing[0]} has changed since the session was saved "
        "(checksum mismatch)"
    )


def session_mask_options(value: Any, session: Path) -> MaskOptions:
    """The mask options stored in a session.

    Parameters
    ----------
    value : object
        The session's ``"mask_options"`` entry; None: the defaults.
    session : Path
        The session file, for the messages.

    Returns
    -------
    MaskOptions
        The options, checked.

    Raises
    ------
    SessionError
        For unknown keys or bad values.
    """
    from medialedit.core.raster import MaskOptions

    if value is None:
        return MaskOptions()
    names = {f.name for f in dataclasses.fields(MaskOptions)}
    if not isinstance(value, dict) or not set(value) <= names:
        raise SessionError(f"session {session} has broken mask options")
    try:
        return MaskOptions.from_dict(value)
    except MedialEditError as err:
        raise SessionError(f"session {session} has broken mask options: {err}") from None


def session_dict(doc: EditDocument) -> dict[str, Any]:
    """The session of a document as a JSON-ready dict.

    Parameters
    ----------
    doc : EditDocument
        The document.

    Returns
    -------
    dict
        Format name and version, canvas size, source (absolute path and SHA-256) or drawn polygon, mask
        options and the applied operations.
    """
    source = None
    if doc.source is not None and doc.source.path is not None:
        source = {"path": str(Path(doc.source.path).resolve()), "sha256": sha256_of_file(doc.source.path)}
    return {
        "format": SESSION_FORMAT,
        "version": SESSION_VERSION,
        "size": list(doc.size),
        "source": source,
        "mask_options": doc.mask_options.to_dict() if doc.mask_options is not None else None,
        "drawn": doc.drawn.tolist() if doc.drawn is not None else None,
        "operations": [op.as_dict() for op in doc.operations],
    }


def save_session(doc: EditDocument, path: str | os.PathLike) -> None:
    """Write a document's session as JSON, atomically, never onto its own source image.

    Parameters
    ----------
    doc : EditDocument
        The document.
    path : str or os.PathLike
        The session file; the source path is stored absolute and relative to its folder.

    Raises
    ------
    SessionError
        When the document has neither a source image file nor a drawn polygon.
    MedialEditError
        When the file cannot be written.
    """
    data = session_dict(doc)
    if doc.source is None and doc.drawn is None:
        raise SessionError("this document has neither a source image file nor a drawn polygon to save")
    if data["source"] is not None:
        folder = Path(path).resolve().parent
        data["source"]["relative"] = os.path.relpath(data["source"]["path"], folder)
    # the session must not replace its own source image (it could never be replayed)
    source = doc.source.path if doc.source is not None else None
    write_text_atomic(path, json.dumps(data, indent=1) + "\n", inputs=[source])


def load_session(
    document_class: type[EditDocument], path: str | os.PathLike, max_pixels: int | None = None
) -> EditDocument:
    """Read a session file and replay it, every failure as one :class:`SessionError` line.

    Parameters
    ----------
    document_class : type
        The document class (:class:`~medialedit.core.edit.document.EditDocument` or a subclass).
    path : str or os.PathLike
        The session file (see :func:`read_session_json`).
    max_pixels : int or None, default None
        The limit on the source image's or the drawn canvas's pixels; None: the images' default limit.

    Returns
    -------
    EditDocument
        The document with every operation of the session applied.

    Raises
    ------
    SessionError
        For an unreadable, oversized, broken or newer file, a missing or changed source image, or an
        operation that cannot be replayed.
    """
    from medialedit.core.raster import MaskError

    data = read_session_json(os.fspath(path))
    try:
        return _replay(document_class, data, Path(path), max_pixels)
    except SessionError:
        raise
    except MaskError as err:
        names = ", ".join(o.lstrip("-").replace("-", "_") for o in err.options)
        raise SessionError(
            f"session {path}: {err.finding} with the session's mask options (change {names} in its "
            "mask_options)"
        ) from None
    except MedialEditError as err:
        raise SessionError(f"session {path}: {err}") from None
    except RecursionError:
        raise SessionError(f"session {path} is nested too deeply") from None


def _replay(cls: type[EditDocument], data: Any, path: Path, max_pixels: int | None) -> EditDocument:
    """The document of a parsed session, its operations applied (see :func:`load_session`)."""
    if not isinstance(data, dict) or data.get("format") != SESSION_FORMAT:
        raise SessionError(f"{path} is not a medialedit session file")
    version = data.get("version")
    if not isinstance(version, int) or isinstance(version, bool) or version < 1:
        raise SessionError(f"session {path} has a broken format version: {shorten(version)}")
    if version > SESSION_VERSION:
        raise SessionError(
            f"session {path} has format version {shorten(version)}, newer than this medialedit reads "
            f"({SESSION_VERSION}): update medialedit"
        )
    rotations = session_rotations(data.get("operations"), path)
    source, drawn = data.get("source"), data.get("drawn")
    if source is not None:
        options = session_mask_options(data.get("mask_options"), path)
        doc = cls.from_image(find_source(source, path), options, max_pixels=max_pixels)
    elif drawn is not None:
        size = data.get("size")
        if not (isinstance(size, list) and len(size) == 2 and all(isinstance(v, int) for v in size)):
            raise SessionError(f"session {path} has a broken canvas size")
        doc = cls.from_polygon(drawn, size=(size[0], size[1]), max_pixels=max_pixels)
    else:
        raise SessionError(f"session {path} has neither a source image nor a drawn polygon")
    for i, rotation in enumerate(rotations):
        try:
            doc.apply(rotation)
        except MedialEditError as err:
            raise SessionError(f"session {path}: operation {i + 1} cannot be replayed: {err}") from None
    return doc


def session_rotations(ops: Any, path: Path) -> list[Rotation]:
    """The operations of a session as rotations.

    Parameters
    ----------
    ops : object
        The session's ``"operations"`` entry.
    path : Path
        The session file, for the messages.

    Returns
    -------
    list of Rotation, Bend or Reach
        The operations in order (an entry with a ``"kind"`` is read by
        :func:`~medialedit.core.edit.operations.operation_from_dict`).

    Raises
    ------
    SessionError
        Naming the first broken operation (not a dict of numbers with the keys of :meth:`Rotation.as_dict`).
    """
    if not isinstance(ops, list):
        raise SessionError(f"session {path} has no list of operations")
    rotations: list[Any] = []
    for i, op in enumerate(ops):
        if isinstance(op, dict) and "kind" in op:  # a bend or a reach (an entry without a kind is a rotation)
            try:
                rotations.append(operation_from_dict(op))
            except MedialEditError as err:
                raise SessionError(f"session {path}: operation {i + 1}: {err}") from None
            continue
        if not isinstance(op, dict) or not {"x", "y", "tx", "ty", "angle"} <= set(op) <= {
            "x", "y", "tx", "ty", "angle", "snap"
        }:
            raise SessionError(f"session {path}: operation {i + 1} is broken")
        if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in op.values()):
            raise SessionError(f"session {path}: operation {i + 1} has a non-numeric value")
        try:
            rotations.append(Rotation(**op))
        except MedialEditError as err:
            raise SessionError(f"session {path}: operation {i + 1}: {err}") from None
    return rotations
