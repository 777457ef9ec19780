"""The edit stage: the document being edited (source, figure, skeleton), its history of rotations, sessions.

Public surface: :class:`EditDocument` (what the editor and the CLI act on: open, apply, undo, save and load a
session), :class:`Rotation` (one bend at a joint, as recorded) and :class:`Step` (a rotation with the figure
and skeleton it produced), :class:`Bend` and :class:`Reach` (the chained operations, one step each, with
:func:`begin_bend` and :func:`begin_reach` for an editor's preview), and the session format's name and
version. Uses the stages below it.
"""

from medialedit.core.edit.document import SESSION_FORMAT, SESSION_VERSION, EditDocument, Rotation, Step
from medialedit.core.edit.operations import Bend, Reach, begin_bend, begin_reach

__all__ = ["SESSION_FORMAT", "SESSION_VERSION", "Bend", "EditDocument", "Reach", "Rotation", "Step", "begin_bend",
           "begin_reach"]
