"""Errors that are the user's to fix: each carries a one-line message meant for a person.

The CLI turns any :class:`MedialEditError` into that line on stderr and exit status 2; the editor shows it
in a message box and leaves the document as it was. Anything else is an internal error (exit status 1).
"""


class MedialEditError(Exception):
    """Bad input or a refused operation; ``str(err)`` is one line for the user."""


class ImageError(MedialEditError):
    """The file cannot be read as an image, or its mask is unusable (empty, full, too large)."""


class FigureError(MedialEditError):
    """The figure (a traced or drawn polygon) cannot be used: degenerate, zero area, bad coordinates."""


class SkeletonError(MedialEditError):
    """The skeleton cannot be built or queried (for example a point far from any skeleton)."""


class DeformationError(MedialEditError):
    """A rotation is refused: the joint lies on a loop around a hole, a bad angle, nothing loaded."""


class SessionError(MedialEditError):
    """A session file is broken, of a newer format, or does not match its source image."""
