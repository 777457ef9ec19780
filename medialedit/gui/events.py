"""The view model's change events: plain Python callbacks, no Qt.

Each part of the :class:`~medialedit.gui.model.ViewerModel` announces what changed through an :class:`Event`;
:class:`~medialedit.gui.signals.ModelSignals` turns them into Qt signals for the widgets, and tests listen to
them directly.
"""

from __future__ import annotations

from collections.abc import Callable

#: The events of a :class:`ModelEvents`, in the order a new document announces them.
EVENT_NAMES: tuple[str, ...] = (
    "selection_changed",
    "hover_changed",
    "preview_changed",
    "prune_changed",
    "document_changed",
    "image_changed",
    "layers_changed",
    "draw_changed",
    "mode_changed",
)


class Event:
    """A list of callbacks, called in the order they were connected each time the event is emitted."""

    def __init__(self, name: str = "") -> None:
        self.name = name
        self._callbacks: list[Callable[..., object]] = []

    def connect(self, callback: Callable[..., object]) -> None:
        """Call ``callback(*args)`` on every :meth:`emit` from now on.

        Parameters
        ----------
        callback : callable
            Called with the arguments given to :meth:`emit`.
        """
        self._callbacks.append(callback)

    def disconnect(self, callback: Callable[..., object]) -> None:
        """Stop calling ``callback`` (a callback never connected is ignored).

        Parameters
        ----------
        callback : callable
            A callback given to :meth:`connect`.
        """
        if callback in self._callbacks:
            self._callbacks.remove(callback)

    def emit(self, *args: object) -> None:
        """Call every connected callback with ``args``.

        Parameters
        ----------
        *args : object
            What the callbacks receive.
        """
        for callback in list(self._callbacks):
            callback(*args)

    def __len__(self) -> int:
        return len(self._callbacks)


class ModelEvents:
    """One :class:`Event` per name of :data:`EVENT_NAMES`, as attributes (``events.document_changed``)."""

    selection_changed: Event
    hover_changed: Event
    preview_changed: Event
    prune_changed: Event
    document_changed: Event
    image_changed: Event
    layers_changed: Event
    draw_changed: Event
    mode_changed: Event

    def __init__(self) -> None:
        for name in EVENT_NAMES:
            setattr(self, name, Event(name))


__all__ = ["EVENT_NAMES", "Event", "ModelEvents"]
