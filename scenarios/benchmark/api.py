"""``run_benchmark``: the planner comparison of ``motionlab bench`` as one library call."""

from __future__ import annotations

from collections.abc import Sequence
from contextlib import closing
from pathlib import Path

from motionlab.geometry.errors import InputError
from motionlab.planning.problem import Scenario
from motionlab.scenarios.benchmark.directory_lock import locked_directory
from motionlab.scenarios.benchmark.executors import capped_jobs, make_backend, validate_jobs
from motionlab.scenarios.benchmark.outputs import bench_file_names, write_outputs
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.benchmark.report import ReportInputs
from motionlab.scenarios.benchmark.runs import RunSpec, build_runs, parse_config, require_comparable_results, validate_sweep
from motionlab.scenarios.benchmark.stats import ConfigSummary
from motionlab.scenarios.benchmark.store import ResultStore
from motionlab.scenarios.benchmark.sweep import run_sweep
from motionlab.scenarios.output_files import checked_outputs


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
    wait: bool = False,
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
    wait
        If another process is writing ``out``, wait for it instead of raising.

    Returns
    -------
    (records, summaries, report path)
        This call's records; the summaries and the report cover every run in ``out``.

    Raises
    ------
    InputError
        If two different scenarios share a name, ``out`` holds results of a different problem of
        that name or of another budget (``require_comparable_results``), a file it writes is there
        but is not a regular file (a directory, FIFO, ...: checked before any run), or another
        process is writing ``out`` and ``wait`` is false.
    """
    configs = [parse_config(name) for name in planners]
    validate_sweep(seeds, time_limit)
    specs = build_runs(list(scenarios), configs, seeds, time_limit)
    return run_specs(specs, out, jobs, dask, show_progress, infeasible, command, wait)


def run_specs(
    specs: Sequence[RunSpec],
    out: Path,
    jobs: int = 1,
    dask: str | None = None,
    show_progress: bool = False,
    infeasible: frozenset[str] = frozenset(),
    command: str = "run_specs",
    wait: bool = False,
) -> tuple[list[RunRecord], list[ConfigSummary], Path]:
    """Run prepared runs (``RunSpec``) like ``run_benchmark``: one writer per ``out``, resumable, then the outputs.

    The arguments after ``specs`` and the return value are those of ``run_benchmark``. Each problem
    name must stand for one problem, here and in ``out``, and each scenario name and configuration
    for one budget (``require_comparable_results``); several problems may share a scenario name,
    as ``bench_families`` groups a family's problems under the family's name.

    Raises
    ------
    InputError
        If the runs are not comparable with each other or with the results in ``out``, a name
        ``motionlab bench`` would write there for them (``bench_file_names``) is not a regular file, or
        another process is writing ``out`` and ``wait`` is false.
    """
    validate_jobs(jobs)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:  # a file in the way, no permission, a name too long
        raise InputError(f"cannot create {out}: {error.strerror or error}", field="out") from None
    checked_outputs(out, bench_file_names(dict.fromkeys(spec.scenario for spec in specs), scaling=False), "out")  # before any run
    with locked_directory(out, wait=wait, option="out"):
        store = ResultStore(out)
        require_comparable_results(specs, store.records.values())
        todo = sum(spec.key not in store.records for spec in specs)
        with closing(make_backend(capped_jobs(jobs, todo), dask)) as backend:
            records = run_sweep(specs, store, backend, show_progress=show_progress)
        inputs = ReportInputs(command=command, infeasible=infeasible)
        report, summaries = write_outputs(list(store.records.values()), out, inputs)
    return records, summaries, report
