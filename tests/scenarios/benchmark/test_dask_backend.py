"""Dask as a real back end: a real 2-worker LocalCluster on loopback, warm planning processes on every worker,
no dashboard unless asked, quiet when asked, and a worker killed mid-sweep loses and duplicates nothing."""

from __future__ import annotations

import ipaddress
import os
import signal
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from collections import Counter
from pathlib import Path

import psutil
import pytest

from motionlab.scenarios.benchmark.dask_backend import PLUGIN_NAME, DaskBackend
from motionlab.scenarios.benchmark.runs import PlannerConfig, build_runs
from motionlab.scenarios.benchmark.store import JSONL_NAME, ResultStore
from motionlab.scenarios.benchmark.sweep import run_sweep
from motionlab.scenarios.disks.builtin import builtin_scenario
from tests.conftest import REPO_ROOT


def listening_ports(process: psutil.Process) -> list[tuple[str, int]]:
    """(address, port) of every listening TCP socket of ``process`` and its descendants."""
    found = []
    for member in [process, *process.children(recursive=True)]:
        try:
            found += [(c.laddr.ip, c.laddr.port) for c in member.net_connections("tcp") if c.status == psutil.CONN_LISTEN]
        except psutil.NoSuchProcess:
            pass
    return found


def http_status(port: int, path: str) -> int:
    try:
        with urllib.request.urlopen(f"http://127.0.0.1:{port}{path}", timeout=10) as response:
            return response.status
    except urllib.error.HTTPError as error:
        return error.code


def test_a_local_cluster_listens_on_loopback_only_and_serves_no_dashboard() -> None:
    backend = DaskBackend("local", 2, quiet=True)
    try:
        sockets = listening_ports(psutil.Process())
        assert sockets and all(ipaddress.ip_address(ip).is_loopback for ip, _ in sockets)
        assert 8787 not in {port for _, port in sockets}
        assert backend.dashboard_link is None
        scheduler = backend._cluster.scheduler.http_server.port  # type: ignore[union-attr]
        workers = backend._client.run(lambda dask_worker: dask_worker.http_server.port).values()
        for port in (scheduler, *workers):
            assert [http_status(port, path) for path in ("/status", "/", "/health", "/metrics")] == [404] * 4
    finally:
        backend.close()


def test_the_dashboard_is_served_on_loopback_when_asked_for() -> None:
    backend = DaskBackend("local", 1, quiet=True, dashboard=True)
    try:
        link = backend.dashboard_link
        assert link is not None and link.startswith("http://127.0.0.1:") and link.endswith("/status")
        port = int(link.split(":")[2].split("/")[0])
        assert http_status(port, "/status") == 200
        with urllib.request.urlopen(link, timeout=30) as response:
            page = response.read().decode()
        # the dask extra brings bokeh: without it the same address serves only "Dask needs bokeh>=3.1.0 for the dashboard"
        assert "needs bokeh" not in page and "Bokeh" in page
    finally:
        backend.close()


def test_every_worker_holds_warm_planning_processes() -> None:
    specs = build_runs([builtin_scenario("empty")], [PlannerConfig("rrtconnect")], 4, 1.0)
    backend = DaskBackend("local", 2, quiet=True)
    try:
        assert {r.key for r in backend.run(specs)} == {s.key for s in specs}
        spares = backend._client.run(lambda dask_worker: dask_worker.plugins[PLUGIN_NAME].processes.spares)
        assert sorted(spares.values()) == [1, 1]  # a fork server per worker, with one spare forked for the next run
        workers = backend.worker_pids()
        for pid in workers.values():
            forkservers = [c for c in psutil.Process(pid).children() if "multiprocessing.forkserver" in " ".join(c.cmdline())]
            assert len(forkservers) == 1
    finally:
        backend.close()


def test_a_worker_killed_mid_sweep_loses_and_duplicates_nothing(tmp_path: Path) -> None:
    # barrier is infeasible: every run uses its whole 0.5 s budget, so both workers are busy when one dies
    specs = build_runs([builtin_scenario("barrier")], [PlannerConfig("rrtconnect")], 8, 0.5)
    backend = DaskBackend("local", 2, quiet=True)
    killed: list[int] = []
    try:
        victim = next(iter(backend.worker_pids().values()))

        def kill_after_two_rows() -> None:
            results = tmp_path / JSONL_NAME
            while not results.exists() or results.read_text().count("\n") < 2:
                time.sleep(0.02)
            os.kill(victim, signal.SIGKILL)
            killed.append(victim)

        killer = threading.Thread(target=kill_after_two_rows, daemon=True)
        killer.start()
        records = run_sweep(specs, ResultStore(tmp_path), backend, show_progress=False)
        killer.join(timeout=60)
        assert killed == [victim]
        assert victim not in backend.worker_pids().values()  # the nanny started a new worker in its place
    finally:
        backend.close()
    assert [r.key for r in records] == [s.key for s in specs]
    lines = (tmp_path / JSONL_NAME).read_text().splitlines()
    keys = Counter(ResultStore(tmp_path).records[s.key].key for s in specs)
    assert len(lines) == len(specs) and set(keys.values()) == {1}  # every run exactly once: nothing lost, nothing twice


def test_quiet_silences_dask_and_distributed_stays_unimported_without_dask(tmp_path: Path) -> None:
    argv = ["bench", "--scenarios", "empty", "--planners", "rrtconnect", "--seeds", "2", "--time", "0.5", "--jobs", "2"]
    quiet = subprocess.run(
        [sys.executable, "-m", "motionlab.scenarios.cli", *argv, "--dask", "local", "--quiet", "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=300, cwd=REPO_ROOT,
    )
    assert quiet.returncode == 0, quiet.stderr
    assert quiet.stderr == ""
    lazy = subprocess.run(
        [sys.executable, "-c", "import sys\nimport motionlab.scenarios.cli.bench, motionlab.scenarios.benchmark.executors\n"
         "print('distributed' in sys.modules, 'dask' in sys.modules)"],
        capture_output=True, text=True, timeout=120, cwd=REPO_ROOT,
    )
    assert lazy.stdout.split() == ["False", "False"], lazy.stderr


def test_a_dashboard_needs_a_local_cluster() -> None:
    with pytest.raises(ValueError, match="--dask-dashboard: only with --dask local"):
        DaskBackend("tcp://127.0.0.1:9", 1, dashboard=True)
