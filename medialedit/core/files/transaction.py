"""Write transactions: outputs staged beside their targets, then renamed into place together.

The rules are in :mod:`medialedit.core.files`; the path checks in :mod:`medialedit.core.files.paths`.
"""

from __future__ import annotations

import contextvars
import io
import os
import secrets
import sys
import tempfile
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

from medialedit.core.files.paths import WriteError, _keys, _reason, _remove_quietly, _resolve, _set_mode

#: The name that means standard output on the command line.
STDOUT = "-"

_CURRENT: contextvars.ContextVar[Transaction | None] = contextvars.ContextVar("medialedit_transaction", default=None)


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


__all__ = ["STDOUT", "Transaction", "WriteError", "transaction", "write_atomic", "write_text_atomic"]
