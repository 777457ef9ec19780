"""Work off the UI thread: a job runs a function on the global QThreadPool and reports back on the UI thread.

The function must not touch widgets; its result (or the exception it raised) arrives through queued signals,
so the window stays responsive while the core traces, skeletonizes or renders a big image. A job started with
``progress=True`` is given a ``report(fraction)`` callable: each report records how far it got (the window's
progress bar reads it) and is where a cancelled job stops (it raises :class:`Cancelled`). A cancelled job is
forgotten at once: its result, should it still come, is dropped, so the document stays as it was.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from PySide6.QtCore import QObject, QThreadPool, Signal

RETIRED = 64  # finished jobs kept alive (their signal objects only)


class Cancelled(Exception):  # noqa: N818 - what happened, not an error
    """Raised in a job's thread at its next progress report after the user cancelled it."""


class _Signals(QObject):
    done = Signal(object)
    failed = Signal(object)


class Job:
    """``fn()`` (or ``fn(report)``) on a pool thread; ``signals.done(result)`` or ``signals.failed(exception)``
    on the UI thread.

    Not a QRunnable of its own: the pool runs :meth:`run` as a plain callable and owns nothing of ours, so no
    Qt object is deleted while a worker still uses it.
    """

    def __init__(self, fn: Callable[..., object], title: str = "", progress: bool = False) -> None:
        self.fn: Callable[..., object] | None = fn
        self.title = title
        self.with_progress = progress
        self.fraction = 0.0  # written by the worker, read by the UI thread (a float: no lock needed)
        self.cancelled = False
        self.started = time.perf_counter()
        self.callbacks: tuple | None = None  # (on_done, on_failed, on_cancelled) until the job has reported
        self.signals = _Signals()  # created on the UI thread, so its slots run there

    def report(self, fraction: float) -> None:
        """Called by the work: ``fraction`` (0 to 1) is done. Raises :class:`Cancelled` once cancelled."""
        if self.cancelled:
            raise Cancelled
        self.fraction = min(1.0, max(self.fraction, float(fraction)))

    @property
    def elapsed(self) -> float:
        """Seconds since the job started."""
        return time.perf_counter() - self.started

    def run(self) -> None:
        fn = self.fn
        try:
            if fn is None or self.cancelled:
                raise Cancelled
            result = fn(self.report) if self.with_progress else fn()
        except Cancelled:
            return  # the runner forgot the job when it was cancelled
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
        job.callbacks = None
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

    @property
    def current(self) -> Job | None:
        """The job the progress bar shows: the latest blocking one, else the latest one (None when idle)."""
        blocking = [job for job, b in self._running.items() if b]
        jobs = blocking or list(self._running)
        return jobs[-1] if jobs else None

    def start(
        self,
        fn: Callable[..., object],
        on_done: Callable[[object], None],
        on_failed: Callable[[BaseException], None],
        *,
        blocking: bool = True,
        title: str = "",
        progress: bool = False,
        on_cancelled: Callable[[], None] | None = None,
    ) -> Job:
        """Run ``fn`` off the UI thread, then ``on_done(result)`` or ``on_failed(err)`` on the UI thread.

        Parameters
        ----------
        fn : callable
            The work: ``fn()``, or ``fn(report)`` with ``progress``.
        on_done, on_failed : callable
            What to do with the result or the exception, on the UI thread.
        blocking : bool
            The job changes the document: no edits meanwhile.
        title : str
            What the progress bar says (e.g. "Opening horse.png").
        progress : bool
            Give ``fn`` the job's :meth:`Job.report`.
        on_cancelled : callable, optional
            Called on the UI thread when the user cancels the job.
        """
        job = Job(fn, title, progress)
        was_busy, was_active = self.busy, self.active
        self._running[job] = blocking
        # the callbacks live on the job, not in the slots' closures, so that a finished job lets go of them
        # (they hold documents and pictures) while its signal object is kept alive
        job.callbacks = (on_done, on_failed, on_cancelled)

        def finish(which: int, value):
            if job not in self._running:  # cancelled meanwhile: the result is dropped
                return
            callback = job.callbacks[which] if job.callbacks is not None else None
            self._forget(job, lambda: callback(value) if callback is not None else None)

        job.signals.done.connect(lambda r: finish(0, r))
        job.signals.failed.connect(lambda e: finish(1, e))
        if blocking and not was_busy:
            self.busy_changed.emit(True)
        if not was_active:
            self.active_changed.emit(True)
        self.pool.start(job.run)
        return job

    def cancel(self, job: Job | None = None) -> bool:
        """Cancel ``job`` (by default :attr:`current`): it is forgotten now and stops at its next report.

        Returns
        -------
        bool
            Whether a running job was cancelled.
        """
        job = self.current if job is None else job
        if job is None or job not in self._running:
            return False
        job.cancelled = True
        callback = job.callbacks[2] if job.callbacks is not None else None
        self._forget(job, callback)
        return True

    def _forget(self, job: Job, then: Callable[[], object] | None) -> None:
        blocking = self._running.pop(job)
        self._retire(job)
        try:
            if then is not None:
                then()
        finally:
            if blocking and not self.busy:
                self.busy_changed.emit(False)
            if not self.active:
                self.active_changed.emit(False)


__all__ = ["Cancelled", "Job", "JobRunner"]
