"""The Dask back end of ``motionlab bench``: the same warm single-use processes, on every Dask worker.

Imported only for ``--dask`` (it imports ``distributed``, the optional extra
``motionlab[dask]``).

Warm workers
    A worker plugin (``WarmPoolPlugin``) gives every Dask worker its own
    ``WarmProcesses``: a fork server that has imported the planning stack, and
    a spare forked ahead. A task sends its spec to that spare and waits for the
    record, so a run on Dask costs what it costs locally instead of a fresh
    interpreter (~1 s). Forking needs a Dask worker that is not a daemonic
    process: ``--dask local`` starts its workers that way, and a cluster of
    your own needs ``DASK_DISTRIBUTED__WORKER__DAEMON=False`` in the workers'
    environment; on a daemonic worker each run falls back to a fresh
    ``python -m motionlab.scenarios.benchmark.worker`` (logged once per worker).
Lost workers
    A worker that dies mid-sweep (killed, out of memory) loses its runs; the
    scheduler runs them again on another worker, and each run's future
    resolves once, so every run is stored exactly once.
Loopback only, quiet
    ``--dask local`` binds the scheduler, the workers and every HTTP server to
    127.0.0.1. Dask's HTTP servers carry no routes (no dashboard, no metrics)
    unless ``dashboard`` asks for the dashboard. ``quiet`` keeps Dask's logs
    to errors; otherwise warnings.
"""

from __future__ import annotations

import json
import logging
import multiprocessing
import os
import subprocess
import sys
from collections.abc import Generator, Sequence
from typing import Any

import dask
from distributed import Client, LocalCluster, Worker, as_completed, get_worker
from distributed.diagnostics.plugin import WorkerPlugin

from motionlab.geometry.errors import InputError
from motionlab.scenarios.benchmark.executors import LOCAL_CLUSTER, validate_dashboard, validate_jobs
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.benchmark.runs import RunSpec, spec_from_json, spec_to_json
from motionlab.scenarios.benchmark.warm_processes import WarmProcesses

logger = logging.getLogger(__name__)

PLUGIN_NAME = "motionlab-warm-processes"
DASHBOARD_ADDRESS = "127.0.0.1:8787"
"""Where ``--dask-dashboard`` serves Dask's dashboard (the next free port if 8787 is taken)."""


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


class WarmPoolPlugin(WorkerPlugin):
    """Holds a ``WarmProcesses`` on each Dask worker, with one spare forked ahead, for the worker's lifetime."""

    idempotent = True

    def __init__(self) -> None:
        self.processes: WarmProcesses | None = None

    def setup(self, worker: Worker) -> None:
        if multiprocessing.current_process().daemon:
            logger.warning(
                "Dask worker %s is a daemonic process and cannot fork planning processes; each run starts a "
                "fresh interpreter (~1 s). Start workers with DASK_DISTRIBUTED__WORKER__DAEMON=False.",
                worker.address,
            )
            return
        self.processes = WarmProcesses()
        self.processes.warm(1)  # start the fork server and one spare now, not in the first run

    def teardown(self, worker: Worker) -> None:
        if self.processes is not None:
            self.processes.close()


def run_on_worker(spec_json: dict[str, Any]) -> dict[str, Any]:
    """A Dask task: run one spec in this worker's warm processes (or a fresh interpreter) and return its record as JSON."""
    plugin = get_worker().plugins.get(PLUGIN_NAME)
    if not isinstance(plugin, WarmPoolPlugin) or plugin.processes is None:
        return run_in_subprocess(spec_json)
    return plugin.processes.run(spec_from_json(spec_json), spares=1).to_json()


class DaskBackend:
    """Runs on a Dask distributed cluster; ``address="local"`` starts a loopback ``LocalCluster``.

    Parameters
    ----------
    address
        A scheduler address (``tcp://host:8786``) or ``"local"``.
    jobs
        Worker processes of a local cluster (one thread each).
    quiet
        Dask's logs at ERROR instead of WARNING, in this process and the workers.
    dashboard
        Serve Dask's dashboard on 127.0.0.1 (local cluster only); ``dashboard_link`` says where.
    """

    def __init__(self, address: str, jobs: int, quiet: bool = False, dashboard: bool = False) -> None:
        validate_jobs(jobs)
        validate_dashboard(address, dashboard)
        self._dashboard = dashboard
        level = logging.ERROR if quiet else logging.WARNING
        self._logger = logging.getLogger("distributed")
        self._previous_level = self._logger.level
        self._logger.setLevel(level)
        self._config = dask.config.set({
            "distributed.worker.daemon": False,  # read by the nannies whenever they (re)start a worker
            "distributed.worker.http.routes": [],
            **({} if dashboard else {"distributed.scheduler.http.routes": []}),
        })
        self._cluster: LocalCluster | None = None
        try:
            if address == LOCAL_CLUSTER:
                self._cluster = LocalCluster(
                    n_workers=jobs,
                    threads_per_worker=1,
                    processes=True,
                    host="127.0.0.1",
                    dashboard_address=DASHBOARD_ADDRESS if dashboard else None,
                    worker_dashboard_address=None,
                    silence_logs=level,
                    scheduler_kwargs={} if dashboard else {"dashboard": False, "dashboard_address": "127.0.0.1:0"},
                )
                self._client = Client(self._cluster)
            else:
                try:
                    self._client = Client(address, timeout=10)
                except (OSError, TimeoutError, ValueError) as error:  # ValueError: an address distributed cannot parse
                    raise InputError(f"cannot connect to a Dask scheduler at {address!r} ({error})", field="--dask") from None
            self._client.register_plugin(WarmPoolPlugin(), name=PLUGIN_NAME)
        except BaseException:
            self._restore()
            raise
        self.jobs = max(1, sum(w.get("nthreads", 1) for w in self._client.scheduler_info()["workers"].values()))

    @property
    def dashboard_link(self) -> str | None:
        """The dashboard's address when one was asked for, else None."""
        return str(self._client.dashboard_link) if self._dashboard else None

    def worker_pids(self) -> dict[str, int]:
        """Worker address -> process id, for the workers connected now."""
        return {address: int(pid) for address, pid in self._client.run(os.getpid).items()}

    def run(self, specs: Sequence[RunSpec]) -> Generator[RunRecord, None, None]:
        """Submit every spec as a task and yield records in completion order (each spec's exactly once)."""
        futures = [
            self._client.submit(run_on_worker, spec_to_json(spec), key=f"motionlab-bench-{spec.key}", pure=False)
            for spec in specs
        ]
        try:
            for future in as_completed(futures):
                yield RunRecord.from_json(future.result())
        finally:
            self._client.cancel([f for f in futures if not f.done()])

    def _restore(self) -> None:
        self._config.__exit__(None, None, None)
        self._logger.setLevel(self._previous_level)

    def close(self) -> None:
        """Disconnect, stop the cluster if this backend started it, and restore Dask's configuration and log level."""
        try:
            self._client.close()
            if self._cluster is not None:
                self._cluster.close()
        finally:
            self._restore()
