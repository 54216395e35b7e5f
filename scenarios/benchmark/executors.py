"""Where runs execute: a local pool of warm single-use processes, or a Dask cluster.

Both back ends run every seeded plan in a process that has run no other plan
(OMPL seeds once per process), so the same specs give the same records.

Local pool
    Single-use worker processes forked from a ``multiprocessing`` fork server
    that imports the planning stack and loads the compiled kernels once
    (``motionlab.scenarios.benchmark.preload``). Each worker runs one plan and exits;
    warm spares are forked ahead of time so a finished worker is replaced
    without waiting. (``ProcessPoolExecutor(max_tasks_per_child=1)`` forks
    the replacement only after the old worker has exited, which measured
    tens of milliseconds per run.) See ``motionlab.scenarios.benchmark.throughput``.
Dask
    ``--dask ADDRESS`` connects to a running scheduler; ``--dask local``
    starts a ``LocalCluster`` on 127.0.0.1 with one single-threaded worker
    process per job. Each task starts ``python -m motionlab.scenarios.benchmark.worker``
    as a subprocess (a fresh interpreter per run), so Dask workers can be
    reused. The workers must have motionlab installed.
"""

from __future__ import annotations

import json
import logging
import multiprocessing
import signal
import subprocess
import sys
from collections import deque
from collections.abc import Generator, Sequence
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from multiprocessing.process import BaseProcess
from typing import Any, Protocol

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import integer
from motionlab.scenarios.benchmark.runs import RunSpec, spec_to_json
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.benchmark.worker import execute

logger = logging.getLogger(__name__)

PRELOAD_MODULE = "motionlab.scenarios.benchmark.preload"
LOCAL_CLUSTER = "local"
"""``--dask`` value that starts a loopback ``LocalCluster``."""


class Backend(Protocol):
    """Runs specs and yields their records as they complete."""

    jobs: int

    def run(self, specs: Sequence[RunSpec]) -> Generator[RunRecord, None, None]: ...

    def close(self) -> None: ...


def validate_jobs(jobs: int) -> int:
    """``jobs`` if it is a positive integer; raises naming ``--jobs`` otherwise."""
    integer(jobs, "--jobs", 1, "a positive number of worker processes")
    return jobs


def capped_jobs(jobs: int, runs: int) -> int:
    """``jobs`` capped at ``runs`` (at least 1): more workers than runs would only start idle processes."""
    capped = max(1, min(validate_jobs(jobs), runs))
    if capped < jobs:
        logger.info("--jobs %d capped at %d, the number of runs to do", jobs, capped)
    return capped


def _serve_one(conn: Connection) -> None:
    """Body of a pool worker: wait for one spec, run it, send back ("ok", record) or ("error", exception)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C goes to the process group; the parent decides
    try:
        spec = conn.recv()
    except EOFError:
        return  # a spare that was never used
    try:
        reply: tuple[str, object] = ("ok", execute(spec))
    except Exception as error:  # noqa: BLE001 - shipped to the parent and re-raised there
        reply = ("error", error)
    try:
        conn.send(reply)
    except Exception:  # noqa: BLE001 - the exception itself did not pickle
        conn.send(("error", RuntimeError(repr(reply[1]))))


@dataclass
class _Worker:
    process: BaseProcess
    conn: Connection


class LocalPool:
    """``jobs`` busy single-use worker processes plus ``jobs`` warm spares forked ahead of time.

    Every worker is forked from a fork server that has already imported the
    planning stack and loaded the compiled kernels (``PRELOAD_MODULE``) but
    created no OMPL random generator. A worker receives one spec, runs it,
    returns the record and exits. When a run is dispatched to a spare, a new
    spare is forked at once, so the next run never waits for a process start.
    """

    def __init__(self, jobs: int) -> None:
        self.jobs = validate_jobs(jobs)
        self._context = multiprocessing.get_context("forkserver")
        self._context.set_forkserver_preload([PRELOAD_MODULE])
        self._spares: deque[_Worker] = deque()
        self._busy: dict[Connection, tuple[_Worker, RunSpec]] = {}
        self._exited: list[BaseProcess] = []

    @property
    def warm_spares(self) -> int:
        """Worker processes forked ahead of time and waiting for a run (never more than the runs still queued)."""
        return len(self._spares)

    def _fork(self) -> _Worker:
        ours, theirs = self._context.Pipe()
        process = self._context.Process(target=_serve_one, args=(theirs,), daemon=True)
        process.start()
        theirs.close()
        return _Worker(process, ours)

    def _dispatch(self, spec: RunSpec, queued: int) -> None:
        """Send ``spec`` to a warm worker, then fork spares for the next runs (at most ``jobs``, none beyond the ``queued`` ones)."""
        worker = self._spares.popleft() if self._spares else self._fork()
        worker.conn.send(spec)
        self._busy[worker.conn] = (worker, spec)
        while len(self._spares) < min(self.jobs, queued):
            self._spares.append(self._fork())

    def _collect(self, conn: Connection) -> RunRecord:
        worker, spec = self._busy.pop(conn)
        try:
            status, payload = conn.recv()
        except EOFError:
            worker.process.join()
            raise RuntimeError(
                f"benchmark worker died (exit code {worker.process.exitcode}) running {spec.config.name} "
                f"on {spec.scenario} with seed {spec.seed}"
            ) from None
        finally:
            conn.close()
            self._exited = [p for p in self._exited if p.is_alive()] + [worker.process]
        if status == "error":
            raise payload
        return payload  # type: ignore[no-any-return]

    def run(self, specs: Sequence[RunSpec]) -> Generator[RunRecord, None, None]:
        """Run the specs, ``jobs`` at a time, yielding records in completion order."""
        queue = deque(specs)
        try:
            while queue or self._busy:
                while queue and len(self._busy) < self.jobs:
                    spec = queue.popleft()
                    self._dispatch(spec, len(queue))
                for conn in wait(list(self._busy)):
                    yield self._collect(conn)  # type: ignore[arg-type]
        finally:
            self._stop_busy()

    def _stop_busy(self) -> None:
        for worker, _ in self._busy.values():
            worker.process.terminate()
            worker.conn.close()
            self._exited.append(worker.process)
        self._busy.clear()

    def close(self) -> None:
        """Stop running workers (their runs are not recorded), release the spares and reap everyone."""
        self._stop_busy()
        while self._spares:
            spare = self._spares.popleft()
            spare.conn.close()  # the spare sees EOF and exits
            self._exited.append(spare.process)
        for process in self._exited:
            process.join()
        self._exited.clear()


def run_in_subprocess(spec_json: dict[str, Any]) -> dict[str, Any]:
    """Run one spec in a fresh ``python -m motionlab.scenarios.benchmark.worker``; returns the record as JSON.

    Raises
    ------
    RuntimeError
        If the worker fails; the message carries its last stderr line.
    """
    done = subprocess.run(
        [sys.executable, "-m", "motionlab.scenarios.benchmark.worker"],
        input=json.dumps(spec_json),
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["no output"])[-1]
        raise RuntimeError(f"benchmark worker exited with status {done.returncode}: {last}")
    result: dict[str, Any] = json.loads(done.stdout)
    return result


class DaskBackend:
    """Runs on a Dask distributed cluster; ``address="local"`` starts a loopback ``LocalCluster``."""

    def __init__(self, address: str, jobs: int) -> None:
        from distributed import Client, LocalCluster  # about 1 s to import; only --dask pays it

        validate_jobs(jobs)
        self._cluster = None
        if address == LOCAL_CLUSTER:
            self._cluster = LocalCluster(
                n_workers=jobs, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
            )
            self._client = Client(self._cluster)
        else:
            try:
                self._client = Client(address, timeout=10)
            except (OSError, TimeoutError) as error:
                raise InputError(f"--dask: cannot connect to a Dask scheduler at {address!r} ({error})") from None
        self.jobs = max(1, sum(w.get("nthreads", 1) for w in self._client.scheduler_info()["workers"].values()))

    def run(self, specs: Sequence[RunSpec]) -> Generator[RunRecord, None, None]:
        """Submit every spec as a task and yield records in completion order."""
        from distributed import as_completed

        futures = [
            self._client.submit(run_in_subprocess, spec_to_json(spec), key=f"motionlab-bench-{spec.key}", pure=False)
            for spec in specs
        ]
        try:
            for future in as_completed(futures):
                yield RunRecord.from_json(future.result())
        finally:
            self._client.cancel([f for f in futures if not f.done()])

    def close(self) -> None:
        """Disconnect, and stop the cluster if this backend started it."""
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()


def make_backend(jobs: int, dask: str | None) -> Backend:
    """The local pool, or the Dask back end when ``dask`` is an address or ``"local"``."""
    if dask is None:
        return LocalPool(jobs)
    return DaskBackend(dask, jobs)
