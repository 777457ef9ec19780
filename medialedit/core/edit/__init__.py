"""The edit stage: the document being edited (source, figure, skeleton), its history of rotations, sessions.

Public surface: :class:`EditDocument` (what the editor and the CLI act on: open, apply, undo, save and load a
session), :class:`Rotation` (one bend at a joint, as recorded) and :class:`Step` (a rotation with the figure
and skeleton it produced), and the session format's name and version. Uses the stages below it.
"""

from medialedit.core.edit.document import SESSION_FORMAT, SESSION_VERSION, EditDocument, Rotation, Step

__all__ = ["SESSION_FORMAT", "SESSION_VERSION", "EditDocument", "Rotation", "Step"]
