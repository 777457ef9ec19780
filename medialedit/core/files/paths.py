"""Checking paths: what a file is, whether it may be read or written, and what identifies it.

The reading rule (:func:`check_regular_file`) and the checks and file operations of the write transactions
(:mod:`medialedit.core.files.transaction`); the rules themselves are in :mod:`medialedit.core.files`.
"""

from __future__ import annotations

import errno
import os
import stat

from medialedit.core.errors import MedialEditError


class WriteError(MedialEditError):
    """An output cannot be written (refused path, missing folder, full disk); nothing new was written."""


def file_kind(mode: int) -> str:
    """What a file is, in words, for messages.

    Parameters
    ----------
    mode : int
        The file's ``st_mode``.

    Returns
    -------
    str
        "a regular file", "a folder", "a FIFO", "a device node", "a socket" or "not a regular file".
    """
    if stat.S_ISREG(mode):
        return "a regular file"
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device node"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def check_regular_file(path: str, error: type[Exception], *, what: str = "a file") -> os.stat_result:
    """``os.stat(path)`` when ``path`` is a regular file, checked before anything opens it.

    A FIFO with no writer would block an ``open`` forever, so the check uses only ``os.stat``.

    Parameters
    ----------
    path : str
        The file to read.
    error : type
        The :class:`~medialedit.core.errors.MedialEditError` subclass to raise.
    what : str
        What the file should be, for the message ("an image").

    Returns
    -------
    os.stat_result
        The file's status (its size, for example).

    Raises
    ------
    MedialEditError
        ``error`` with one line for a missing file, a symlink loop, a folder, FIFO, device or socket, or a
        path that cannot be examined.
    """
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise error(f"no such file: {path}") from None
    except OSError as err:
        if err.errno == errno.ELOOP:
            raise error(f"{path}: symlink loop") from None
        raise error(f"cannot read {path}: {err.strerror or err}") from None
    if not stat.S_ISREG(st.st_mode):
        raise error(f"{path} is {file_kind(st.st_mode)}, not {what}")
    return st


def _resolve(name: str, shown: str) -> tuple[str, os.stat_result | None]:
    """The real path an output goes to and the file now there (``None``: a new file); refuses the rest."""
    try:
        old: os.stat_result | None = os.stat(name)
    except FileNotFoundError:
        old = None
    except OSError as err:
        raise WriteError(f"cannot write {shown}: {_reason(err)}") from None
    if old is not None and not stat.S_ISREG(old.st_mode):
        raise WriteError(f"cannot write {shown}: it is {file_kind(old.st_mode)}, not a regular file")
    if old is not None and not old.st_mode & stat.S_IWUSR:
        raise WriteError(f"cannot write {shown}: the file is read-only")
    real = os.path.realpath(name)
    folder = os.path.dirname(real)
    if not os.path.isdir(folder):
        shown_folder = os.path.dirname(name) or "."
        raise WriteError(f"cannot write {shown}: folder {shown_folder} does not exist")
    return real, old


def _keys(name: str, real: str | None = None, old: os.stat_result | None = None) -> list[object]:
    """What identifies a file: its resolved path and, when it exists, its device and inode."""
    keys: list[object] = [os.path.normcase(real if real is not None else os.path.realpath(name))]
    if old is None:
        try:
            old = os.stat(name)
        except OSError:
            old = None
    if old is not None:
        keys.append((old.st_dev, old.st_ino))
    return keys


def _set_mode(fd: int, old: os.stat_result | None) -> None:
    """A new file's mode from the umask; a replaced file's mode (and, as root, owner) from the old file."""
    if old is None:
        os.fchmod(fd, 0o666 & ~_umask())
        return
    if hasattr(os, "geteuid") and os.geteuid() == 0 and hasattr(os, "fchown"):
        os.fchown(fd, old.st_uid, old.st_gid)
    os.fchmod(fd, stat.S_IMODE(old.st_mode))


def _umask() -> int:
    """The process's umask, read without changing it where the system allows (Linux), else by setting it."""
    try:
        with open("/proc/self/status", encoding="ascii", errors="replace") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _reason(err: OSError) -> str:
    if err.errno == errno.ELOOP:
        return "symlink loop"
    if err.errno == errno.ENOTDIR:
        return "a part of the path is not a folder"
    return err.strerror or str(err)


def _remove_quietly(path: str) -> None:
    try:
        os.unlink(path)
    except OSError:
        pass


__all__ = ["WriteError", "check_regular_file", "file_kind"]
