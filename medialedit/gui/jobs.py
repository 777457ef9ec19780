"""Work off the UI thread: a job runs a function on the global QThreadPool and reports back on the UI thread.

The function must not touch widgets; its result (or the exception it raised) arrives through queued signals,
so the window stays responsive while the core traces, skeletonizes or renders a big image.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QObject, QThreadPool, Signal

RETIRED = 64  # finished jobs kept alive (their signal objects only)


class _Signals(QObject):
    done = Signal(object)
    failed = Signal(object)


class Job:
    """``fn()`` on a pool thread; ``signals.done(result)`` or ``signals.failed(exception)`` on the UI thread.

    Not a QRunnable of its own: the pool runs :meth:`run` as a plain callable and owns nothing of ours, so no
    Qt object is deleted while a worker still uses it.
    """

    def __init__(self, fn: Callable[[], object]) -> None:
        self.fn = fn
        self.callbacks: tuple | None = None  # (on_done, on_failed) until the job has reported
        self.signals = _Signals()  # created on the UI thread, so its slots run there

    def run(self) -> None:
        try:
            result = self.fn()
        except BaseException as err:  # noqa: BLE001 - everything goes back to the UI thread
            self.signals.failed.emit(err)
        else:
            self.signals.done.emit(result)


def _disconnect(signals: _Signals) -> None:
    for signal in (signals.done, signals.failed):
        try:
            signal.disconnect()
        except (RuntimeError, TypeError):  # nothing connected
            pass


class JobRunner(QObject):
    """Starts jobs and keeps them alive until they report.

    A *blocking* job (one that changes the document) makes the runner :attr:`busy`: the window then takes no
    edits. A non-blocking one (a picture being rendered) only shows the busy indicator. ``busy_changed(bool)``
    and ``active_changed(bool)`` tell when those states change.
    """

    busy_changed = Signal(bool)
    active_changed = Signal(bool)

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._running: dict[Job, bool] = {}
        self._retired: list[Job] = []
        self.pool = QThreadPool.globalInstance()

    def _retire(self, job: Job) -> None:
        """Keep a finished job's signal object alive for a while, so that it is deleted on this thread long after
        its worker has returned (never on the worker); drop its function, and with it the data it holds.

        A job leaving the list is disconnected: its slots (closures that refer to the job) are held by the
        signal object on the C++ side, a cycle that Python's garbage collector cannot see, so the job, its
        signal object and everything the slots refer to would live for ever."""
        job.fn = None
        self._retired.append(job)
        for old in self._retired[:-RETIRED]:
            _disconnect(old.signals)
        del self._retired[:-RETIRED]

    @property
    def busy(self) -> bool:
        """A blocking job is running."""
        return any(self._running.values())

    @property
    def active(self) -> bool:
        """Any job is running."""
        return bool(self._running)

    def start(
        self,
        fn: Callable[[], object],
        on_done: Callable[[object], None],
        on_failed: Callable[[BaseException], None],
        *,
        blocking: bool = True,
    ) -> Job:
        """Run ``fn`` off the UI thread, then ``on_done(result)`` or ``on_failed(err)`` on the UI thread."""
        job = Job(fn)
        was_busy, was_active = self.busy, self.active
        self._running[job] = blocking
        # the callbacks live on the job, not in the slots' closures, so that a finished job lets go of them
        # (they hold documents and pictures) while its signal object is kept alive
        job.callbacks = (on_done, on_failed)

        def finish(which: int, value):
            self._running.pop(job, None)
            callback = job.callbacks[which]
            job.callbacks = None
            self._retire(job)
            try:
                callback(value)
            finally:
                if blocking and not self.busy:
                    self.busy_changed.emit(False)
                if not self.active:
                    self.active_changed.emit(False)

        job.signals.done.connect(lambda r: finish(0, r))
        job.signals.failed.connect(lambda e: finish(1, e))
        if blocking and not was_busy:
            self.busy_changed.emit(True)
        if not was_active:
            self.active_changed.emit(True)
        self.pool.start(job.run)
        return job
