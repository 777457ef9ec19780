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

from medialedit.core.files.paths import WriteError, check_regular_file, file_kind
from medialedit.core.files.transaction import STDOUT, Transaction, transaction, write_atomic, write_text_atomic

__all__ = [
    "STDOUT",
    "Transaction",
    "WriteError",
    "check_regular_file",
    "file_kind",
    "transaction",
    "write_atomic",
    "write_text_atomic",
]
