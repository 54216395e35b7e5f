"""``run_benchmark``: the planner comparison of ``motionlab bench`` as one library call."""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from contextlib import closing
from pathlib import Path
from typing import TypeVar

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import described
from motionlab.planning.problem import Scenario
from motionlab.scenarios.benchmark.directory_lock import locked_directory
from motionlab.scenarios.benchmark.executors import capped_jobs, check_dask_address, make_backend, validate_jobs
from motionlab.scenarios.benchmark.outputs import bench_file_names, write_outputs
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.benchmark.report import ReportInputs
from motionlab.scenarios.benchmark.runs import RunSpec, build_runs, parse_config, require_comparable_results, validate_sweep
from motionlab.scenarios.benchmark.stats import ConfigSummary
from motionlab.scenarios.benchmark.store import ResultStore
from motionlab.scenarios.benchmark.sweep import run_sweep
from motionlab.scenarios.output_files import checked_outputs

T = TypeVar("T")


def run_benchmark(
    scenarios: Sequence[Scenario],
    planners: Sequence[str],
    seeds: int,
    time_limit: float,
    out: Path | str,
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
        Output directory (a ``Path`` or a string; created with its parents): results.csv/jsonl
        (a rerun resumes), logs, benchmark.db, plots, report.md.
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
        If ``scenarios`` or ``planners`` is empty or not a list of ``Scenario`` objects or config
        strings (a single string or Scenario included), if two different scenarios share a name,
        ``out`` holds results of a different problem of that name or of another budget
        (``require_comparable_results``), a file it writes is there
        but is not a regular file (a directory, FIFO, ...: checked before any run), or another
        process is writing ``out`` and ``wait`` is false.
    """
    configs = [parse_config(name) for name in _items(planners, "planners", str, "planner configs such as ['rrtconnect', 'prm+shortcut']")]
    validate_sweep(seeds, time_limit)
    chosen = _items(scenarios, "scenarios", Scenario, "Scenario objects (builtin_scenario, load_scenario, resolve_scenario)")
    specs = build_runs(chosen, configs, seeds, time_limit)
    return run_specs(specs, out, jobs, dask, show_progress, infeasible, command, wait)


def _items(values: object, field: str, kind: type[T], expected: str) -> list[T]:
    """``values`` as a non-empty list of ``kind``; anything else is an ``InputError`` naming ``field`` (or ``field[i]``).

    A string is not a list of configs (``"rrt"`` ran as the planners 'r', 'r', 't'), nor a single Scenario a list of them.
    """
    if isinstance(values, (str, bytes, Scenario)) or not isinstance(values, Iterable):
        raise InputError(f"{field}: expected a list of {expected}, got {described(values)}")
    items = list(values)
    if not items:
        raise InputError(f"{field}: expected at least one, got none")
    for index, item in enumerate(items):
        if not isinstance(item, kind):
            raise InputError(f"{field}[{index}]: expected a {kind.__name__}, got {described(item)}")
    return items


def _output_directory(out: object) -> Path:
    """``out`` (a ``Path`` or a string) as a ``Path``, created with its parents; an ``InputError`` naming ``out`` otherwise."""
    if not isinstance(out, (str, os.PathLike)) or not os.fspath(out):
        raise InputError(f"expected a directory path, got {described(out)}", field="out")
    directory = Path(out)
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as error:  # a file in the way, no permission, a name too long
        raise InputError(f"cannot create {directory}: {error.strerror or error}", field="out") from None
    return directory


def run_specs(
    specs: Sequence[RunSpec],
    out: Path | str,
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
        If there are no runs, ``out`` is not a path or cannot be created, the runs are not
        comparable with each other or with the results in ``out``, a name ``motionlab bench`` would write there for them (``bench_file_names``) is not a regular file, or
        another process is writing ``out`` and ``wait`` is false.
    """
    validate_jobs(jobs)
    if not specs:
        raise InputError("expected at least one run, got none", field="specs")
    check_dask_address(dask)  # before out is created: an unreachable scheduler leaves nothing behind
    out = _output_directory(out)
    checked_outputs(out, bench_file_names(dict.fromkeys(spec.scenario for spec in specs), scaling=False), "out")  # before any run
    with locked_directory(out, wait=wait):
        store = ResultStore(out)
        require_comparable_results(specs, store.records.values())
        todo = sum(spec.key not in store.records for spec in specs)
        with closing(make_backend(capped_jobs(jobs, todo), dask)) as backend:
            records = run_sweep(specs, store, backend, show_progress=show_progress)
        inputs = ReportInputs(command=command, infeasible=infeasible)
        written, summaries = write_outputs(list(store.records.values()), out, inputs)
    return records, summaries, written["report"]
