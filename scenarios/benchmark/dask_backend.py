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
Stuck clusters
    Every run ends within its deadline (``warm_processes.run_deadline_s``),
    killed if need be (it then comes back as a stored failure that overran,
    as on the local pool), so some run must finish within the longest deadline
    of the sweep plus ``STALL_SLACK_S`` while the same workers stay
    connected. A sweep that goes that long without a finished run, without
    a worker joining or leaving, and with some of its runs processing on a
    worker (one that hangs without dying) ends with ``RunsLost`` too; runs
    only queued behind other work restart the count, and time this process
    spent stopped (Ctrl-Z) does not count. A finished run's result that
    cannot be fetched within ``STALL_SLACK_S`` is lost the same way, and so
    is the sweep when the scheduler does not answer one of the client's
    questions (which workers are connected, which runs are processing)
    within ``STALL_SLACK_S``: a stopped scheduler keeps its connections open.
Checked at connection
    Nothing listening at a ``tcp://``, ``tls://``, ``ws://`` or ``wss://``
    address fails at once (a plain TCP connect, before any handshake); a
    ``tcp://`` listener that is not a Dask scheduler after
    ``CONNECT_TIMEOUT_S``, and so does an address that answers no
    connection attempt; a ``tls://`` address without usable TLS client
    settings in Dask's configuration at once; a scheduler with no worker
    after ``WORKER_WAIT_S``. The questions asked once connected (each
    worker's motionlab version, installing the warm-process plugin on every
    worker, the workers' threads) are answered within ``STALL_SLACK_S`` or
    refused naming ``--dask``: a worker that hangs without dying (SIGSTOP)
    stays connected and never answers.
Other motionlab versions
    A worker whose motionlab version differs from this one is refused (its
    rows would be mislabelled, or unreadable): at connection, and for every
    record, since a worker may join later. Such a record's version is read
    before anything else in it; it is not stored, and the sweep ends with an
    ``InputError`` naming ``--dask`` and the worker: finished runs stay
    stored, so a rerun once every worker has this version does the rest. A
    run that fails while such a worker is connected (its code differs) ends
    the sweep the same way; with none, the failure is a bug and keeps its
    traceback. A worker where motionlab cannot be imported counts as another
    version.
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
import queue
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Generator, Sequence
from concurrent.futures import CancelledError
from typing import Any, TypeVar, cast

import dask
from distributed import Client, Future, LocalCluster, Worker, get_worker, wait
from distributed.comm.addressing import parse_address, parse_host_port
from distributed.diagnostics.plugin import WorkerPlugin
from distributed.scheduler import KilledWorker
from distributed.security import Security

from motionlab import __version__
from motionlab.geometry.errors import InputError
from motionlab.scenarios.benchmark.errors import RunsLost
from motionlab.scenarios.benchmark.executors import LOCAL_CLUSTER, validate_dashboard, validate_jobs
from motionlab.scenarios.benchmark.record import RunRecord, overran_record
from motionlab.scenarios.benchmark.runs import RunSpec, spec_from_json, spec_to_json
from motionlab.scenarios.benchmark.warm_processes import WarmProcesses, WorkerDied, before_deadline, died, run_deadline_s, waited

logger = logging.getLogger(__name__)

Answer = TypeVar("Answer")

QUESTION_THREAD = "motionlab-dask-question"
"""The name of the thread that asks a question the client's calls cannot bound (``DaskBackend._answered``)."""

PLUGIN_NAME = "motionlab-warm-processes"
DASHBOARD_ADDRESS = "127.0.0.1:8787"
"""Where ``--dask-dashboard`` serves Dask's dashboard (the next free port if 8787 is taken)."""
CONNECT_TIMEOUT_S = 10.0
"""Seconds to reach the scheduler and complete Dask's handshake before giving up."""
WORKER_WAIT_S = 30.0
"""Seconds a cluster may have no worker (at connection, or mid-sweep) before the sweep gives up."""
POLL_S = 1.0
"""Seconds between checks of the cluster while runs are going."""
STALL_SLACK_S = 30.0
"""Seconds, beyond the longest run's deadline, that a sweep may go without a finished run before it is declared stuck."""


def _motionlab_version() -> str:
    """This process's motionlab version: run on every Dask worker (sent by reference, so it reads the worker's own)."""
    return __version__


TCP_SCHEMES = ("tcp", "tls", "ws", "wss")
"""Dask address schemes that run over TCP: ``check_listening`` connects to them before Dask does."""


def check_listening(address: str) -> None:
    """Fail at once when nothing listens at an ``address`` of a ``TCP_SCHEMES`` scheme, and within
    ``CONNECT_TIMEOUT_S`` when what listens at a ``tcp://`` one is not a Dask server.

    Dask itself retries a refused connection for its whole timeout, and waits for ever on a ``tcp://``
    listener that accepts and says nothing; a Dask server sends its handshake as soon as it accepts, so one
    byte within the timeout tells them apart. Over TLS and websockets the server says nothing until the
    client's hello, so those get the connection (a plain TCP connect, before any handshake) only, and Dask
    bounds its own handshake by its timeout. ``inproc://`` and ``ucx://`` are left to Dask.

    Raises
    ------
    InputError
        Naming ``--dask``, when the address cannot be parsed, its host is unknown, nothing accepts a
        connection there in ``CONNECT_TIMEOUT_S``, or what does at a ``tcp://`` address sends nothing.
    """
    try:
        scheme, location = parse_address(address)
        host, port = parse_host_port(location)
    except ValueError as error:
        raise InputError(f"cannot connect to a Dask scheduler at {address!r}: expected an address such as tcp://127.0.0.1:8786 or {LOCAL_CLUSTER!r} ({error})", field="--dask") from None
    if scheme not in TCP_SCHEMES:
        return
    with _open_connection(address, host, int(port)) as probe:
        if scheme == "tcp":
            _require_greeting(address, probe)


def _open_connection(address: str, host: str, port: int) -> socket.socket:
    """A plain TCP connection to ``host:port`` (before any TLS handshake), within ``CONNECT_TIMEOUT_S``; ``InputError`` naming ``--dask`` otherwise."""
    try:
        return socket.create_connection((host, port), timeout=CONNECT_TIMEOUT_S)
    except socket.gaierror as error:
        raise InputError(f"cannot connect to a Dask scheduler at {address!r}: unknown host {host!r} ({error.strerror})", field="--dask") from None
    except TimeoutError:  # a host that drops the connection attempt, a listener whose queue is full
        raise InputError(f"cannot connect to a Dask scheduler at {address!r}: no answer to a connection in {CONNECT_TIMEOUT_S:g} s", field="--dask") from None
    except ConnectionResetError:  # accepted, then reset before the connect returned
        raise _closed_at_once(address) from None
    except OSError as error:  # refused, unreachable
        reason = error.strerror or str(error) or type(error).__name__
        raise InputError(f"cannot connect to a Dask scheduler at {address!r}: nothing accepts connections there ({reason})", field="--dask") from None


def _require_greeting(address: str, probe: socket.socket) -> None:
    """Wait up to ``CONNECT_TIMEOUT_S`` for the first byte of a Dask server's handshake on ``probe``; ``InputError`` naming ``--dask`` if none comes."""
    try:
        greeting = probe.recv(1)
    except TimeoutError:
        raise InputError(f"{address!r} accepts connections but sent nothing in {CONNECT_TIMEOUT_S:g} s: it is not a Dask scheduler", field="--dask") from None
    except ConnectionResetError:
        raise _closed_at_once(address) from None
    if not greeting:
        raise _closed_at_once(address)


def _closed_at_once(address: str) -> InputError:
    """The error for a listener at ``address`` that closes or resets a connection as soon as it accepts it."""
    return InputError(f"{address!r} closed the connection at once: it is not a Dask scheduler", field="--dask")


def _require_tls_settings(address: str) -> None:
    """Check that Dask's configuration holds usable TLS client settings when ``address`` is a ``tls://`` one.

    Without them Dask's ``Client`` fails with a ``TypeError`` (a traceback) instead of connecting.

    Raises
    ------
    InputError
        Naming ``--dask`` and the configuration keys to set, or the files that cannot be loaded.
    """
    if parse_address(address)[0] != "tls":
        return
    given = {key: value for key in TLS_CLIENT_KEYS if (value := dask.config.get(key, None))}
    shown = ", ".join(f"{key}={_shown(value)}" for key, value in given.items())
    try:
        context = Security().get_connection_args("client")["ssl_context"]  # what Client(address) uses
    except OSError as error:  # a missing or unreadable certificate or key (ssl.SSLError is an OSError)
        raise InputError(f"cannot load Dask's TLS client settings for {address!r} ({shown}): {error.strerror or error}", field="--dask") from None
    if context is not None:
        return
    missing = [key for key in TLS_CLIENT_KEYS[:2] if key not in given]  # Dask builds a client context only from both
    if given:
        raise InputError(
            f"{address!r} is a TLS address, and Dask's TLS client settings are incomplete ({shown}): set {' and '.join(missing)} too",
            field="--dask",
        )
    raise InputError(
        f"{address!r} is a TLS address, and Dask's configuration has no TLS client settings: set distributed.comm.tls.ca-file "
        "and distributed.comm.tls.client.cert (and .key), e.g. DASK_DISTRIBUTED__COMM__TLS__CA_FILE=ca.pem "
        "DASK_DISTRIBUTED__COMM__TLS__CLIENT__CERT=client.pem DASK_DISTRIBUTED__COMM__TLS__CLIENT__KEY=client-key.pem",
        field="--dask",
    )


TLS_CLIENT_KEYS = ("distributed.comm.tls.ca-file", "distributed.comm.tls.client.cert", "distributed.comm.tls.client.key")
"""Dask's TLS client settings: a CA file and a certificate (both needed), and a key unless the certificate holds it."""


def _connection_lost(what: str) -> str:
    """Why a sweep stopped when the client lost its scheduler while ``what`` ran."""
    return f"the connection to the scheduler was lost while {what} ran"


def _shown(value: object) -> str:
    """A TLS setting's value for a one-line message: a file name as it is, PEM text (Dask takes that too) as ``<PEM text>``."""
    return "<PEM text>" if "\n" in str(value) else str(value)


def run_in_subprocess(spec_json: dict[str, Any]) -> dict[str, Any]:
    """Run one spec in a fresh ``python -m motionlab.scenarios.benchmark.worker``; returns the record as JSON.

    A worker still running at the run's deadline (``warm_processes.run_deadline_s``) is killed, and the
    record is one that overran (``record.overran_record``).

    Raises
    ------
    RuntimeError
        If the worker fails; the message carries its last stderr line.
    WorkerDied
        If a signal ended the worker (killed, out of memory).
    """
    spec = spec_from_json(spec_json)
    process = subprocess.Popen(
        [sys.executable, "-m", "motionlab.scenarios.benchmark.worker"],
        stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    unsent: list[str] = [json.dumps(spec_json)]

    def exchange(seconds: float) -> tuple[str, str] | None:
        """The worker's output once it has exited, or None after ``seconds``; the spec goes in on the first call."""
        try:
            stdout, stderr = process.communicate(unsent.pop() if unsent else None, timeout=seconds)
        except subprocess.TimeoutExpired:
            return None
        return stdout, stderr

    output, _ = before_deadline(exchange, time.monotonic() + run_deadline_s(spec), process.kill)
    if output is None:
        process.communicate()  # reaps the killed worker
        return overran_record(spec, run_deadline_s(spec)).to_json()
    stdout, stderr = output
    if process.returncode < 0:
        raise died(spec, process.returncode)
    if process.returncode != 0:
        last = (stderr.strip().splitlines() or ["no output"])[-1]
        raise RuntimeError(f"benchmark worker exited with status {process.returncode}: {last}")
    result: dict[str, Any] = json.loads(stdout)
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
    One killed at its run's deadline gives a record that overran, as on the local pool.
    """
    plugin = get_worker().plugins.get(PLUGIN_NAME)
    try:
        if not isinstance(plugin, WarmPoolPlugin) or plugin.processes is None:
            return run_in_subprocess(spec_json)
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
                self._answered("the warm-process plugin's installation", lambda: self._client.register_plugin(WarmPoolPlugin(), name=PLUGIN_NAME))
                workers = self._answered("which workers it has", self._client.scheduler_info)["workers"]
            except BaseException:
                self._client.close()
                raise
        except BaseException:
            self._restore()
            raise
        self.jobs = max(1, sum(w.get("nthreads", 1) for w in workers.values()))

    def _answered(self, question: str, ask: Callable[[], Answer]) -> Answer:
        """``ask()``'s answer (or its error), awaited at most ``STALL_SLACK_S``.

        Raises ``InputError`` naming ``--dask`` when the cluster does not answer in time: a worker or a
        scheduler that hangs without dying keeps its connections open, and Dask's calls then wait for ever.
        Dask's public calls take no timeout (``_ask`` bounds the scheduler's own RPCs, but these go through
        the client to every worker), so ``ask`` runs in a daemon thread, which cannot hold up the
        interpreter's exit; the call left waiting fails when the client closes. Used at connection, where
        a cluster that cannot answer is refused like one without workers, and by ``_blame_other_versions``.
        """
        answers: queue.Queue[tuple[bool, Any]] = queue.Queue(maxsize=1)

        def asking() -> None:
            try:
                answers.put((True, ask()))
            except BaseException as error:  # noqa: BLE001 - handed to the waiting thread, which raises it
                answers.put((False, error))

        threading.Thread(target=asking, name=QUESTION_THREAD, daemon=True).start()
        try:
            answered, answer = answers.get(timeout=STALL_SLACK_S)
        except queue.Empty:
            raise InputError(
                f"the Dask cluster at {self._address!r} did not answer {question} within {STALL_SLACK_S:g} s "
                "(a worker or the scheduler hangs without dying)",
                field="--dask",
            ) from None
        if not answered:
            raise answer
        return cast(Answer, answer)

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

    def _other_versions(self) -> str:
        """The connected workers whose motionlab version differs from this process's, as ``"ADDRESS has VERSION, ..."``
        (a worker where motionlab cannot be imported says why), or ``""`` when every worker runs this version."""
        probed = self._answered(
            "the workers' motionlab version", lambda: self._client.run(_motionlab_version, on_error="return")
        ).items()  # an error: the probe cannot be imported there
        others = {worker: found for worker, found in probed if found != __version__}
        return ", ".join(
            f"{worker} has {found}" if isinstance(found, str) else f"{worker} has no motionlab this can probe ({found})"
            for worker, found in sorted(others.items())
        )

    def _require_same_versions(self) -> None:
        """Refuse workers whose motionlab version differs from this process's (``InputError`` naming ``--dask``)."""
        if others := self._other_versions():
            raise InputError(f"Dask workers run another motionlab version than this one ({__version__}): {others}; install {__version__} on every worker", field="--dask")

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
            When a run cannot finish (its workers keep dying, its planning process died),
            the scheduler goes away, no worker is left for ``WORKER_WAIT_S``, no run finishes for the longest
            deadline plus ``STALL_SLACK_S`` while some are processing (a stuck worker), or a result cannot be
            fetched within ``STALL_SLACK_S``; the records yielded before stay valid.
        InputError
            Naming ``--dask`` and the worker, for a record made by another motionlab version (a worker that joined
            after the connection check), or a run that failed while such a worker is connected; that record is not
            stored, the records yielded before stay valid.
        """
        futures = {
            self._client.submit(run_on_worker, spec_to_json(spec), key=f"motionlab-bench-{spec.key}", pure=False): spec
            for spec in specs
        }
        pending = set(futures)
        stall_limit = max(run_deadline_s(spec) for spec in specs) + STALL_SLACK_S if specs else 0.0
        try:
            while pending:
                for future in self._finished(pending, stall_limit):
                    pending.discard(future)
                    yield self._record(future, futures[future])
        finally:
            self._client.cancel([f for f in futures if not f.done()])

    def _finished(self, pending: set[Future], stall_limit: float) -> set[Future]:
        """Wait for at least one of ``pending`` to finish.

        Raises ``RunsLost`` after ``WORKER_WAIT_S`` without a worker, after ``stall_limit`` seconds in which
        no run finished, the connected workers stayed the same and some of ``pending`` were processing (a
        worker is stuck), or when the scheduler does not answer (``_ask``). Time this process spent stopped
        (Ctrl-Z) does not count (``warm_processes.waited``).
        """
        idle_since: float | None = None
        waiting_since, workers_then = time.monotonic(), self._connected_workers()
        while True:
            done, paused = waited(lambda seconds: self._wait_some(pending, seconds), POLL_S)
            if done:
                return done
            waiting_since += paused  # this process was stopped (Ctrl-Z): so was a local cluster
            if self._client.status != "running":
                raise self._lost(self._cancelled("the runs"))
            workers = self._connected_workers()
            if workers != workers_then:  # a run may have been restarted on another worker: its deadline starts again
                waiting_since, workers_then = time.monotonic(), workers
            if workers:
                idle_since = None
                if time.monotonic() - waiting_since > stall_limit:
                    if not self._any_running(pending):  # queued behind other work on a shared cluster: not stuck
                        waiting_since = time.monotonic()
                        continue
                    raise self._lost(
                        f"no run has finished for {stall_limit:g} s with the same workers connected, where every run ends within "
                        f"{stall_limit - STALL_SLACK_S:g} s (a Dask worker that hangs without dying)"
                    )
                continue
            idle_since = time.monotonic() if idle_since is None else idle_since
            if time.monotonic() - idle_since > WORKER_WAIT_S:
                raise self._lost(f"no worker has been connected for {WORKER_WAIT_S:g} s")

    def _wait_some(self, pending: set[Future], seconds: float) -> set[Future]:
        """The futures of ``pending`` that finish within ``seconds`` (waiting for at least one), or none."""
        try:
            return set(wait(list(pending), timeout=seconds, return_when="FIRST_COMPLETED").done)
        except CancelledError:
            raise self._lost(self._cancelled("the runs")) from None
        except TimeoutError:
            return set()

    def _any_running(self, pending: set[Future]) -> bool:
        """Whether the scheduler has any of ``pending`` processing on a worker (not only queued)."""
        keys = {future.key for future in pending}
        return any(keys.intersection(processing) for processing in self._ask("processing", workers=None).values())

    def _connected_workers(self) -> set[str]:
        """The addresses of the workers connected to the scheduler now."""
        return set(self._ask("identity", n_workers=-1)["workers"])

    def _ask(self, method: str, **arguments: object) -> Any:
        """The scheduler's answer to its RPC ``method`` called with ``arguments``, awaited at most ``STALL_SLACK_S``.

        Raises ``RunsLost`` when it does not answer in time: a scheduler that stopped (SIGSTOP, a hung
        process) keeps its connections open, and without a bound the client would wait for ever.
        """
        lost = _connection_lost("the runs")
        scheduler = self._client.scheduler
        if scheduler is None:
            raise self._lost(lost)
        try:
            return self._client.sync(getattr(scheduler, method), callback_timeout=STALL_SLACK_S, **arguments)
        except TimeoutError:  # an OSError too
            raise self._lost(f"the scheduler did not answer within {STALL_SLACK_S:g} s (a scheduler that hangs without dying)") from None
        except OSError:  # the connection closed (CommClosedError) before the client noticed it had
            raise self._lost(lost) from None

    def _record(self, future: Future, spec: RunSpec) -> RunRecord:
        """The record of a finished ``future``, or the error that says why ``spec``'s run is lost.

        The record's ``motionlab_version`` is checked before the record is read: another version may write other fields.
        """
        run = spec.described
        try:
            data = future.result(timeout=STALL_SLACK_S)
        except CancelledError:
            raise self._lost(self._cancelled(run)) from None
        except KilledWorker:
            raise self._lost(f"every Dask worker that ran {run} died (killed, or out of memory)") from None
        except RunsLost as error:  # its planning process died (run_on_worker)
            raise self._lost(str(error)) from None
        except TimeoutError:  # an OSError too: the worker holding the result stopped answering
            raise self._lost(f"the result of {run} could not be fetched within {STALL_SLACK_S:g} s") from None
        except OSError as error:  # the connection closed while the result was fetched (CommClosedError)
            raise self._lost(f"the connection closed while the result of {run} was fetched ({type(error).__name__}: {error})") from None
        except Exception as error:  # the task itself failed: a bug (traceback), unless a worker of another version ran it
            self._blame_other_versions(run, error)
            raise
        version = data.get("motionlab_version") if isinstance(data, dict) else None
        if version != __version__:
            raise self._other_version(future, run, version)
        return RunRecord.from_json(data)

    def _blame_other_versions(self, run: str, error: Exception) -> None:
        """Raise ``InputError`` naming ``--dask`` for ``run``'s failure ``error`` when workers of another motionlab version are connected.

        A probe that fails itself (the cluster going away) raises nothing, so the task's own error stands.
        """
        try:
            others = self._other_versions()
        except Exception:  # noqa: BLE001 - the task's error is the one to report
            return
        if others:
            raise InputError(
                f"{run} failed ({type(error).__name__}: {error}) with Dask workers of another motionlab version than this one ({__version__}) "
                f"connected: {others}; finished runs are stored, so install {__version__} on every worker and rerun to do the rest",
                field="--dask",
            ) from None

    def _other_version(self, future: Future, run: str, version: object) -> InputError:
        """The error for a ``run`` made by motionlab ``version`` (a worker that joined after the connection check), naming that worker."""
        holders = sorted(self._client.who_has([future]).get(future.key, ()))
        worker = f"Dask worker {', '.join(holders)}" if holders else "a Dask worker that has left since"
        made_by = f"motionlab {version}" if isinstance(version, str) and version else "a motionlab that records no version"
        return InputError(
            f"{worker} ran {run} with {made_by}, not {__version__}: its record is not stored; finished runs are, "
            f"so install {__version__} on every worker and rerun to do the rest",
            field="--dask",
        )

    def _cancelled(self, what: str) -> str:
        """Why ``what`` was cancelled: the connection to the scheduler was lost, or the scheduler cancelled it."""
        if self._client.status != "running":
            return _connection_lost(what)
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


def check_address(address: str) -> None:
    """What can be checked of a scheduler ``address`` before connecting (``check_listening``, and TLS settings for ``tls://``).

    Raises
    ------
    InputError
        Naming ``--dask``.
    """
    check_listening(address)
    _require_tls_settings(address)


def _connect(address: str) -> Client:
    """A client of the scheduler at ``address``, within ``CONNECT_TIMEOUT_S``; ``InputError`` naming ``--dask`` otherwise."""
    check_address(address)
    try:
        return Client(address, timeout=CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError, ValueError) as error:  # ValueError: an address distributed cannot parse
        raise InputError(f"cannot connect to a Dask scheduler at {address!r} ({error})", field="--dask") from None
