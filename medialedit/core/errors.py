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


def shorten(value: object, limit: int = 40) -> str:
    """``value`` as short text for a message: a huge number or string is never echoed in full.

    Numbers are shown with ``str``, anything else with ``repr``, cut to ``limit`` characters with an ellipsis.

    Parameters
    ----------
    value : object
        What to show.
    limit : int
        The most characters kept before the ellipsis.

    Returns
    -------
    str
        The text, with the total length in characters after the ellipsis when it was cut.
    """
    try:
        text = str(value) if isinstance(value, int | float) and not isinstance(value, bool) else repr(value)
    except ValueError:  # an integer beyond Python's limit on digits converted to text
        bits = value.bit_length() if isinstance(value, int) else 0
        return f"a number of about {int(bits * 0.30103)} digits"
    if len(text) <= limit:
        return text
    return f"{text[:limit]}... ({len(text)} characters)"
