"""Where runs execute: a local pool of warm single-use processes, or a Dask cluster.

Both back ends run every seeded plan in a process that has run no other plan
(OMPL seeds once per process), forked warm from a fork server
(``warm_processes``), so the same specs give the same records.

Local pool
    ``jobs`` workers run at once; warm spares are forked ahead of time (never
    more than the runs still queued), so a finished worker is replaced
    without waiting. (``ProcessPoolExecutor(max_tasks_per_child=1)`` forks
    the replacement only after the old worker has exited, which measured
    tens of milliseconds per run.) See ``motionlab.scenarios.benchmark.throughput``.
Dask
    ``--dask ADDRESS`` connects to a running scheduler; ``--dask local``
    starts a ``LocalCluster`` on 127.0.0.1 (``dask_backend``, imported only
    then: Dask is the optional extra ``motionlab[dask]``).
"""

from __future__ import annotations

import logging
import time
from collections import deque
from collections.abc import Generator, Sequence
from multiprocessing.connection import Connection, wait
from typing import Protocol

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import integer
from motionlab.scenarios.benchmark.errors import RunsLost
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.benchmark.runs import RunSpec
from motionlab.scenarios.benchmark.warm_processes import WAIT_SLICE_S, WarmProcesses, Worker, WorkerDied, waited

logger = logging.getLogger(__name__)

LOCAL_CLUSTER = "local"
"""``--dask`` value that starts a loopback ``LocalCluster``."""


class Backend(Protocol):
    """Runs specs and yields their records as they complete.

    ``jobs`` runs go at once; ``dashboard_link`` is the address of a
    dashboard that shows them (Dask's, when asked for), else None.
    """

    jobs: int

    @property
    def dashboard_link(self) -> str | None: ...

    def run(self, specs: Sequence[RunSpec]) -> Generator[RunRecord, None, None]: ...

    def close(self) -> None: ...


def validate_jobs(jobs: int) -> int:
    """``jobs`` if it is a positive integer; raises naming ``jobs`` otherwise."""
    integer(jobs, "jobs", 1, "a positive number of worker processes")
    return jobs


def capped_jobs(jobs: int, runs: int) -> int:
    """``jobs`` capped at ``runs`` (at least 1): more workers than runs would only start idle processes."""
    capped = max(1, min(validate_jobs(jobs), runs))
    if capped < jobs:
        logger.info("--jobs %d capped at %d, the number of runs to do", jobs, capped)
    return capped


class LocalPool:
    """``jobs`` busy single-use worker processes plus up to ``jobs`` warm spares forked ahead of time.

    A worker receives one spec, runs it, returns the record and exits. When a
    run is dispatched, spares are forked for the runs still queued (at most
    ``jobs``), so the next run never waits for a process start and no process
    is forked for a run that will not come.
    """

    dashboard_link = None
    """The local pool serves no dashboard."""

    def __init__(self, jobs: int) -> None:
        self.jobs = validate_jobs(jobs)
        self._processes = WarmProcesses()
        self._busy: dict[Connection, tuple[Worker, RunSpec]] = {}

    @property
    def warm_spares(self) -> int:
        """Worker processes forked ahead of time and waiting for a run (never more than the runs still queued)."""
        return self._processes.spares

    def _dispatch(self, spec: RunSpec, queued: int) -> None:
        """Send ``spec`` to a warm worker, keeping spares for the next runs (at most ``jobs``, none beyond the ``queued`` ones)."""
        worker = self._processes.take(min(self.jobs, queued))
        worker.start(spec)
        self._busy[worker.conn] = (worker, spec)

    def _ended(self) -> list[Connection]:
        """Wait up to ``WAIT_SLICE_S`` for busy workers that reply, exit or pass their run's deadline; their pipes.

        Time this process spent stopped meanwhile (Ctrl-Z) moves every deadline on (``warm_processes.waited``).
        """
        deadline = min(worker.deadline for worker, _ in self._busy.values())
        ready, paused = waited(lambda seconds: set(wait(list(self._busy), timeout=seconds)), min(WAIT_SLICE_S, max(0.0, deadline - time.monotonic())))
        for worker, _ in self._busy.values():
            worker.deadline += paused
        now = time.monotonic()
        return [conn for conn, (worker, _) in self._busy.items() if conn in ready or worker.deadline <= now]

    def run(self, specs: Sequence[RunSpec]) -> Generator[RunRecord, None, None]:
        """Run the specs, ``jobs`` at a time, yielding records in completion order.

        Raises
        ------
        RunsLost
            When a worker process dies without a record (killed, out of memory); the records yielded before
            stay valid. One still running at its run's deadline (``warm_processes.run_deadline_s``) is killed,
            and its run's record is one that overran.
        """
        queue = deque(specs)
        try:
            while queue or self._busy:
                while queue and len(self._busy) < self.jobs:
                    spec = queue.popleft()
                    self._dispatch(spec, len(queue))
                for conn in self._ended():
                    worker, spec = self._busy.pop(conn)
                    try:
                        record = self._processes.collect(worker, spec)
                    except WorkerDied as error:
                        raise RunsLost(f"{error}; finished runs are stored, rerun to do the rest") from None
                    yield record
        finally:
            self._stop_busy()

    def _stop_busy(self) -> None:
        for worker, _ in self._busy.values():
            self._processes.retire(worker, stop=True)
        self._busy.clear()

    def close(self) -> None:
        """Stop running workers (their runs are not recorded), release the spares and reap everyone."""
        self._stop_busy()
        self._processes.close()


def validate_dashboard(dask: str | None, dashboard: bool) -> None:
    """Check that a Dask dashboard (``dashboard``) is asked for only with ``dask`` ``"local"``, before anything runs.

    Raises
    ------
    InputError
        Naming ``--dask-dashboard`` when it is given without ``--dask local``.
    """
    if dashboard and dask != LOCAL_CLUSTER:
        raise InputError("only with --dask local (the dashboard of a cluster of your own is its scheduler's)", field="--dask-dashboard")


def make_backend(jobs: int, dask: str | None, quiet: bool = False, dashboard: bool = False) -> Backend:
    """The local pool, or the Dask back end when ``dask`` is an address or ``"local"``.

    ``quiet`` silences Dask's logs below ERROR; ``dashboard`` serves Dask's
    dashboard on 127.0.0.1 (``"local"`` only). Both apply to Dask only.

    Raises
    ------
    InputError
        Naming ``--dask`` when Dask is not installed, or ``--dask-dashboard``
        when it is asked for without ``--dask local``.
    """
    validate_dashboard(dask, dashboard)
    if dask is None:
        return LocalPool(jobs)
    require_dask()
    from motionlab.scenarios.benchmark.dask_backend import DaskBackend  # imports distributed: only --dask pays it

    return DaskBackend(dask, jobs, quiet=quiet, dashboard=dashboard)


def check_dask_address(dask: str | None) -> None:
    """Check a ``dask`` scheduler address before any output is created (nothing for None or ``"local"``).

    Raises
    ------
    InputError
        Naming ``--dask``: Dask is not installed, or nothing usable listens there (``dask_backend.check_address``).
    """
    if dask is None:
        return
    require_dask()
    if dask != LOCAL_CLUSTER:
        from motionlab.scenarios.benchmark.dask_backend import check_address  # imports distributed (about 1 s)

        check_address(dask)


def require_dask() -> None:
    """Check that Dask's ``distributed`` can be imported (about 1 s: only --dask pays it).

    Raises
    ------
    InputError
        Naming ``--dask`` and the extra to install, when it cannot.
    """
    try:
        import distributed  # noqa: F401
    except ImportError:
        raise InputError("the Dask back end is the optional extra motionlab[dask]; install it with pip install 'motionlab[dask]'", field="--dask") from None
