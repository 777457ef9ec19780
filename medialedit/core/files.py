"""Writing files: every output is staged in a temporary file beside its target, then renamed over it.

One file or several, a write is a :class:`Transaction`: all its outputs are staged first, then renamed into
place together; when anything fails, the staged files are removed and every earlier file is left intact.
:func:`write_atomic` joins the transaction opened by :func:`transaction` around it, or makes a transaction of
its own. The rules, the same for the command line and the editor's exports:

- only regular files are written: a folder, device node, FIFO or socket at the path is refused;
- a symbolic link is followed: its target is replaced atomically and the link stays (a dangling link
  creates its target; a link loop is refused);
- an output that is the same file as an input, or as another output of the transaction, is refused;
- a new file gets mode ``0o666 & ~umask``; a replaced file keeps its mode, and, when running as root, its
  owner and group; an existing read-only file (no write permission for its owner) is refused;
- with ``stdout="-"`` (the command line), an output named ``-`` goes to standard output, after the files.

Reading has one rule here too: :func:`check_regular_file` refuses anything but a regular file before it is
opened (a FIFO with no writer would block forever), and names a symlink loop as such.
"""

from __future__ import annotations

import contextvars
import errno
import io
import os
import secrets
import stat
import sys
import tempfile
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

from medialedit.core.errors import MedialEditError

#: The name that means standard output on the command line.
STDOUT = "-"

_CURRENT: contextvars.ContextVar[Transaction | None] = contextvars.ContextVar("medialedit_transaction", default=None)


class WriteError(MedialEditError):
    """An output cannot be written (refused path, missing folder, full disk); nothing new was written."""


@dataclass
class _Target:
    """A checked output: what the user named, where it really goes, and the file it replaces."""

    shown: str
    real: str  # the resolved path, or STDOUT
    old: os.stat_result | None
    tmp: str | None = None
    data: bytes | None = None


class Transaction:
    """Outputs written all together or not at all (see the module's docstring for the rules).

    Parameters
    ----------
    inputs : iterable of str or os.PathLike
        Files that no output may be (the command's inputs).
    stdout : str, optional
        The output name that means standard output (the command line passes ``"-"``); by default none.
    """

    def __init__(self, inputs: Iterable[str | os.PathLike[str]] = (), *, stdout: str | None = None) -> None:
        self._stdout = stdout
        self._inputs: dict[object, str] = {}
        self._reserved: dict[str, _Target] = {}
        self._keys: dict[object, str] = {}
        self._staged: list[_Target] = []
        self._finished = False
        for path in inputs:
            self.add_input(path)

    def add_input(self, path: str | os.PathLike[str] | None) -> None:
        """Record ``path`` as an input: no output may be the same file.

        Parameters
        ----------
        path : str or os.PathLike or None
            The input file (``None`` is ignored).

        Raises
        ------
        WriteError
            When an output already reserved is that file.
        """
        if path is None:
            return
        name = os.fspath(path)
        for key in _keys(name):
            if key in self._keys:
                raise WriteError(f"cannot write {self._keys[key]}: it is the input {name}")
            self._inputs[key] = name

    def reserve(self, path: str | os.PathLike[str], label: str | None = None) -> None:
        """Check an output now, before anything is computed, and remember it for :meth:`write`.

        Parameters
        ----------
        path : str or os.PathLike
            The output.
        label : str, optional
            The option that named it (``"--json"``), for the messages.

        Raises
        ------
        WriteError
            When the output is refused (see the module's docstring) or is named twice.
        """
        name = os.fspath(path)
        self._reserved[name] = self._check(name, label)

    def write(self, path: str | os.PathLike[str], write: Callable[[BinaryIO], object]) -> Path:
        """Stage one output: call ``write(f)`` on a temporary binary file beside the target.

        Parameters
        ----------
        path : str or os.PathLike
            The output (reserved before or not).
        write : callable
            Called once with the open temporary file (binary, write mode).

        Returns
        -------
        Path
            ``path``; the file appears there when the transaction commits.

        Raises
        ------
        WriteError
            When the output is refused or cannot be staged; any other exception from ``write`` propagates.
        """
        if self._finished:
            raise WriteError("internal: this transaction is already finished")
        name = os.fspath(path)
        target = self._reserved.pop(name, None) or self._check(name, None)
        if target.real == STDOUT:
            buffer = io.BytesIO()
            write(buffer)
            target.data = buffer.getvalue()
        else:
            _stage(target, write)
        self._staged.append(target)
        return Path(name)

    def commit(self) -> None:
        """Rename every staged file onto its target, then write the standard-output part, if any.

        Raises
        ------
        WriteError
            When a rename fails; the targets already replaced are restored and the staged files removed.
        """
        self._finished = True
        files = [t for t in self._staged if t.real != STDOUT]
        backups = [_backup(t) for t in files]
        done: list[tuple[_Target, str | None]] = []
        try:
            for target, backup in zip(files, backups, strict=True):
                os.replace(target.tmp, target.real)  # type: ignore[arg-type]
                target.tmp = None
                done.append((target, backup))
        except OSError as err:
            for target, backup in reversed(done):
                _restore(target, backup)
            self.rollback()
            raise WriteError(f"cannot write {target.shown}: {err.strerror or err}") from None
        finally:
            for backup in backups:
                if backup is not None:
                    _remove_quietly(backup)
        for target in self._staged:
            if target.real == STDOUT and target.data is not None:
                _to_stdout(target.data)

    def rollback(self) -> None:
        """Remove every staged file; the targets are left as they were."""
        self._finished = True
        for target in self._staged:
            if target.tmp is not None:
                _remove_quietly(target.tmp)
                target.tmp = None

    def _check(self, name: str, label: str | None) -> _Target:
        shown = f"{label} {name}" if label else name
        if name == "":
            raise WriteError(f"{label or 'an output'}: the file name is empty")
        if self._stdout is not None and name == self._stdout:
            key: object = ("stdout",)
            if key in self._keys:
                raise WriteError(f"cannot write {shown}: only one output can go to standard output")
            self._keys[key] = shown
            return _Target(shown, STDOUT, None)
        real, old = _resolve(name, shown)
        for key in _keys(name, real, old):
            if key in self._inputs:
                raise WriteError(f"cannot write {shown}: it is the input {self._inputs[key]}")
            if key in self._keys and self._keys[key] != shown:
                raise WriteError(f"cannot write {shown}: it is the same file as {self._keys[key]}")
            if key in self._keys:
                raise WriteError(f"cannot write {shown}: it is named twice")
        for key in _keys(name, real, old):
            self._keys[key] = shown
        return _Target(shown, real, old)


@contextmanager
def transaction(
    inputs: Iterable[str | os.PathLike[str] | None] = (), *, stdout: str | None = None
) -> Iterator[Transaction]:
    """A :class:`Transaction` that every :func:`write_atomic` inside the ``with`` block joins.

    It commits when the block ends normally and rolls back when it raises. Inside another transaction,
    the inner one is the outer one (its inputs are added; it commits with the outer).

    Parameters
    ----------
    inputs : iterable of str or os.PathLike
        Files no output may be (``None`` entries are ignored).
    stdout : str, optional
        The output name that means standard output (``"-"`` on the command line).

    Yields
    ------
    Transaction
        The transaction, for :meth:`Transaction.reserve` and :meth:`Transaction.add_input`.
    """
    outer = _CURRENT.get()
    if outer is not None:
        for path in inputs:
            outer.add_input(path)
        yield outer
        return
    tx = Transaction([p for p in inputs if p is not None], stdout=stdout)
    token = _CURRENT.set(tx)
    try:
        yield tx
    except BaseException:
        tx.rollback()
        raise
    finally:
        _CURRENT.reset(token)
    tx.commit()


def write_atomic(
    path: str | os.PathLike[str],
    write: Callable[[BinaryIO], object],
    *,
    inputs: Iterable[str | os.PathLike[str] | None] = (),
) -> Path:
    """Call ``write(f)`` on a temporary binary file beside ``path``, then rename it onto ``path``.

    Inside :func:`transaction`, the file is staged and renamed when the transaction commits.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write; its folder must exist. A symbolic link is followed.
    write : callable
        Called once with the open temporary file (binary, write mode); whatever it returns is ignored.
    inputs : iterable of str or os.PathLike
        Files ``path`` must not be (for example the image a document was read from).

    Returns
    -------
    Path
        ``path`` as a :class:`~pathlib.Path`.

    Raises
    ------
    WriteError
        A :class:`MedialEditError` with a one-line message when the path is refused (see the module's
        docstring), the folder is missing or not writable, or the disk is full; the earlier file at
        ``path``, if any, is left untouched. Any other exception from ``write`` propagates after the
        temporary file is removed.
    """
    with transaction(inputs) as tx:
        return tx.write(path, write)


def write_text_atomic(
    path: str | os.PathLike[str], text: str, *, inputs: Iterable[str | os.PathLike[str] | None] = ()
) -> Path:
    """Write ``text`` as UTF-8 to ``path`` atomically (see :func:`write_atomic`).

    Parameters
    ----------
    path : str or os.PathLike
        The file to write.
    text : str
        The whole content.
    inputs : iterable of str or os.PathLike
        Files ``path`` must not be.

    Returns
    -------
    Path
        ``path`` as a :class:`~pathlib.Path`.

    Raises
    ------
    WriteError
        When the file cannot be written (see :func:`write_atomic`).
    """
    data = text.encode("utf-8")
    return write_atomic(path, lambda f: f.write(data), inputs=inputs)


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


def _stage(target: _Target, write: Callable[[BinaryIO], object]) -> None:
    folder = os.path.dirname(target.real)
    prefix = f".{os.path.basename(target.real)[:120]}."
    try:
        fd, tmp = tempfile.mkstemp(prefix=prefix, suffix=".tmp", dir=folder)
    except OSError as err:
        raise WriteError(f"cannot write {target.shown}: {_reason(err)}") from None
    target.tmp = tmp
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            _set_mode(f.fileno(), target.old)
            os.fsync(f.fileno())
    except OSError as err:
        _remove_quietly(tmp)
        target.tmp = None
        raise WriteError(f"cannot write {target.shown}: {_reason(err)}") from None
    except BaseException:
        _remove_quietly(tmp)
        target.tmp = None
        raise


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


def _backup(target: _Target) -> str | None:
    """A hard link to the file a commit replaces, to restore it if a later rename fails (``None``: none)."""
    if target.old is None:
        return None
    folder, base = os.path.split(target.real)
    backup = os.path.join(folder, f".{base[:120]}.{secrets.token_hex(6)}.bak")
    try:
        os.link(target.real, backup)
    except OSError:
        return None  # no hard links here (or the file went away): the restore is best effort
    return backup


def _restore(target: _Target, backup: str | None) -> None:
    try:
        if backup is not None:
            os.replace(backup, target.real)
        elif target.old is None:
            os.unlink(target.real)
    except OSError:
        pass


def _to_stdout(data: bytes) -> None:
    sys.stdout.flush()
    buffer = getattr(sys.stdout, "buffer", None)
    if buffer is not None:
        buffer.write(data)
        buffer.flush()
    else:  # a text stream without bytes (a test's capture)
        sys.stdout.write(data.decode("utf-8", errors="replace"))
        sys.stdout.flush()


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

