"""Benchmark: the ``motionlab bench`` runner's throughput and its overhead per run.

Run ``python -m motionlab.scenarios.benchmark.throughput [--runs 40] [--time 0.5] [--no-dask]``.

Throughput
    A ``runs``-run sweep (the default planner configurations on ``empty`` and
    ``narrow_passage``, ``time`` s budget) through the local pool with
    ``--jobs 1`` and with ``--jobs 2``; prints runs per second of each and
    their ratio. Each pool first completes one untimed run, so the one-off
    fork-server start-up (importing the stack and loading the kernels, about
    2 s) is reported separately and not counted.
Overhead
    ``runs`` trivial runs (RRT-Connect, one disk in an empty square: about a
    millisecond of planning) with 1 and 2 workers, on the local pool and on a
    loopback Dask ``LocalCluster`` (``--dask local``, unless ``--no-dask``).
    The runner's overhead per run and worker is the sweep's wall time times
    the workers, per run, minus the time spent inside the worker's run
    (rebuilding the scenario, planning, measuring), so it covers forking the
    single-use worker, shipping the spec and the record (through the
    scheduler, on Dask), and storing the row in results.csv/results.jsonl.
    Cluster and pool start-up are not counted.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from motionlab.geometry.shapes import Rectangle
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet
from motionlab.scenarios.benchmark.executors import LOCAL_CLUSTER, Backend, LocalPool, make_backend
from motionlab.scenarios.benchmark.runs import DEFAULT_CONFIGS, PlannerConfig, RunSpec, build_runs, parse_config
from motionlab.scenarios.benchmark.store import ResultStore
from motionlab.scenarios.benchmark.sweep import run_sweep
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.problems.catalog import resolve_scenario

TRIVIAL = Scenario(
    "trivial",
    Rectangle(0.0, 0.0, 1.0, 1.0),
    DiskFleet(np.array([0.05])),
    (),
    (),
    np.array([0.2, 0.2]),
    np.array([0.8, 0.8]),
)
"""One disk crossing an empty square: planning takes about a millisecond."""


def timed_sweep(specs: Sequence[RunSpec], backend: Backend) -> tuple[float, float, list[RunRecord]]:
    """(start-up s, sweep wall s, records) of ``specs`` through ``backend``, which this closes.

    One untimed run first warms the back end (fork server, kernels), so the
    one-off start-up is reported apart from the sweep.
    """
    try:
        with tempfile.TemporaryDirectory() as tmp:
            store = ResultStore(Path(tmp))
            t0 = time.perf_counter()
            run_sweep([replace(specs[0], seed=10_000 + specs[0].seed)], store, backend, show_progress=False)
            t1 = time.perf_counter()
            records = run_sweep(specs, store, backend, show_progress=False)
            t2 = time.perf_counter()
    finally:
        backend.close()
    return t1 - t0, t2 - t1, records


def sweep_specs(runs: int, time_limit: float) -> list[RunSpec]:
    """``runs`` runs of the default configurations on empty and narrow_passage."""
    scenarios = [resolve_scenario("empty"), resolve_scenario("narrow_passage")]
    configs = [parse_config(name) for name in DEFAULT_CONFIGS]
    per_seed = len(scenarios) * len(configs)
    return build_runs(scenarios, configs, -(-runs // per_seed), time_limit)[:runs]


def main(argv: Sequence[str] | None = None) -> int:
    """Print throughput with 1 and 2 jobs, their ratio, and the overhead per trivial run on each back end."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=40, help="runs per sweep")
    parser.add_argument("--time", type=float, default=0.5, help="budget per run of the throughput sweep (s)")
    parser.add_argument("--no-dask", action="store_true", help="measure the local pool only")
    args = parser.parse_args(argv)
    specs = sweep_specs(args.runs, args.time)
    print(f"throughput sweep: {len(specs)} runs, default planner configurations, {args.time:g} s budget")
    rates = {}
    for jobs in (1, 2):
        startup, wall, records = timed_sweep(specs, LocalPool(jobs))
        rates[jobs] = len(specs) / wall
        planning = sum(r.worker_time_s for r in records)
        print(
            f"  --jobs {jobs}: {wall:6.2f} s, {rates[jobs]:5.2f} runs/s "
            f"(planning {planning:.2f} s in workers; pool start-up {startup:.2f} s, not counted)"
        )
    print(f"  speed-up --jobs 2 / --jobs 1: {rates[2] / rates[1]:.2f}x")

    trivial = build_runs([TRIVIAL], [PlannerConfig("rrtconnect")], args.runs, 0.05)
    print(f"overhead: {len(trivial)} trivial runs (rrtconnect, one disk, empty square)")
    backends: list[tuple[str, Callable[[int], Backend]]] = [("local pool", lambda jobs: LocalPool(jobs))]
    if not args.no_dask:
        backends.append(("dask local", lambda jobs: make_backend(jobs, LOCAL_CLUSTER, quiet=True)))
    for name, make in backends:
        for jobs in (1, 2):
            startup, wall, records = timed_sweep(trivial, make(jobs))
            inside = float(np.mean([r.worker_time_s for r in records]))
            overhead = wall * jobs / len(trivial) - inside
            print(
                f"  {name}, {jobs} worker{'s' * (jobs > 1)}: {1e3 * wall / len(trivial):6.1f} ms wall per run, "
                f"{1e3 * inside:5.1f} ms inside the run, runner overhead {1e3 * overhead:5.1f} ms per run per worker "
                f"(start-up {startup:.1f} s, not counted)"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
