"""Work off the UI thread: a job runs a function on the global QThreadPool and reports back on the UI thread.

The function must not touch widgets; its result (or the exception it raised) arrives through queued signals,
so the window stays responsive while the core traces, skeletonizes or renders a big image.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QObject, QRunnable, QThreadPool, Signal


class _Signals(QObject):
    done = Signal(object)
    failed = Signal(object)


class Job(QRunnable):
    """``fn()`` on a pool thread; ``signals.done(result)`` or ``signals.failed(exception)`` on the UI thread."""

    def __init__(self, fn: Callable[[], object]) -> None:
        super().__init__()
        self.fn = fn
        self.signals = _Signals()  # created on the UI thread, so its slots run there
        self.setAutoDelete(False)

    def run(self) -> None:  # noqa: D102
        try:
            result = self.fn()
        except BaseException as err:  # noqa: BLE001 - everything goes back to the UI thread
            self.signals.failed.emit(err)
        else:
            self.signals.done.emit(result)


class JobRunner(QObject):
    """Starts jobs and keeps them alive until they report; ``busy_changed(bool)`` while any is running."""

    busy_changed = Signal(bool)

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._running: set[Job] = set()
        self.pool = QThreadPool.globalInstance()

    @property
    def busy(self) -> bool:
        return bool(self._running)

    def start(
        self,
        fn: Callable[[], object],
        on_done: Callable[[object], None],
        on_failed: Callable[[BaseException], None],
    ) -> Job:
        """Run ``fn`` off the UI thread, then ``on_done(result)`` or ``on_failed(err)`` on the UI thread."""
        job = Job(fn)
        was_busy = self.busy
        self._running.add(job)

        def finish(callback, value):
            self._running.discard(job)
            try:
                callback(value)
            finally:
                if not self.busy:
                    self.busy_changed.emit(False)

        job.signals.done.connect(lambda r: finish(on_done, r))
        job.signals.failed.connect(lambda e: finish(on_failed, e))
        if not was_busy:
            self.busy_changed.emit(True)
        self.pool.start(job)
        return job
