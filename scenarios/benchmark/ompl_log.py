"""OMPL benchmark log files: the text format ``ompl::tools::Benchmark::saveResultsToStream`` writes.

The grammar is documented in OMPL's "How to Benchmark Planners" page (the
benchmark logfile format, in EBNF); ``ompl_benchmark_statistics.py`` turns
such files into a Planner Arena database. One file per experiment
(scenario), ``<scenario>.log``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from motionlab.scenarios.benchmark.experiments import (
    OMPL_VERSION,
    PLANNER_STATUSES,
    PROGRESS_PROPERTIES,
    RUN_PROPERTIES,
    Experiment,
    Value,
)
from motionlab.scenarios.benchmark.file_names import file_stem


def _data(value: Value) -> str:
    return "" if value is None else repr(value) if isinstance(value, float) else str(value)


def format_log(experiment: Experiment) -> str:
    """The log file text of one experiment."""
    lines = [
        f"OMPL version {OMPL_VERSION}",
        f"Experiment {experiment.name}",
        f"Running on {experiment.host}",
        f"Starting at {experiment.date}",
        "<<<|",
        experiment.setup.rstrip("\n"),
        "|>>>",
        "<<<|",
        experiment.cpuinfo.rstrip("\n"),
        "|>>>",
        f"{experiment.seed} is the random seed",
        f"{experiment.time_limit_s!r} seconds per run",
        "-1 MB per run",
        f"{experiment.run_count} runs per planner",
        f"{experiment.total_time_s!r} seconds spent to collect the data",
        "1 enum type",
        "|".join(("status", *PLANNER_STATUSES)),
        f"{len(experiment.planners)} planners",
    ]
    for block in experiment.planners:
        lines.append(block.name)
        lines.append(f"{len(block.settings)} common properties")
        lines += [f"{name} = {value}" for name, value in block.settings]
        lines.append(f"{len(RUN_PROPERTIES)} properties for each run")
        lines += [f"{name} {kind}" for name, kind, _ in RUN_PROPERTIES]
        lines.append(f"{len(block.runs)} runs")
        lines += ["".join(_data(v) + "; " for v in run) for run in block.runs]
        if block.progress is not None:
            lines.append(f"{len(PROGRESS_PROPERTIES)} progress properties for each run")
            lines += [f"{name} {kind}" for name, kind in PROGRESS_PROPERTIES]
            lines.append(f"{len(block.progress)} runs")
            lines += ["".join(f"{t!r},{c!r},;" for t, c in samples) for samples in block.progress]
        lines.append(".")
    return "\n".join(lines) + "\n"


def log_name(experiment: str) -> str:
    """The file name of experiment ``experiment``'s log: ``<experiment>.log`` (``file_stem``)."""
    return f"{file_stem(experiment)}.log"


def write_logs(experiments: Sequence[Experiment], directory: Path) -> list[Path]:
    """Write ``<experiment>.log`` for each experiment into ``directory``; returns the paths."""
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for experiment in experiments:
        path = directory / log_name(experiment.name)
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(format_log(experiment), encoding="utf-8")
        tmp.replace(path)
        paths.append(path)
    return paths
