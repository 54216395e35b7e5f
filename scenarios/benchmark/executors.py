"""Where runs execute: a local pool of warm single-use processes, or a Dask cluster.

Both back ends run every seeded plan in a process that has run no other plan
(OMPL seeds once per process), so the same specs give the same records.

Local pool
    A ``ProcessPoolExecutor`` on the ``forkserver`` context with
    ``max_tasks_per_child=1``. The fork server imports the planning stack and
    loads the compiled kernels once (``scenarios.benchmark.preload``); each
    worker is forked from it already warm, runs one plan and exits, and the
    executor forks its replacement. Measured runner overhead: see
    ``scenarios.bench_runner``.
Dask
    ``--dask ADDRESS`` connects to a running scheduler; ``--dask local``
    starts a ``LocalCluster`` on 127.0.0.1 with one single-threaded worker
    process per job. Each task starts ``python -m scenarios.benchmark.worker``
    as a subprocess (a fresh interpreter per run), so Dask workers can be
    reused. The workers must have motionlab installed.
"""

from __future__ import annotations

import json
import multiprocessing
import signal
import subprocess
import sys
from collections.abc import Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Any, Protocol

from scenarios.benchmark.runs import RunSpec, spec_to_json
from scenarios.benchmark.worker import RunRecord, execute

PRELOAD_MODULE = "scenarios.benchmark.preload"
LOCAL_CLUSTER = "local"
"""``--dask`` value that starts a loopback ``LocalCluster``."""


class Backend(Protocol):
    """Runs specs and yields their records as they complete."""

    jobs: int

    def run(self, specs: Sequence[RunSpec]) -> Iterator[RunRecord]: ...

    def close(self) -> None: ...


def validate_jobs(jobs: int) -> int:
    """``jobs`` if it is a positive integer; raises naming ``--jobs`` otherwise."""
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ValueError(f"--jobs: expected a positive number of worker processes, got {jobs!r}")
    return jobs


def _ignore_sigint() -> None:
    # Ctrl-C goes to the whole process group; the parent decides what stops.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class LocalPool:
    """``jobs`` warm worker processes, each used for exactly one run."""

    def __init__(self, jobs: int) -> None:
        self.jobs = validate_jobs(jobs)
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload([PRELOAD_MODULE])
        self._executor = ProcessPoolExecutor(jobs, mp_context=context, initializer=_ignore_sigint, max_tasks_per_child=1)

    def run(self, specs: Sequence[RunSpec]) -> Iterator[RunRecord]:
        """Submit every spec and yield records in completion order; closing the iterator cancels the rest."""
        pending: set[Future[RunRecord]] = {self._executor.submit(execute, spec) for spec in specs}
        try:
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    yield future.result()
        finally:
            for future in pending:
                future.cancel()

    def close(self) -> None:
        """Cancel queued runs and wait for running ones (each ends within its budget)."""
        self._executor.shutdown(wait=True, cancel_futures=True)


def run_in_subprocess(spec_json: dict[str, Any]) -> dict[str, Any]:
    """Run one spec in a fresh ``python -m scenarios.benchmark.worker``; returns the record as JSON.

    Raises
    ------
    RuntimeError
        If the worker fails; the message carries its last stderr line.
    """
    done = subprocess.run(
        [sys.executable, "-m", "scenarios.benchmark.worker"],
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
        from distributed import Client, LocalCluster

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
                raise ValueError(f"--dask: cannot connect to a Dask scheduler at {address!r} ({error})") from None
        self.jobs = max(1, sum(w.get("nthreads", 1) for w in self._client.scheduler_info()["workers"].values()))

    def run(self, specs: Sequence[RunSpec]) -> Iterator[RunRecord]:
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
