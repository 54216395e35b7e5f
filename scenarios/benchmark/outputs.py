"""Everything ``motionlab bench`` writes from the records of a sweep, besides the result rows."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from motionlab.scenarios.benchmark import plots
from motionlab.scenarios.benchmark.arena_db import write_database
from motionlab.scenarios.benchmark.experiments import group_experiments
from motionlab.scenarios.benchmark.ompl_log import write_logs
from motionlab.scenarios.benchmark.report import ReportInputs, setup_sentence, write_report
from motionlab.scenarios.benchmark.stats import ConfigSummary, summarize
from motionlab.scenarios.benchmark.viewer_pages import write_best_paths
from motionlab.scenarios.benchmark.record import RunRecord

REPORT_NAME = "report.md"
DATABASE_NAME = "benchmark.db"
LOG_DIRECTORY = "logs"


def write_outputs(records: Sequence[RunRecord], out: Path, inputs: ReportInputs) -> tuple[Path, list[ConfigSummary]]:
    """Write OMPL logs, benchmark.db, PNG plots, best-path pages and report.md into ``out``.

    ``records`` are every readable row of the directory (``ResultStore.records``),
    not only this command's, so a second command into the same directory
    adds to what the first wrote. Returns the report path and the
    per-(scenario, configuration) summaries.
    """
    summaries = summarize(records)
    experiments = group_experiments(records)
    write_logs(experiments, out / LOG_DIRECTORY)
    write_database(experiments, out / DATABASE_NAME)
    figures = [
        (plots.success_bars(summaries, out / "success.png"), "success rate with Wilson 95% intervals"),
        (plots.time_boxplots(records, out / "time.png"), "time to first solution"),
        (plots.length_boxplots(records, out / "length.png"), "path length"),
        (plots.cost_over_time(records, out / "cost_over_time.png"), "best path length over time, optimizing planners"),
    ]
    pages = write_best_paths(records, out)
    inputs = replace(
        inputs,
        setup=setup_sentence(records),
        plots=inputs.plots + tuple((path.name, caption) for path, caption in figures if path is not None),
        viewers=tuple((scenario, path.name) for scenario, path in pages.items()),
    )
    return write_report(summaries, inputs, out / REPORT_NAME), summaries
