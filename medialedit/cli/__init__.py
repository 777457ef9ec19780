"""The command line: ``medialedit [FILE]`` opens the editor, ``medialedit SUBCOMMAND ...`` runs headless.

Every module of this package that defines ``register(subparsers)`` adds one or more subcommands; each
subcommand's parser gets ``func(args) -> int`` through ``set_defaults``. Errors: a
:class:`~medialedit.core.errors.MedialEditError` (bad input, refused operation) prints one line on stderr and
exits with status 2; anything else is an internal error: one line, exit status 1 (``MEDIALEDIT_DEBUG=1``
shows the traceback). When the reader of standard output goes away (``... --json - | head -c 20``), the
command stops quietly with status 141, as a process ended by SIGPIPE reports in the shell.
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import sys
from collections.abc import Sequence

from medialedit import __version__
from medialedit._native import description as core_description
from medialedit.core.errors import MedialEditError
from medialedit.core.files import check_regular_file

PROG = "medialedit"
#: The exit status after a closed pipe on standard output (128 + SIGPIPE).
EXIT_BROKEN_PIPE = 141
#: The longest argument-parsing message echoed (an argument of a million characters is not).
_MAX_MESSAGE = 300


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        text = " ".join(message.split())
        if len(text) > _MAX_MESSAGE:
            text = text[:_MAX_MESSAGE] + "..."
        sys.stderr.write(f"{self.prog}: error: {text}\n")
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    """The parser of all subcommands, discovered from the modules of this package."""
    parser = _Parser(
        prog=PROG,
        description="Bend objects in raster images at their joints. With no subcommand, "
        "opens the editor (on FILE, or on the bundled example).",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}, {core_description()}")
    subparsers = parser.add_subparsers(title="subcommands", metavar="SUBCOMMAND", parser_class=_Parser)
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        register = getattr(module, "register", None)
        if register is not None:
            register(subparsers)
    return parser


def _open_editor(argv: Sequence[str]) -> int:
    if len(argv) > 1:
        sys.stderr.write(f"{PROG}: error: the editor takes one file at most (see '{PROG} --help')\n")
        return 2
    path = argv[0] if argv else None
    if path is not None:
        try:
            check_regular_file(path, MedialEditError, what="an image or session file")
        except MedialEditError as err:
            from medialedit.gui.app import startup_error  # also in a box when started from a file manager

            return startup_error(_one_line(err))
    from medialedit.gui.app import run_editor

    return run_editor(path)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (0 ok, 1 internal error, 2 bad input)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        parser = build_parser()
        commands: set[str] = set()
        for action in parser._subparsers._group_actions if parser._subparsers else []:
            commands.update(getattr(action, "choices", {}) or {})
        if not argv or (argv[0] not in commands and not argv[0].startswith("-")):
            return _open_editor(argv)
        args = parser.parse_args(argv)
        if not hasattr(args, "func"):
            parser.print_help()
            return 2
        status = int(args.func(args) or 0)
        sys.stdout.flush()
        return status
    except BrokenPipeError:
        _silence_stdout()
        return EXIT_BROKEN_PIPE
    except MedialEditError as err:
        sys.stderr.write(f"{PROG}: error: {_one_line(err)}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write(f"{PROG}: interrupted\n")
        return 130
    except SystemExit as exc:
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    except Exception as err:  # noqa: BLE001 - the last line of defence for a user
        if os.environ.get("MEDIALEDIT_DEBUG"):
            raise
        sys.stderr.write(f"{PROG}: internal error: {type(err).__name__}: {_one_line(err)}\n")
        return 1


def _silence_stdout() -> None:
    """Point standard output at the null device, so that the interpreter's last flush cannot fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass  # not a real file (a test's capture): nothing will be flushed to a pipe


def _one_line(err: BaseException) -> str:
    text = " ".join(str(err).split())
    return text or type(err).__name__


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
