"""Everything ``motionlab bench`` writes from the records of a sweep, besides the result rows."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import replace
from pathlib import Path

from motionlab.scenarios.benchmark import plots
from motionlab.scenarios.benchmark.arena_db import write_database
from motionlab.scenarios.benchmark.directory_lock import LOCK_NAME
from motionlab.scenarios.benchmark.experiments import experiment_name, group_experiments
from motionlab.scenarios.benchmark.ompl_log import log_name, write_logs
from motionlab.scenarios.benchmark.report import ReportInputs, setup_sentence, write_report
from motionlab.scenarios.benchmark.stats import ConfigSummary, summarize
from motionlab.scenarios.benchmark.viewer_pages import page_name, write_best_paths
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.benchmark.store import CSV_NAME, JSONL_NAME

REPORT_NAME = "report.md"
DATABASE_NAME = "benchmark.db"
LOG_DIRECTORY = "logs"
PLOT_NAMES = {"success": "success.png", "time": "time.png", "length": "length.png", "cost_over_time": "cost_over_time.png"}
"""The plots of every sweep, by what they show."""
SCALING_PLOT_NAME = "scaling.png"
"""The plot of the scaling study."""


def bench_file_names(scenarios: Iterable[str], scaling: bool) -> list[str]:
    """Every file a bench into one directory may write there, as paths relative to it, for the ``scenarios`` it runs.

    The lock, the result rows, the database, the plots (``scaling.png`` too when ``scaling``), the report, and each
    scenario's OMPL log and best-path page. Not here: the logs and pages of scenarios that only earlier runs into
    the directory ran, and of the scaling study's generated problems (named only once read or generated).
    """
    names = [LOCK_NAME, JSONL_NAME, CSV_NAME, DATABASE_NAME, REPORT_NAME, *PLOT_NAMES.values(), *([SCALING_PLOT_NAME] if scaling else [])]
    for scenario in scenarios:
        names += [f"{LOG_DIRECTORY}/{log_name(experiment_name(scenario))}", page_name(scenario)]
    return names


def write_outputs(records: Sequence[RunRecord], out: Path, inputs: ReportInputs) -> tuple[dict[str, Path], list[ConfigSummary]]:
    """Write OMPL logs, benchmark.db, PNG plots, best-path pages and report.md into ``out``.

    ``records`` are every readable row of the directory (``ResultStore.records``),
    not only this command's, so a second command into the same directory
    adds to what the first wrote. Returns what was written, by kind (``report``,
    ``database``, ``logs``, each plot's key of ``PLOT_NAMES``, and ``page <scenario>``
    per best-path page), and the per-(scenario, configuration) summaries.
    """
    summaries = summarize(records)
    experiments = group_experiments(records)
    write_logs(experiments, out / LOG_DIRECTORY)
    write_database(experiments, out / DATABASE_NAME)
    figures = {
        "success": (plots.success_bars(summaries, out / PLOT_NAMES["success"]), "success rate with Wilson 95% intervals"),
        "time": (plots.time_boxplots(records, out / PLOT_NAMES["time"]), "time to first solution"),
        "length": (plots.length_boxplots(records, out / PLOT_NAMES["length"]), "path length"),
        "cost_over_time": (plots.cost_over_time(records, out / PLOT_NAMES["cost_over_time"]), "best path length over time, optimizing planners"),
    }
    drawn = {kind: path for kind, (path, _) in figures.items() if path is not None}
    pages = write_best_paths(records, out)
    inputs = replace(
        inputs,
        setup=setup_sentence(records),
        plots=inputs.plots + tuple((path.name, caption) for path, caption in figures.values() if path is not None),
        viewers=tuple((scenario, path.name) for scenario, path in pages.items()),
    )
    report = write_report(summaries, inputs, out / REPORT_NAME)
    written = {"report": report, "database": out / DATABASE_NAME, "logs": out / LOG_DIRECTORY, **drawn}
    return written | {f"page {scenario}": path for scenario, path in pages.items()}, summaries
