"""What a researcher hits on a real loopback Dask cluster: nothing listening (tcp://, tls://, ws://), a listener that
is not a scheduler, tls:// without TLS settings, no workers, a scheduler or a worker that dies mid-sweep, every worker
leaving mid-sweep, a planning process killed (as the OOM killer does), a worker with another motionlab, at connection
or joining mid-sweep.

Each ends with one clear error naming --dask or a correct record; the oracles are the results file read back, the
specs of the sweep, and psutil (no process of ours left, no connection left open).
"""

from __future__ import annotations

import multiprocessing
import os
import re
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
import uuid
from collections.abc import Callable, Iterator
from multiprocessing.connection import Connection
from pathlib import Path

import dask
import psutil
import pytest
from distributed import Client

from motionlab import __version__
from motionlab.geometry.errors import InputError
from motionlab.scenarios.benchmark import dask_backend, warm_processes
from motionlab.scenarios.benchmark.dask_backend import DaskBackend
from motionlab.scenarios.benchmark.errors import RunsLost
from motionlab.scenarios.benchmark.executors import Backend, LocalPool
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.benchmark.runs import PlannerConfig, RunSpec, build_runs, spec_to_json
from motionlab.scenarios.benchmark.store import JSONL_NAME, ResultStore, read_records
from motionlab.scenarios.benchmark.sweep import run_sweep
from motionlab.scenarios.disks.builtin import builtin_scenario

TAG = "MOTIONLAB_DASK_TEST_TAG"


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def tagged(tag: str) -> list[psutil.Process]:
    """Live processes whose environment carries ``tag`` (started by one test, and anything they forked)."""
    found = []
    for process in psutil.process_iter():
        try:
            if process.environ().get(TAG) == tag and process.status() != psutil.STATUS_ZOMBIE:
                found.append(process)
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            pass
    return found


def alive(processes: list[psutil.Process]) -> list[psutil.Process]:
    return [p for p in processes if p.is_running() and p.status() != psutil.STATUS_ZOMBIE]


def descendants() -> list[psutil.Process]:
    """This process's descendants but its own multiprocessing helpers (resource tracker, fork server), which live as long as it."""
    own_helpers = {p.pid for p in psutil.Process().children() if {"resource_tracker", "forkserver"} & set(" ".join(p.cmdline()).replace(".", " ").split())}
    return [p for p in psutil.Process().children(recursive=True) if p.pid not in own_helpers]


def lingering(find: Callable[[], list[psutil.Process]], within_s: float = 30.0) -> list[psutil.Process]:
    """What ``find`` still finds after waiting up to ``within_s`` for it to exit (a busy run ends with its budget)."""
    deadline = time.monotonic() + within_s
    while (left := alive(find())) and time.monotonic() < deadline:
        time.sleep(0.2)
    return left


class Cluster:
    """A real ``dask scheduler`` and ``dask worker`` processes on 127.0.0.1, each in its own session."""

    def __init__(self, cwd: Path) -> None:
        self.tag = uuid.uuid4().hex
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.cwd = cwd  # not the repository root: its motionlab.egg-info would shadow an installed version
        self.processes: list[subprocess.Popen[bytes]] = []

    def _start(self, module: str, args: list[str], extra_env: dict[str, str]) -> subprocess.Popen[bytes]:
        env = {**os.environ, TAG: self.tag, "DASK_DISTRIBUTED__WORKER__DAEMON": "False", **extra_env}
        process = subprocess.Popen(
            [sys.executable, "-m", module, *args], cwd=self.cwd, env=env,
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
        )
        self.processes.append(process)
        return process

    def scheduler(self, **env: str) -> subprocess.Popen[bytes]:
        process = self._start("distributed.cli.dask_scheduler", ["--host", "127.0.0.1", "--port", str(self.port), "--no-dashboard", "--dashboard-address", "127.0.0.1:0"], env)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            try:
                socket.create_connection(("127.0.0.1", self.port), timeout=1).close()
                return process
            except OSError:
                time.sleep(0.2)
        raise AssertionError("the scheduler did not start")

    def worker(self, *options: str, **env: str) -> subprocess.Popen[bytes]:
        args = [self.address, "--nthreads", "1", "--no-nanny", "--no-dashboard", "--host", "127.0.0.1", *options]
        return self._start("distributed.cli.dask_worker", args, env)

    def stop(self) -> None:
        for process in self.processes:
            if process.poll() is None:
                process.kill()
            process.wait()


@pytest.fixture
def cluster(tmp_path: Path) -> Iterator[Cluster]:
    started = Cluster(tmp_path)
    try:
        yield started
    finally:
        started.stop()
    assert lingering(lambda: tagged(started.tag)) == []  # nothing the cluster forked outlives it


def connections_to(port: int) -> list[object]:
    return [c for c in psutil.Process().net_connections("tcp") if c.raddr and c.raddr.port == port]


def barrier_runs(seeds: int, time_limit: float = 0.5) -> list[RunSpec]:
    # barrier is infeasible: every run uses its whole budget, so a run is going when something dies
    return build_runs([builtin_scenario("barrier")], [PlannerConfig("rrtconnect")], seeds, time_limit)


def sweep_stopped(
    specs: list[RunSpec], out: Path, backend: Backend, rows: int, act: Callable[[], None], error: type[Exception], match: str
) -> None:
    """Run ``specs`` on ``backend`` into ``out``, calling ``act`` once ``rows`` rows are stored; the sweep must stop with
    ``error`` matching ``match``. Closes ``backend``."""
    try:
        after_rows(out, rows, act)
        with pytest.raises(error, match=match):
            run_sweep(specs, ResultStore(out), backend, show_progress=False)
    finally:
        backend.close()


def rerun_on_a_fresh_cluster(cluster: Cluster, out: Path, specs: list[RunSpec]) -> list[RunRecord]:
    """Stop ``cluster``, start its scheduler and one worker of this version again, and rerun ``specs`` into ``out``."""
    cluster.stop()
    cluster.scheduler()
    cluster.worker()
    backend = DaskBackend(cluster.address, 1, quiet=True)
    try:
        return run_sweep(specs, ResultStore(out), backend, show_progress=False)
    finally:
        backend.close()


def after_rows(directory: Path, rows: int, act: Callable[[], None]) -> threading.Thread:
    """A started thread that calls ``act`` once ``directory``'s results.jsonl has ``rows`` rows."""

    def watch() -> None:
        results = directory / JSONL_NAME
        while not results.exists() or results.read_text().count("\n") < rows:
            time.sleep(0.02)
        act()

    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    return thread


def assert_stored_runs_are_a_clean_subset(directory: Path, specs: list[RunSpec]) -> dict[str, object]:
    """Every stored row is a run of ``specs``, once; returns the records by key."""
    lines = (directory / JSONL_NAME).read_text().splitlines()
    records = read_records(directory / JSONL_NAME)
    assert len(lines) == len(records)  # no run stored twice, no broken row
    assert set(records) <= {s.key for s in specs}
    assert not any(r.solved for r in records.values())  # barrier has no solution: nothing counted as solved
    return dict(records)


@pytest.mark.parametrize("scheme", ["tcp", "tls", "ws", "wss"])  # tls:// and ws(s):// too: the check is a plain TCP connect, before any handshake
def test_an_address_with_nothing_listening_is_refused_at_once(scheme: str) -> None:
    address = f"{scheme}://127.0.0.1:{free_port()}"
    with pytest.raises(InputError, match=rf"^--dask: cannot connect to a Dask scheduler at '{address}': nothing accepts connections there \(Connection refused\)$"):
        DaskBackend(address, 1, quiet=True)


@pytest.mark.parametrize(("settings", "expected"), [
    ({}, r"'ADDRESS' is a TLS address, and Dask's configuration has no TLS client settings: set distributed\.comm\.tls\.ca-file and distributed\.comm\.tls\.client\.cert "),
    ({"ca-file": "/nonexistent/ca.pem", "client.cert": "/nonexistent/client.pem"}, (
        r"cannot load Dask's TLS client settings for 'ADDRESS' \(distributed\.comm\.tls\.ca-file=/nonexistent/ca\.pem, "
        r"distributed\.comm\.tls\.client\.cert=/nonexistent/client\.pem\): No such file or directory$"
    )),
    ({"ca-file": "/nonexistent/ca.pem"}, (  # Dask builds no client context from one of the two: it said "no TLS client settings"
        r"'ADDRESS' is a TLS address, and Dask's TLS client settings are incomplete \(distributed\.comm\.tls\.ca-file=/nonexistent/ca\.pem\): "
        r"set distributed\.comm\.tls\.client\.cert too$"
    )),
    ({"ca-file": "-----BEGIN CERTIFICATE-----\nMIIB\n-----END CERTIFICATE-----\n"}, (  # PEM text stays off the one line
        r"'ADDRESS' is a TLS address, and Dask's TLS client settings are incomplete \(distributed\.comm\.tls\.ca-file=<PEM text>\): "
        r"set distributed\.comm\.tls\.client\.cert too$"
    )),
])
def test_a_tls_address_without_usable_dask_tls_settings_is_refused(settings: dict[str, str], expected: str) -> None:
    assert dask.config.get("distributed.comm.tls.ca-file") is None  # no TLS settings but these, as on a fresh install
    with socket.socket() as listener, dask.config.set({f"distributed.comm.tls.{key}": value for key, value in settings.items()}):
        listener.bind(("127.0.0.1", 0))  # something listens, so the connection check passes
        listener.listen()
        address = f"tls://127.0.0.1:{listener.getsockname()[1]}"
        with pytest.raises(InputError, match="^--dask: " + expected.replace("ADDRESS", re.escape(address))):
            DaskBackend(address, 1, quiet=True)


def test_a_listener_whose_queue_is_full_is_a_bounded_wait(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(dask_backend, "CONNECT_TIMEOUT_S", 1.0)
    with socket.socket() as full:  # Linux drops connection attempts beyond the accept queue: they time out, unanswered
        full.bind(("127.0.0.1", 0))
        full.listen(0)
        address = f"tcp://127.0.0.1:{full.getsockname()[1]}"
        with socket.create_connection(full.getsockname(), timeout=1):  # fills the queue
            with pytest.raises(InputError, match=rf"^--dask: cannot connect to a Dask scheduler at '{address}': no answer to a connection in 1 s$"):
                DaskBackend(address, 1, quiet=True)


def test_a_listener_that_is_not_a_scheduler_times_out(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(dask_backend, "CONNECT_TIMEOUT_S", 1.0)
    with socket.socket() as silent:  # accepts connections and says nothing, like a wrong port
        silent.bind(("127.0.0.1", 0))
        silent.listen()
        with pytest.raises(InputError, match=r"^--dask: .tcp://127\.0\.0\.1:\d+. accepts connections but sent nothing in 1 s: it is not a Dask scheduler$"):
            DaskBackend(f"tcp://127.0.0.1:{silent.getsockname()[1]}", 1, quiet=True)


def test_a_listener_that_resets_the_connection_is_not_a_scheduler() -> None:
    with socket.socket() as resetting:
        resetting.bind(("127.0.0.1", 0))
        resetting.listen()

        def reset_one() -> None:
            accepted, _ = resetting.accept()
            accepted.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))  # close with a reset
            accepted.close()

        threading.Thread(target=reset_one, daemon=True).start()
        address = f"tcp://127.0.0.1:{resetting.getsockname()[1]}"
        with pytest.raises(InputError, match=rf"^--dask: '{address}' closed the connection at once: it is not a Dask scheduler$"):
            DaskBackend(address, 1, quiet=True)


def test_a_scheduler_without_workers_is_a_bounded_wait(cluster: Cluster, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(dask_backend, "WORKER_WAIT_S", 2.0)
    cluster.scheduler()
    with pytest.raises(InputError, match=rf"^--dask: the Dask scheduler at '{cluster.address}' has no workers after 2 s; start some with dask worker "):
        DaskBackend(cluster.address, 1, quiet=True)
    assert connections_to(cluster.port) == []  # the client was closed, not left connected


def test_a_worker_that_hangs_at_connection_is_a_bounded_wait(cluster: Cluster, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(dask_backend, "STALL_SLACK_S", 3.0)  # how long each question asked at connection may take
    cluster.scheduler()
    worker = psutil.Process(cluster.worker().pid)
    with Client(cluster.address, timeout=10) as client:
        client.wait_for_workers(1, timeout=60)
    resume = threading.Timer(60.0, worker.resume)  # without a bound the version probe waits for this, and the test fails
    try:
        worker.suspend()  # SIGSTOP: it stays connected and answers nothing
        resume.start()
        with pytest.raises(InputError, match=(
            rf"^--dask: the Dask cluster at '{cluster.address}' did not answer the workers' motionlab version within 3 s "
            r"\(a worker or the scheduler hangs without dying\)$"
        )):
            DaskBackend(cluster.address, 1, quiet=True)
        assert resume.is_alive()  # refused before the worker came back
        deadline = time.monotonic() + 10
        while any(t.name == dask_backend.QUESTION_THREAD for t in threading.enumerate()):  # the question ends with the client
            assert time.monotonic() < deadline, "the unanswered question outlived the client"
            time.sleep(0.1)
    finally:
        resume.cancel()
        worker.resume()
    assert connections_to(cluster.port) == []  # the client was closed, not left connected


def other_version(directory: Path) -> dict[str, str]:
    """A worker environment in which motionlab reports version 9.9: a shadowing dist-info on PYTHONPATH (``importlib.metadata`` reads it)."""
    other = directory / "other-version"
    (other / "motionlab-9.9.dist-info").mkdir(parents=True, exist_ok=True)
    (other / "motionlab-9.9.dist-info" / "METADATA").write_text("Metadata-Version: 2.1\nName: motionlab\nVersion: 9.9\n")
    assert __version__ != "9.9"
    return {"PYTHONPATH": str(other)}


RUN = r"rrtconnect on (barrier|empty) with seed \d"
WORKER = r"tcp://127\.0\.0\.1:\d+"
VERSION = re.escape(__version__)
ROWS_WITHOUT = """
# Preloaded into a Dask worker (dask worker --preload, which imports it twice): its records lack the field
# DROPPED, as rows of another motionlab version may.
from motionlab.scenarios.benchmark.record import RunRecord

if not hasattr(RunRecord, "full_json"):
    RunRecord.full_json = RunRecord.to_json
    RunRecord.to_json = lambda record: {name: value for name, value in record.full_json().items() if name != "DROPPED"}
"""
ANOTHER_TASK_SIGNATURE = """
# Preloaded into a Dask worker: the task the client sends (by reference) takes another argument there.
import motionlab.scenarios.benchmark.dask_backend as backend


def run_on_worker(spec_json, budget):
    raise AssertionError("never called with one argument")


backend.run_on_worker = run_on_worker
"""


def test_a_worker_of_another_motionlab_version_is_refused(cluster: Cluster, tmp_path: Path) -> None:
    cluster.scheduler()
    cluster.worker(**other_version(tmp_path))
    with pytest.raises(InputError, match=rf"^--dask: Dask workers run another motionlab version than this one \({__version__}\): tcp://127\.0\.0\.1:\d+ has 9\.9; "):
        DaskBackend(cluster.address, 1, quiet=True)
    assert connections_to(cluster.port) == []


def test_a_worker_with_an_unrelated_motionlab_is_refused(cluster: Cluster, tmp_path: Path) -> None:
    unrelated = tmp_path / "unrelated"
    (unrelated / "motionlab").mkdir(parents=True)
    (unrelated / "motionlab" / "__init__.py").write_text("")  # another project's package of that name, without ours
    cluster.scheduler()
    cluster.worker(PYTHONPATH=str(unrelated))
    with pytest.raises(InputError, match=(
        rf"^--dask: Dask workers run another motionlab version than this one \({VERSION}\): {WORKER} has no motionlab "
        rf"this can probe \(ImportError\(.cannot import name '__version__' from 'motionlab' .*.\)\); install {VERSION} on every worker$"
    )):
        DaskBackend(cluster.address, 1, quiet=True)
    assert connections_to(cluster.port) == []


@pytest.mark.parametrize(("preload", "refused"), [
    (ROWS_WITHOUT.replace("DROPPED", "solved"), rf"Dask worker {WORKER} ran {RUN} with motionlab 9\.9, not {VERSION}: its record is not stored; finished runs are, "),
    (ROWS_WITHOUT.replace("DROPPED", "motionlab_version"), rf"Dask worker {WORKER} ran {RUN} with a motionlab that records no version, not {VERSION}: its record is not stored; finished runs are, "),
    (ANOTHER_TASK_SIGNATURE, (
        rf"{RUN} failed \(TypeError: run_on_worker\(\) missing 1 required positional argument: 'budget'\) with Dask workers of another "
        rf"motionlab version than this one \({VERSION}\) connected: {WORKER} has 9\.9; finished runs are stored, "
    )),
], ids=["rows lacking a field", "rows without a version", "a task of another signature"])
def test_a_worker_of_another_version_that_joins_mid_sweep_stops_it_and_a_rerun_finishes_it(
    cluster: Cluster, tmp_path: Path, preload: str, refused: str
) -> None:
    out = tmp_path / "out"
    # barrier runs use their whole budget, so the second is 2 s from its end when the first row is stored (the
    # swap has that long to land); empty ones are solved
    specs = barrier_runs(2, 2.0) + build_runs([builtin_scenario("empty")], [PlannerConfig("rrtconnect")], 3, 0.2)
    cluster.scheduler()
    ours = cluster.worker()
    backend = DaskBackend(cluster.address, 1, quiet=True)  # the connection check passes: one worker, this version
    (tmp_path / "other_code.py").write_text(preload)

    def swap_workers() -> None:  # the rest of the sweep can only run on a worker that joins now, with another version
        ours.kill()
        cluster.worker("--preload", str(tmp_path / "other_code.py"), **other_version(tmp_path))

    sweep_stopped(specs, out, backend, 1, swap_workers, InputError, rf"^--dask: {refused}so install {VERSION} on every worker and rerun to do the rest$")
    done = read_records(out / JSONL_NAME)
    assert len((out / JSONL_NAME).read_text().splitlines()) == len(done)
    assert 1 <= len(done) < len(specs)
    assert {r.motionlab_version for r in done.values()} == {__version__}  # nothing the 9.9 worker made was stored
    records = rerun_on_a_fresh_cluster(cluster, out, specs)
    assert [r.key for r in records] == [s.key for s in specs]
    stored = read_records(out / JSONL_NAME)
    assert len((out / JSONL_NAME).read_text().splitlines()) == len(stored) == len(specs)  # no run stored twice
    assert all(stored[key] == record for key, record in done.items())  # the first sweep's rows were kept, not redone
    assert {r.motionlab_version for r in stored.values()} == {__version__}
    assert [r.solved for r in records] == [s.scenario == "empty" for s in specs]  # each solved row comes from this version


def test_a_cluster_left_without_workers_mid_sweep_stops_it_after_the_wait(cluster: Cluster, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    out = tmp_path / "out"
    specs = barrier_runs(6, 2.0)  # two at a time: the next two are 2 s from their end when the first two rows are stored
    scheduler = cluster.scheduler()
    workers = [cluster.worker(), cluster.worker()]
    backend = DaskBackend(cluster.address, 1, quiet=True)
    deadline = time.monotonic() + 60
    while len(backend.worker_pids()) < len(workers):
        assert time.monotonic() < deadline, "the second worker did not join within 60 s"
        time.sleep(0.2)
    monkeypatch.setattr(dask_backend, "WORKER_WAIT_S", 2.0)  # after connecting: the workers took longer than that to start

    def every_worker_leaves() -> None:  # one shuts down (SIGTERM: Dask's graceful close), one is killed; the scheduler stays
        workers[0].terminate()
        workers[1].kill()

    sweep_stopped(specs, out, backend, 2, every_worker_leaves, RunsLost, (
        rf"^--dask: the sweep on {cluster.address} stopped: no worker has been connected for 2 s; finished runs are stored, rerun to do the rest$"
    ))
    done = assert_stored_runs_are_a_clean_subset(out, specs)
    assert 2 <= len(done) < len(specs)
    assert scheduler.poll() is None  # the scheduler is still up: the sweep gave up on workers, not on it
    assert lingering(lambda: [p for p in tagged(cluster.tag) if p.pid != scheduler.pid]) == []  # no worker, fork server or run left
    assert connections_to(cluster.port) == []


def test_a_scheduler_that_dies_mid_sweep_stops_it_cleanly_and_a_rerun_finishes_it(cluster: Cluster, tmp_path: Path) -> None:
    out = tmp_path / "out"
    specs = barrier_runs(6, 0.3)
    scheduler = cluster.scheduler()
    cluster.worker()
    backend = DaskBackend(cluster.address, 1, quiet=True)
    sweep_stopped(specs, out, backend, 2, scheduler.kill, RunsLost, rf"^--dask: the sweep on {cluster.address} stopped: the connection to the scheduler was lost ")
    done = assert_stored_runs_are_a_clean_subset(out, specs)
    assert 2 <= len(done) < len(specs)
    records = rerun_on_a_fresh_cluster(cluster, out, specs)
    assert [r.key for r in records] == [s.key for s in specs]
    assert assert_stored_runs_are_a_clean_subset(out, specs).keys() == {s.key for s in specs}
    assert all(read_records(out / JSONL_NAME)[key] == record for key, record in done.items())  # the first rows were kept, not redone


def test_a_scheduler_that_stops_answering_stops_the_sweep(cluster: Cluster, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(dask_backend, "STALL_SLACK_S", 3.0)  # how long the client waits for an answer
    specs = barrier_runs(6, 0.3)
    scheduler = psutil.Process(cluster.scheduler().pid)
    cluster.worker()
    backend = DaskBackend(cluster.address, 1, quiet=True)
    resume = threading.Timer(60.0, scheduler.resume)  # without a bound on its answers: the sweep ends, the test fails
    try:
        resume.start()
        sweep_stopped(
            specs, tmp_path, backend, 2, scheduler.suspend, RunsLost,  # SIGSTOP: its connections stay open, it answers nothing
            rf"^--dask: the sweep on {cluster.address} stopped: the scheduler did not answer within 3 s \(a scheduler that hangs "
            r"without dying\); finished runs are stored",
        )
    finally:
        resume.cancel()
        scheduler.resume()
    assert 2 <= len(assert_stored_runs_are_a_clean_subset(tmp_path, specs)) < len(specs)


def test_a_run_whose_workers_keep_dying_is_reported_not_dropped(tmp_path: Path) -> None:
    specs = barrier_runs(6)
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):  # the first death is final
        backend = DaskBackend("local", 2, quiet=True)
    ours = descendants()  # the cluster's processes and everything they forked
    try:
        victim = next(iter(backend.worker_pids().values()))
        after_rows(tmp_path, 1, lambda: os.kill(victim, signal.SIGKILL))
        with pytest.raises(RunsLost, match=r"^--dask: the sweep on local stopped: every Dask worker that ran rrtconnect on barrier with seed \d died"):
            run_sweep(specs, ResultStore(tmp_path), backend, show_progress=False)
    finally:
        backend.close()
    done = assert_stored_runs_are_a_clean_subset(tmp_path, specs)
    assert 1 <= len(done) < len(specs)
    assert lingering(lambda: ours) == []


def busy_planning_process(parents: list[int]) -> psutil.Process:
    """The planning process (a child of a fork server under one of ``parents``) using the most CPU now.

    Idle warm processes use none; on a loaded machine a busy one may get a small share of a core, so any
    process over 10% counts, and the busiest is taken (a spare just forked uses some too).
    """
    while True:
        candidates = [
            child
            for parent in parents
            for server in psutil.Process(parent).children()
            if "forkserver" in " ".join(server.cmdline())
            for child in server.children()
        ]
        for child in candidates:
            child.cpu_percent()
        time.sleep(0.2)
        load = {child: child.cpu_percent() for child in candidates if child.is_running()}
        busy = [child for child, percent in load.items() if percent > 10]
        if busy:
            return max(busy, key=load.__getitem__)


@pytest.mark.parametrize("kind", ["local pool", "dask local"])
def test_a_planning_process_killed_mid_run_is_reported_not_dropped(kind: str, tmp_path: Path) -> None:
    specs = barrier_runs(8)  # runs enough left to find a busy one on a loaded machine; the sweep stops at the kill
    backend: Backend = LocalPool(1) if kind == "local pool" else DaskBackend("local", 1, quiet=True)
    parents = [os.getpid()] if isinstance(backend, LocalPool) else list(backend.worker_pids().values())
    killed: list[int] = []

    def kill_one() -> None:
        victim = busy_planning_process(parents)
        victim.kill()  # what the kernel's OOM killer does
        killed.append(victim.pid)

    sweep_stopped(specs, tmp_path, backend, 1, kill_one, RunsLost, r"benchmark worker died \(exit code -9\) running rrtconnect on barrier with seed \d.*finished runs are stored, rerun to do the rest$")
    assert len(killed) == 1
    done = assert_stored_runs_are_a_clean_subset(tmp_path, specs)
    assert 1 <= len(done) < len(specs)
    assert lingering(descendants) == []


@pytest.mark.parametrize("kind", ["local pool", "dask local"])
def test_a_planning_process_that_never_returns_is_killed_at_its_deadline_and_stored_as_overran(
    kind: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    specs = barrier_runs(4)
    allowance = "import motionlab.scenarios.benchmark.warm_processes as w; w.RUN_ALLOWANCE_S = 3.0"
    monkeypatch.setattr(warm_processes, "RUN_ALLOWANCE_S", 3.0)  # the local pool's deadlines are set in this process
    backend: Backend = LocalPool(1) if kind == "local pool" else DaskBackend("local", 1, quiet=True)
    if isinstance(backend, DaskBackend):
        backend._client.run(exec, allowance)  # a Dask worker's runs are collected in its own process
    parents = [os.getpid()] if isinstance(backend, LocalPool) else list(backend.worker_pids().values())
    stopped: list[psutil.Process] = []
    resume = threading.Timer(60.0, lambda: [p.resume() for p in alive(stopped)])  # without the deadline: the sweep ends, the test fails

    def stop_one() -> None:
        victim = busy_planning_process(parents)
        victim.suspend()  # SIGSTOP: a run that never returns, whatever its budget says
        stopped.append(victim)
        resume.start()

    try:
        after_rows(tmp_path, 1, stop_one)
        records = run_sweep(specs, ResultStore(tmp_path), backend, show_progress=False)
    finally:
        resume.cancel()
        backend.close()
    assert len(stopped) == 1 and not alive(stopped)
    assert len(assert_stored_runs_are_a_clean_subset(tmp_path, specs)) == len(specs)  # the sweep went on past it
    [hung] = [r for r in records if r.overran]
    assert hung.status == "Crash" and not hung.solved and hung.total_time_s == 4.0 and hung.state_checks is None
    assert all(r.status == "Timeout" and r.state_checks for r in records if r is not hung)
    [warning] = [r.getMessage() for r in caplog.records if r.levelname == "WARNING" and r.name == "motionlab.scenarios.benchmark.sweep"]
    assert re.fullmatch(
        rf"rrtconnect on barrier with seed {hung.seed} was still busy 4 s after it started, with a 0\.5 s budget \(a run "
        r"may take twice its budget plus 3 s\): its planning process was killed, and the run is stored as a failure \(overran\)",
        warning,
    )
    assert read_records(tmp_path / JSONL_NAME)[hung.key].to_json() == hung.to_json()  # stored with its own key, read back as written
    assert lingering(descendants) == []


def test_closing_kills_a_released_worker_that_was_stopped_instead_of_waiting_for_it(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(warm_processes, "REAP_WAIT_S", 1.0)
    processes = warm_processes.WarmProcesses()
    worker = processes.take(spares=0)
    stopped = psutil.Process(worker.process.pid)
    stopped.suspend()  # it can no longer see the EOF that tells it to exit
    processes.retire(worker)
    closing = threading.Thread(target=processes.close, daemon=True)
    closing.start()
    closing.join(timeout=30)
    if closing.is_alive():  # the old close() waits for ever: resume the worker so that the test ends, then fail
        stopped.resume()
        closing.join()
        pytest.fail("close() waited for a stopped worker")
    assert not alive([stopped])


def send_half_a_reply(conn: Connection, then: str) -> None:
    """A worker that ``then`` stops or exits in the middle of a reply larger than the pipe's buffer: a 1 MB message's
    header and its first 64 kB."""
    os.write(conn.fileno(), struct.pack("!i", 1 << 20) + b"x" * (1 << 16))
    if then == "stop":
        os.kill(os.getpid(), signal.SIGSTOP)
    os._exit(0)


def collect_half_a_reply(then: str) -> tuple[RunSpec, Callable[[], RunRecord], multiprocessing.process.BaseProcess]:
    """A real worker process sending half a reply (``send_half_a_reply``), its spec, and the call that collects its record."""
    [spec] = barrier_runs(1)
    context = multiprocessing.get_context("spawn")
    ours, theirs = context.Pipe()
    process = context.Process(target=send_half_a_reply, args=(theirs, then), daemon=True)
    process.start()
    theirs.close()
    worker = warm_processes.Worker(process, ours, deadline=time.monotonic() + 3.0)

    def collect() -> RunRecord:
        guard = threading.Timer(60.0, process.kill)  # without the bound: the read ends as a dead worker, and the test fails
        guard.start()
        processes = warm_processes.WarmProcesses()
        try:
            return processes.collect(worker, spec)
        finally:
            guard.cancel()
            processes.close()  # reaps it

    return spec, collect, process


def test_a_worker_stopped_while_sending_its_record_is_killed_at_the_deadline_and_overran() -> None:
    spec, collect, process = collect_half_a_reply("stop")
    record = collect()
    assert record.overran and record.key == spec.key
    assert process.exitcode == -signal.SIGKILL


def test_a_worker_that_exits_while_sending_its_record_is_a_dead_worker() -> None:
    _, collect, _ = collect_half_a_reply("exit")
    with pytest.raises(warm_processes.WorkerDied, match=r"^benchmark worker died \(exit code 0\) running rrtconnect on barrier with seed 1$"):
        collect()


PAUSE_S = 8.0
"""How long ``ctrl_z`` stops this process and its descendants: longer than the 6 s deadline the tests below set."""


def ctrl_z() -> None:
    """Stop this process and every descendant for ``PAUSE_S``, then resume them: what Ctrl-Z and ``fg`` do to a process group."""
    script = (
        "import os, psutil, time\n"
        f"group = [psutil.Process({os.getpid()})] + psutil.Process({os.getpid()}).children(recursive=True)\n"
        "group = [p for p in group if p.pid != os.getpid()]\n"
        "for p in group: p.suspend()\n"
        f"time.sleep({PAUSE_S})\n"
        "for p in group: p.resume()\n"
    )
    pauser = subprocess.Popen([sys.executable, "-c", script])
    threading.Thread(target=pauser.wait, daemon=True).start()  # reaped when it ends: no zombie for later tests to trip on


def test_a_sweep_stopped_and_resumed_is_not_taken_for_a_stuck_one(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(warm_processes, "RUN_ALLOWANCE_S", 5.0)  # each run's deadline: 6 s, under the 8 s pause
    specs = barrier_runs(3)
    backend = LocalPool(1)
    try:
        after_rows(tmp_path, 1, ctrl_z)
        records = run_sweep(specs, ResultStore(tmp_path), backend, show_progress=False)
    finally:
        backend.close()
    assert sorted(r.key for r in records) == sorted(s.key for s in specs)
    assert len(assert_stored_runs_are_a_clean_subset(tmp_path, specs)) == len(specs)


def fresh_interpreter() -> psutil.Process:
    """The ``python -m motionlab.scenarios.benchmark.worker`` this process started (``run_in_subprocess``), once it has."""
    while not (found := [p for p in psutil.Process().children() if "motionlab.scenarios.benchmark.worker" in p.cmdline()]):
        time.sleep(0.05)
    return found[0]


def test_a_fresh_interpreter_killed_mid_run_is_a_dead_worker_not_a_bug() -> None:
    [spec] = barrier_runs(1, time_limit=30.0)
    threading.Thread(target=lambda: fresh_interpreter().kill(), daemon=True).start()  # what the OOM killer does
    with pytest.raises(warm_processes.WorkerDied, match=r"^benchmark worker died \(exit code -9\) running rrtconnect on barrier with seed 1$"):
        dask_backend.run_in_subprocess(spec_to_json(spec))


def test_a_fresh_interpreter_run_that_never_returns_is_killed_at_its_deadline_and_overran(monkeypatch: pytest.MonkeyPatch) -> None:
    # what a daemonic Dask worker, which cannot fork, runs each spec in
    monkeypatch.setattr(warm_processes, "RUN_ALLOWANCE_S", 3.0)
    [spec] = barrier_runs(1)
    stopped: list[psutil.Process] = []

    def stop_the_interpreter() -> None:
        found = fresh_interpreter()
        found.suspend()
        stopped.append(found)

    threading.Thread(target=stop_the_interpreter, daemon=True).start()
    resume = threading.Timer(60.0, lambda: [p.resume() for p in alive(stopped)])  # without the deadline: the run ends, the test fails
    resume.start()
    try:
        record = RunRecord.from_json(dask_backend.run_in_subprocess(spec_to_json(spec)))
    finally:
        resume.cancel()
    assert record.overran and record.status == "Crash" and record.key == spec.key and record.total_time_s == 4.0
    assert len(stopped) == 1 and lingering(lambda: stopped) == []


def test_a_fresh_interpreter_run_stopped_and_resumed_is_not_taken_for_a_stuck_one(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(warm_processes, "RUN_ALLOWANCE_S", 5.0)  # the run's deadline: 6 s, under the 8 s pause
    [spec] = barrier_runs(1)
    threading.Thread(target=lambda: (fresh_interpreter(), ctrl_z()), daemon=True).start()
    record = RunRecord.from_json(dask_backend.run_in_subprocess(spec_to_json(spec)))
    assert not record.overran and record.status == "Timeout" and record.key == spec.key


def test_a_dask_worker_that_hangs_without_dying_stops_the_sweep(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    specs = barrier_runs(4)
    monkeypatch.setattr(warm_processes, "RUN_ALLOWANCE_S", 3.0)  # the stall limit is set here: 0.5 s x 2 + 3 + 4 s
    backend = DaskBackend("local", 1, quiet=True)  # connecting is answered within the default slack, as for a user
    monkeypatch.setattr(dask_backend, "STALL_SLACK_S", 4.0)
    [worker] = [psutil.Process(pid) for pid in backend.worker_pids().values()]
    resume = threading.Timer(60.0, worker.resume)  # without the stall limit: the sweep ends, the test fails
    try:
        after_rows(tmp_path, 1, worker.suspend)  # SIGSTOP: still connected as far as the scheduler knows, but no run ends
        resume.start()
        with pytest.raises(RunsLost, match=r"^--dask: the sweep on local stopped: no run has finished for 8 s with the same workers connected, "
                           r"where every run ends within 4 s \(a Dask worker that hangs without dying\); finished runs are stored"):
            run_sweep(specs, ResultStore(tmp_path), backend, show_progress=False)
    finally:
        resume.cancel()
        worker.resume()
        backend.close()
    done = assert_stored_runs_are_a_clean_subset(tmp_path, specs)
    assert 1 <= len(done) < len(specs)
    assert lingering(descendants) == []


def bench(out: Path, backend: list[str], tag: str) -> subprocess.Popen[str]:
    """A real ``motionlab bench`` of solvable and infeasible runs, in its own session, its processes tagged."""
    argv = ["bench", "--scenarios", "empty", "barrier", "--planners", "rrt", "rrtconnect", "--seeds", "3", "--time", "0.2", "--quiet", "--out", str(out)]
    return subprocess.Popen(
        [sys.executable, "-m", "motionlab.scenarios.cli", *argv, *backend], cwd=out.parent, env={**os.environ, TAG: tag},
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, start_new_session=True,
    )


def test_a_dask_sweep_interrupted_and_resumed_gives_the_local_pools_rows(tmp_path: Path) -> None:
    tag = uuid.uuid4().hex
    dask_out, local_out = tmp_path / "dask", tmp_path / "local"
    first = bench(dask_out, ["--dask", "local"], tag)
    after_rows(dask_out, 2, lambda: os.killpg(first.pid, signal.SIGINT)).join(timeout=300)  # Ctrl-C reaches the whole group
    assert first.wait(timeout=120) == 130, first.stderr.read() if first.stderr else ""
    interrupted = read_records(dask_out / JSONL_NAME)
    assert lingering(lambda: tagged(tag)) == []  # no Dask worker or planning process outlives the command
    for command in (bench(dask_out, ["--dask", "local"], tag), bench(local_out, ["--jobs", "2"], tag)):
        assert command.wait(timeout=300) == 0, command.stderr.read() if command.stderr else ""
    assert lingering(lambda: tagged(tag)) == []
    resumed, local = read_records(dask_out / JSONL_NAME), read_records(local_out / JSONL_NAME)
    assert len((dask_out / JSONL_NAME).read_text().splitlines()) == len(resumed) == len(local) == 12  # no run done twice
    assert all(resumed[key] == record for key, record in interrupted.items())  # the interrupted sweep's rows were kept
    assert resumed.keys() == local.keys()
    for key, record in local.items():
        ours = resumed[key]
        assert (ours.solved, ours.invalid_path, ours.params, ours.config, ours.seed) == (record.solved, record.invalid_path, record.params, record.config, record.seed)
        if record.solved:  # rrt and rrtconnect repeat their seeded runs exactly, on any back end
            assert ours.path == record.path


def test_motionlab_bench_reports_a_lost_scheduler_in_one_line(cluster: Cluster, tmp_path: Path) -> None:
    out = tmp_path / "out"
    scheduler = cluster.scheduler()
    cluster.worker()
    command = bench(out, ["--dask", cluster.address], cluster.tag)
    after_rows(out, 2, scheduler.kill).join(timeout=300)
    _, stderr = command.communicate(timeout=120)
    assert command.returncode == 4, stderr  # runs lost, not bad input
    assert stderr.splitlines() == [
        f"motionlab bench: error: --dask: the sweep on {cluster.address} stopped: the connection to the scheduler was lost "
        "while the runs ran; finished runs are stored, rerun to do the rest"
    ]
    assert 2 <= len(read_records(out / JSONL_NAME)) < 12
