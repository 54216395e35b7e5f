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
    resolves once, so every run is stored exactly once. A run whose workers
    die ``distributed.scheduler.allowed-failures`` + 1 times, a planning
    process that dies (out of memory), a scheduler that goes away and a
    cluster left without workers for ``WORKER_WAIT_S`` end the sweep with
    ``RunsLost``, one line naming ``--dask``: finished runs stay stored, the
    lost ones are not, so a rerun does them.
Checked at connection
    Nothing listening at the address fails at once; a listener that is not a
    Dask scheduler after ``CONNECT_TIMEOUT_S``; a scheduler with no worker
    after ``WORKER_WAIT_S``; a worker whose motionlab version differs from
    this one is refused (its rows would be mislabelled), at connection and
    for every record (a worker may join later).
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
import socket
import subprocess
import sys
import time
from collections.abc import Generator, Sequence
from concurrent.futures import CancelledError
from typing import Any

import dask
from distributed import Client, Future, LocalCluster, Worker, get_worker, wait
from distributed.comm.addressing import parse_address, parse_host_port
from distributed.diagnostics.plugin import WorkerPlugin
from distributed.scheduler import KilledWorker

from motionlab import __version__
from motionlab.geometry.errors import InputError
from motionlab.scenarios.benchmark.errors import RunsLost
from motionlab.scenarios.benchmark.executors import LOCAL_CLUSTER, validate_dashboard, validate_jobs
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.benchmark.runs import RunSpec, spec_from_json, spec_to_json
from motionlab.scenarios.benchmark.warm_processes import WarmProcesses, WorkerDied

logger = logging.getLogger(__name__)

PLUGIN_NAME = "motionlab-warm-processes"
DASHBOARD_ADDRESS = "127.0.0.1:8787"
"""Where ``--dask-dashboard`` serves Dask's dashboard (the next free port if 8787 is taken)."""
CONNECT_TIMEOUT_S = 10.0
"""Seconds to reach the scheduler and complete Dask's handshake before giving up."""
WORKER_WAIT_S = 30.0
"""Seconds a cluster may have no worker (at connection, or mid-sweep) before the sweep gives up."""
POLL_S = 1.0
"""Seconds between checks of the cluster while runs are going."""


def _motionlab_version() -> str:
    """This process's motionlab version: run on every Dask worker (sent by reference, so it reads the worker's own)."""
    return __version__


def check_listening(address: str) -> None:
    """Fail at once when nothing listens at a ``tcp://`` ``address``, and within ``CONNECT_TIMEOUT_S`` when what listens there is not a Dask server.

    Dask itself retries a refused connection for its whole timeout, and waits for
    ever on a listener that accepts and says nothing; a Dask server sends its
    handshake as soon as it accepts, so one byte within the timeout tells them apart.

    Raises
    ------
    InputError
        Naming ``--dask``, when the address cannot be parsed, its host is unknown, nothing accepts a
        connection there, or what does sends nothing.
    """
    try:
        scheme, location = parse_address(address)
        host, port = parse_host_port(location)
    except ValueError as error:
        raise InputError(f"cannot connect to a Dask scheduler at {address!r}: expected an address such as tcp://127.0.0.1:8786 or {LOCAL_CLUSTER!r} ({error})", field="--dask") from None
    if scheme != "tcp":
        return  # tls:// (the server waits for the client's hello), inproc://, ucx://: left to Dask
    try:
        with socket.create_connection((host, int(port)), timeout=CONNECT_TIMEOUT_S) as probe:
            greeting = probe.recv(1)
    except socket.gaierror as error:
        raise InputError(f"cannot connect to a Dask scheduler at {address!r}: unknown host {host!r} ({error.strerror})", field="--dask") from None
    except TimeoutError:
        raise InputError(f"{address!r} accepts connections but sent nothing in {CONNECT_TIMEOUT_S:g} s: it is not a Dask scheduler", field="--dask") from None
    except OSError as error:
        reason = error.strerror or str(error) or type(error).__name__
        raise InputError(f"cannot connect to a Dask scheduler at {address!r}: nothing accepts connections there ({reason})", field="--dask") from None
    if not greeting:
        raise InputError(f"{address!r} closed the connection at once: it is not a Dask scheduler", field="--dask")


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
    """A Dask task: run one spec in this worker's warm processes (or a fresh interpreter) and return its record as JSON.

    A planning process that dies (``WorkerDied``) fails the task with ``RunsLost`` carrying its message;
    Dask does not retry it, since the Dask worker itself is fine and the same seed would likely die again.
    """
    plugin = get_worker().plugins.get(PLUGIN_NAME)
    if not isinstance(plugin, WarmPoolPlugin) or plugin.processes is None:
        return run_in_subprocess(spec_json)
    try:
        return plugin.processes.run(spec_from_json(spec_json), spares=1).to_json()
    except WorkerDied as error:
        raise RunsLost(f"{error} on Dask worker {get_worker().address}") from None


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
        self._address = address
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
                self._client = _connect(address)
            try:
                self._require_workers()
                self._require_same_versions()
                self._client.register_plugin(WarmPoolPlugin(), name=PLUGIN_NAME)
            except BaseException:
                self._client.close()
                raise
        except BaseException:
            self._restore()
            raise
        self.jobs = max(1, sum(w.get("nthreads", 1) for w in self._client.scheduler_info()["workers"].values()))

    def _require_workers(self) -> None:
        """Wait up to ``WORKER_WAIT_S`` for a worker; raises ``InputError`` naming ``--dask`` if none comes."""
        try:
            self._client.wait_for_workers(1, timeout=WORKER_WAIT_S)
        except TimeoutError:
            raise InputError(
                f"the Dask scheduler at {self._address!r} has no workers after {WORKER_WAIT_S:g} s; start some with "
                f"dask worker {self._address}",
                field="--dask",
            ) from None

    def _require_same_versions(self) -> None:
        """Refuse workers whose motionlab version differs from this process's (``InputError`` naming ``--dask``)."""
        others = {worker: version for worker, version in self._client.run(_motionlab_version).items() if version != __version__}
        if others:
            listed = ", ".join(f"{worker} has {version}" for worker, version in sorted(others.items()))
            raise InputError(f"Dask workers run another motionlab version than this one ({__version__}): {listed}; install {__version__} on every worker", field="--dask")

    @property
    def dashboard_link(self) -> str | None:
        """The dashboard's address when one was asked for, else None."""
        return str(self._client.dashboard_link) if self._dashboard else None

    def worker_pids(self) -> dict[str, int]:
        """Worker address -> process id, for the workers connected now."""
        return {address: int(pid) for address, pid in self._client.run(os.getpid).items()}

    def run(self, specs: Sequence[RunSpec]) -> Generator[RunRecord, None, None]:
        """Submit every spec as a task and yield records in completion order (each spec's exactly once).

        Raises
        ------
        RunsLost
            When a run cannot finish (its workers keep dying, its planning process died), the scheduler
            goes away, or no worker is left for ``WORKER_WAIT_S``; the records yielded before stay valid.
        InputError
            Naming ``--dask``, for a record made by another motionlab version (a worker that joined late).
        """
        futures = {
            self._client.submit(run_on_worker, spec_to_json(spec), key=f"motionlab-bench-{spec.key}", pure=False): spec
            for spec in specs
        }
        pending = set(futures)
        try:
            while pending:
                for future in self._finished(pending):
                    pending.discard(future)
                    yield self._record(future, futures[future])
        finally:
            self._client.cancel([f for f in futures if not f.done()])

    def _finished(self, pending: set[Future]) -> set[Future]:
        """Wait for at least one of ``pending`` to finish; raises ``RunsLost`` after ``WORKER_WAIT_S`` without a worker."""
        idle_since: float | None = None
        while True:
            try:
                return set(wait(list(pending), timeout=POLL_S, return_when="FIRST_COMPLETED").done)
            except CancelledError:
                raise self._lost(self._cancelled("the runs")) from None
            except TimeoutError:
                pass
            if self._client.status != "running":
                raise self._lost(self._cancelled("the runs"))
            if self._client.scheduler_info()["workers"]:
                idle_since = None
                continue
            idle_since = time.monotonic() if idle_since is None else idle_since
            if time.monotonic() - idle_since > WORKER_WAIT_S:
                raise self._lost(f"no worker has been connected for {WORKER_WAIT_S:g} s")

    def _record(self, future: Future, spec: RunSpec) -> RunRecord:
        """The record of a finished ``future``, or the error that says why ``spec``'s run is lost."""
        run = f"{spec.config.name} on {spec.scenario} with seed {spec.seed}"
        try:
            record = RunRecord.from_json(future.result())
        except CancelledError:
            raise self._lost(self._cancelled(run)) from None
        except KilledWorker:
            raise self._lost(f"every Dask worker that ran {run} died (killed, or out of memory)") from None
        except RunsLost as error:  # its planning process died (run_on_worker)
            raise self._lost(str(error)) from None
        if record.motionlab_version != __version__:
            raise InputError(
                f"a Dask worker ran {run} with motionlab {record.motionlab_version}, not {__version__}; install {__version__} on every worker",
                field="--dask",
            )
        return record

    def _cancelled(self, what: str) -> str:
        """Why ``what`` was cancelled: the connection to the scheduler was lost, or the scheduler cancelled it."""
        if self._client.status != "running":
            return f"the connection to the scheduler was lost while {what} ran"
        return f"the scheduler cancelled {what}"

    def _lost(self, why: str) -> RunsLost:
        """A ``RunsLost`` naming ``--dask``, the address and ``why``."""
        return RunsLost(f"--dask: the sweep on {self._address} stopped: {why}; finished runs are stored, rerun to do the rest")

    def _restore(self) -> None:
        self._config.__exit__(None, None, None)
        self._logger.setLevel(self._previous_level)

    def close(self) -> None:
        """Disconnect, stop the cluster if this backend started it, and restore Dask's configuration and log level.

        After the scheduler is lost the client is still trying to reconnect; closing cancels that, which
        Dask logs as an error with a traceback, so those logs are dropped: ``RunsLost`` has said it.
        """
        client_logger = logging.getLogger("distributed.client")  # Dask gives it a level of its own
        client_level = client_logger.level
        if self._client.status != "running":
            client_logger.setLevel(logging.CRITICAL)
        try:
            self._client.close()
            if self._cluster is not None:
                self._cluster.close()
        finally:
            client_logger.setLevel(client_level)
            self._restore()


def _connect(address: str) -> Client:
    """A client of the scheduler at ``address``, within ``CONNECT_TIMEOUT_S``; ``InputError`` naming ``--dask`` otherwise."""
    check_listening(address)
    try:
        return Client(address, timeout=CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError, ValueError) as error:  # ValueError: an address distributed cannot parse
        raise InputError(f"cannot connect to a Dask scheduler at {address!r} ({error})", field="--dask") from None
