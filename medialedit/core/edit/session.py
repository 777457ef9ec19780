"""Session files as input: the checks made before a session is replayed.

A session file is read only when it is a regular file (checked with ``os.stat`` before it is opened, so that a
FIFO cannot block) of at most :data:`MAX_SESSION_BYTES`; its JSON may not nest deeper than Python parses nor
hold numbers of more digits than Python converts. A drawn polygon's canvas has the images' pixel limit. The
source image is found beside the session or at its absolute path, and checked by its SHA-256.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from medialedit.core.errors import DeformationError, MedialEditError, SessionError, shorten
from medialedit.core.files import check_regular_file

if TYPE_CHECKING:
    from medialedit.core.raster.image import MaskOptions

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


def check_canvas(w: int, h: int, max_pixels: int | None) -> None:
    """Refuse a canvas above the pixel limit, before anything is allocated.

    Parameters
    ----------
    w, h : int
        The canvas size in pixels.
    max_pixels : int or None
        The limit on w x h; None: the images' limit, :data:`~medialedit.core.raster.image.MAX_PIXELS`.

    Raises
    ------
    DeformationError
        When w x h is above the limit (huge sizes are not echoed in full).
    """
    from medialedit.core.raster.image import MAX_PIXELS

    limit = MAX_PIXELS if max_pixels is None else int(max_pixels)
    if w * h > limit:
        raise DeformationError(
            f"a canvas of {shorten(w)} x {shorten(h)} pixels is above the limit of {limit:,} pixels"
        )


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
