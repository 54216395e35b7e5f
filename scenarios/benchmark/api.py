"""``run_benchmark``: the planner comparison of ``motionlab bench`` as one library call."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from motionlab.planning.problem import Scenario
from motionlab.scenarios.benchmark.executors import make_backend, validate_jobs
from motionlab.scenarios.benchmark.outputs import write_outputs
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.benchmark.report import ReportInputs
from motionlab.scenarios.benchmark.runs import build_runs, parse_config, validate_sweep
from motionlab.scenarios.benchmark.stats import ConfigSummary
from motionlab.scenarios.benchmark.store import ResultStore
from motionlab.scenarios.benchmark.sweep import run_sweep


def run_benchmark(
    scenarios: Sequence[Scenario],
    planners: Sequence[str],
    seeds: int,
    time_limit: float,
    out: Path,
    jobs: int = 1,
    dask: str | None = None,
    show_progress: bool = False,
    infeasible: frozenset[str] = frozenset(),
    command: str = "run_benchmark",
) -> tuple[list[RunRecord], list[ConfigSummary], Path]:
    """Run every (scenario, planner config, seed 1..``seeds``) in a fresh worker and write the outputs into ``out``.

    Parameters
    ----------
    scenarios
        Disk-fleet scenarios.
    planners
        Planner configs: registered names, each optionally with ``+shortcut``.
    seeds, time_limit
        Runs per config and scenario, and the budget of each (s).
    out
        Output directory (must exist): results.csv/jsonl (a rerun resumes), logs, benchmark.db, plots, report.md.
    jobs, dask
        Local worker processes, or a Dask scheduler address (``"local"`` for a loopback cluster).
    show_progress
        Draw a progress bar on stderr.
    infeasible
        Names of scenarios known to have no solution (marked in the report).
    command
        The command line the report quotes.

    Returns
    -------
    (records, summaries, report path)
    """
    configs = [parse_config(name) for name in planners]
    validate_sweep(seeds, time_limit)
    validate_jobs(jobs)
    specs = build_runs(list(scenarios), configs, seeds, time_limit)
    backend = make_backend(jobs, dask)
    try:
        records = run_sweep(specs, ResultStore(out), backend, show_progress=show_progress)
    finally:
        backend.close()
    inputs = ReportInputs(command=command, time_limit_s=time_limit, seeds=seeds, runs=len(records), infeasible=infeasible, extra_sections=())
    report, summaries = write_outputs(records, specs, out, inputs)
    return records, summaries, report
