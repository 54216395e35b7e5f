"""report.md and the console summary table."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from motionlab.scenarios.benchmark.comparison import comparison_section
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.benchmark.stats import ConfigSummary, Quartiles

METRICS = """\
## Metrics

- **success**: the share of runs that returned an exact, verified collision-free path
  within the time budget, with a Wilson 95% score interval (Wilson 1927), which stays
  meaningful at 0 and 100%. Infeasible scenarios must show 0% and no path in any row.
  A path that fails the exact continuous check (possible with discrete edge checks) is
  a failure, counted in the `invalid_path` column of the CSV, the `invalid` column of the
  table and under "Invalid paths".
- **time**: seconds from the start of `solve` to the first solution, over successful
  runs: median and interquartile range [Q1-Q3]. Feasible planners (prm, rrt, rrtconnect)
  stop there; optimizing ones (prmstar, lazyprmstar) keep improving until the budget
  ends, and their cost over time is in `cost_over_time.png` and the `progress` table of
  `benchmark.db`.
- **length**: the final path's length, the sum over disks of the distance each disk
  travels (OMPL's path length in the compound space), after shortcutting for `+shortcut`
  configurations. `raw_length` in the CSV is the length before shortcutting (empty for Klampt's
  `+shortcut` configurations, which shortcut while they plan and return only the shortcut path).
- **clearance**: the smallest gap, computed exactly, between any disk and an obstacle, a
  wall or another disk anywhere along the path (not only at its waypoints). Larger is
  safer; a short path is usually a close one.
- **turning**: the sum of turning angles (rad) between consecutive path segments, summed
  over disks: 0 for straight lines, larger for jerkier paths.
- **memory**: peak resident memory of the worker process during the run (MB); `run_memory_mb`
  in the CSV is what planning added to the process's resident memory.
- **checks**: `state_checks` and `edge_checks` count validity and exact edge-check calls;
  `roadmap_vertices` and `roadmap_edges` the planner's graph size.

Every run executes in its own fresh worker process with its own seed, since OMPL's seed
takes effect once per process; the same seeds give the same paths on the local pool and
on Dask. Times depend on the machine and on what else it runs.
"""


@dataclass(frozen=True)
class ReportInputs:
    """What the report describes beyond the summaries.

    Attributes
    ----------
    command
        The command line that last wrote into the directory.
    setup
        The sentence saying which runs the tables cover (``setup_sentence``).
    infeasible
        Scenario names that are infeasible by construction.
    plots
        PNG files (relative to the report) with a caption each.
    viewers
        Scenario name -> viewer HTML of its best path (relative to the report).
    extra_sections
        Further markdown appended before the metrics section.
    """

    command: str
    setup: str = ""
    infeasible: frozenset[str] = frozenset()
    plots: tuple[tuple[str, str], ...] = ()
    viewers: tuple[tuple[str, str], ...] = ()
    extra_sections: tuple[str, ...] = ()


def _listing(values: Sequence[float], unit: str) -> str:
    """``"2 s"`` or ``"0.2 s and 2 s"`` for the distinct values."""
    words = [f"{v:g}{unit}" for v in sorted(set(values))]
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " and " + words[-1]


def setup_sentence(records: Sequence[RunRecord]) -> str:
    """Which runs the report covers, e.g. ``"40 runs: seeds 1-10 per planner and scenario, 2 s budget per run."``,
    or ``"... seed 1 per planner and problem (100 problems in 2 families) ..."`` for family sweeps.

    The report covers every readable row of the directory, which may come from
    several commands (one after the other, see ``directory_lock``).
    """
    if not records:
        return "0 runs."
    seeds = [r.seed for r in records]
    budgets = [r.time_limit_s for r in records]
    span = f"seed {seeds[0]}" if min(seeds) == max(seeds) else f"seeds {min(seeds)}-{max(seeds)}"
    plural = "budget" if len(set(budgets)) == 1 else "budgets"
    problems, scenarios = len({r.problem for r in records}), len({r.scenario for r in records})
    if problems > scenarios:  # a family's problems grouped under its name (bench_families)
        each = f"per planner and problem ({problems:,} problems in {scenarios} {'family' if scenarios == 1 else 'families'})"
    else:
        each = "per planner and scenario"
    return f"{len(records)} runs: {span} {each}, {_listing(budgets, ' s')} {plural} per run."


def _range(q: Quartiles, digits: int) -> str:
    if q.count == 0:
        return "-"
    return f"{q.median:.{digits}f} [{q.q1:.{digits}f}-{q.q3:.{digits}f}]"


def _median(q: Quartiles, digits: int) -> str:
    return "-" if q.count == 0 or not math.isfinite(q.median) else f"{q.median:.{digits}f}"


def _success(s: ConfigSummary) -> str:
    low, high = s.success_interval
    return f"{100 * s.success_rate:.0f}% [{100 * low:.0f}-{100 * high:.0f}]"


HEADERS = ("scenario", "planner", "runs", "success [95% CI]", "invalid", "time s [IQR]", "length [IQR]", "clearance", "turning rad", "peak MB")
"""Columns of the summary table; ``invalid`` counts the runs whose returned path failed the exact check (failures)."""


def _rows(summaries: Sequence[ConfigSummary]) -> list[tuple[str, ...]]:
    return [
        (
            s.scenario,
            s.config,
            str(s.runs),
            _success(s),
            str(s.invalid_paths),
            _range(s.time, 3),
            _range(s.length, 2),
            _median(s.clearance, 4),
            _median(s.smoothness, 1),
            "-" if math.isnan(s.peak_memory_mb) else f"{s.peak_memory_mb:.0f}",
        )
        for s in summaries
    ]


def markdown_table(summaries: Sequence[ConfigSummary]) -> str:
    """The summary as a markdown table (medians with interquartile ranges)."""
    lines = ["| " + " | ".join(HEADERS) + " |", "|" + "|".join("---" for _ in HEADERS) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in _rows(summaries)]
    return "\n".join(lines)


def console_table(summaries: Sequence[ConfigSummary]) -> str:
    """The summary as a fixed-width text table."""
    rows = [HEADERS, *_rows(summaries)]
    widths = [max(len(row[i]) for row in rows) for i in range(len(HEADERS))]
    return "\n".join("  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows)


def write_report(summaries: Sequence[ConfigSummary], inputs: ReportInputs, path: Path) -> Path:
    """Write report.md: setup, summary table, the comparison, plots, viewer links and the metric definitions."""
    lines = [
        "# motionlab benchmark report",
        "",
        f"Last written by `{inputs.command}`; the tables cover every run in this directory.",
        "",
        inputs.setup,
        "",
        "## Summary",
        "",
        "Medians over successful runs with [Q1-Q3]; success with its Wilson 95% interval.",
        "",
        markdown_table(summaries),
        "",
    ]
    infeasible = sorted({s.scenario for s in summaries} & inputs.infeasible)
    if infeasible:
        solved = sum(s.successes for s in summaries if s.scenario in inputs.infeasible)
        lines += [f"Infeasible by construction: {', '.join(infeasible)} ({solved} runs returned a verified path; expected 0).", ""]
    invalid = sum(s.invalid_paths for s in summaries)
    lines += [
        f"Invalid paths: {invalid} runs returned a path that fails the exact continuous check; they count as failures."
        if invalid
        else "Invalid paths: none; every path a planner returned passed the exact continuous check.",
        "",
    ]
    overran = sum(s.overran for s in summaries)
    if overran:
        lines += [
            f"Overran: {overran} {'run was' if overran == 1 else 'runs were'} still busy at the deadline (twice the budget "
            "plus an allowance) and killed; they count as failures (`overran` in results.csv, status Crash in benchmark.db).",
            "",
        ]
    lines.append(comparison_section(summaries))
    if inputs.plots:
        lines += ["## Plots", ""]
        for file, caption in inputs.plots:
            lines += [f"![{caption}]({file})", ""]
    if inputs.viewers:
        lines += ["## Best paths", "", "Shortest successful path per scenario, as a self-contained meshcat page:", ""]
        lines += [f"- {scenario}: [{file}]({file})" for scenario, file in inputs.viewers]
        lines.append("")
    for section in inputs.extra_sections:
        lines += [section.rstrip(), ""]
    lines.append(METRICS)
    path.write_text("\n".join(lines), encoding="utf-8")
    return path
