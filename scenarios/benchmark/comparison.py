"""The "Comparison" section of report.md: prose derived from the summary table, one finding per criterion.

For every scenario where some planner succeeded, five findings, each naming
the winning planner configuration(s) with the table's numbers:

- **success**: the highest success rate, with its Wilson 95% interval;
- **time**: the lowest median time to the first solution;
- **length**: the lowest median path length;
- **smoothness**: the lowest median total turning (smoothest);
- **proximity**: the lowest median clearance (stays closest to obstacles).

Medians within a relative 1e-9 of each other tie, and every tied
configuration is named. Confidence compares the winner with the best of the
rest: for success their Wilson intervals, for the medians their interquartile
ranges [Q1-Q3]. When they overlap the finding says the ranking is uncertain.
The metrics are computed over successful runs only, so configurations
without a success take part only in the success finding.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

from motionlab.scenarios.benchmark.stats import ConfigSummary, Quartiles

Criterion = Literal["success", "time", "length", "smoothness", "proximity"]

TIE = 1e-9
"""Relative difference below which two medians (or rates) tie."""


@dataclass(frozen=True)
class Metric:
    """How one median criterion reads from a summary and is worded."""

    criterion: Criterion
    value: Callable[[ConfigSummary], Quartiles]
    verb: str
    verb_plural: str
    noun: str
    unit: str
    digits: int


METRICS = (
    Metric("time", lambda s: s.time, "is fastest", "are fastest", "median time to the first solution", " s", 3),
    Metric("length", lambda s: s.length, "gives the shortest paths", "give the shortest paths", "median length", "", 2),
    Metric("smoothness", lambda s: s.smoothness, "gives the smoothest paths", "give the smoothest paths", "median turning", " rad", 1),
    Metric("proximity", lambda s: s.clearance, "stays closest to obstacles", "stay closest to obstacles", "median clearance", "", 4),
)
"""The four median criteria, lowest value best."""


@dataclass(frozen=True)
class Finding:
    """One comparison sentence and the table values it states.

    Attributes
    ----------
    scenario, criterion
        What is compared.
    winners
        Configurations with the best value (several on a tie).
    runner_up
        The best configuration among the rest, or None if there is none.
    overlaps
        Whether the winner's interval overlaps the runner-up's (False without a runner-up).
    sentence
        The markdown sentence.
    """

    scenario: str
    criterion: Criterion
    winners: tuple[str, ...]
    runner_up: str | None
    overlaps: bool
    sentence: str


def _ties(a: float, b: float) -> bool:
    return abs(a - b) <= TIE * max(abs(a), abs(b), 1e-300)


def _names(configs: Sequence[str]) -> str:
    quoted = [f"`{c}`" for c in configs]
    return quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + " and " + quoted[-1]


def _percent(value: float) -> str:
    return f"{100 * value:.0f}%"


def _interval(interval: tuple[float, float]) -> str:
    return f"95% interval {100 * interval[0]:.0f}-{100 * interval[1]:.0f}%"


def _success_finding(scenario: str, rows: Sequence[ConfigSummary]) -> Finding:
    best = max(s.success_rate for s in rows)
    winners = [s for s in rows if _ties(s.success_rate, best)]
    rest = [s for s in rows if s not in winners]
    lead = winners[0]
    each = " each" if len(winners) > 1 else ""
    verb = "succeed" if len(winners) > 1 else "succeeds"
    sentence = (
        f"**Success**: {_names([s.config for s in winners])} {verb} most often, {_percent(best)} "
        f"({lead.successes}/{lead.runs} runs{each}, {_interval(lead.success_interval)})."
    )
    runner = max(rest, key=lambda s: s.success_rate) if rest else None
    overlaps = False
    if runner is None:
        sentence += " No other configuration to compare with."
    else:
        overlaps = runner.success_interval[1] >= lead.success_interval[0]
        sentence += (
            f" Next is `{runner.config}` with {_percent(runner.success_rate)} ({runner.successes}/{runner.runs}, "
            f"{_interval(runner.success_interval)}); "
            + ("the intervals overlap, so this ranking is not certain." if overlaps else "the intervals do not overlap.")
        )
    return Finding(scenario, "success", tuple(s.config for s in winners), None if runner is None else runner.config, overlaps, sentence)


def _format(q: Quartiles, metric: Metric) -> str:
    d = metric.digits
    return f"{q.median:.{d}f}{metric.unit} [IQR {q.q1:.{d}f}-{q.q3:.{d}f}] over {q.count} successful runs"


def _median_finding(scenario: str, rows: Sequence[ConfigSummary], metric: Metric) -> Finding | None:
    measured = [s for s in rows if metric.value(s).count > 0 and math.isfinite(metric.value(s).median)]
    if not measured:
        return None
    best = min(metric.value(s).median for s in measured)
    winners = [s for s in measured if _ties(metric.value(s).median, best)]
    rest = [s for s in measured if s not in winners]
    verb = metric.verb if len(winners) == 1 else metric.verb_plural
    tie = " (a tie)" if len(winners) > 1 else ""
    sentence = f"**{metric.criterion.capitalize()}**: {_names([s.config for s in winners])} {verb}{tie}: {metric.noun} "
    sentence += "; ".join(f"{_format(metric.value(s), metric)}" for s in winners) + "."
    runner = min(rest, key=lambda s: metric.value(s).median) if rest else None
    overlaps = False
    if runner is None:
        sentence += " No other configuration to compare with."
    else:
        next_ = metric.value(runner)
        overlaps = any(next_.q1 <= metric.value(w).q3 for w in winners)
        sentence += f" Next is `{runner.config}` with {_format(next_, metric)}; " + (
            "the interquartile ranges overlap, so this ranking is not certain."
            if overlaps
            else "the interquartile ranges do not overlap."
        )
    return Finding(scenario, metric.criterion, tuple(s.config for s in winners), None if runner is None else runner.config, overlaps, sentence)


def compare(summaries: Sequence[ConfigSummary]) -> dict[str, list[Finding]]:
    """The findings per scenario, in the table's order (module notes); empty for a scenario nobody solved."""
    scenarios: dict[str, list[ConfigSummary]] = {}
    for summary in summaries:
        scenarios.setdefault(summary.scenario, []).append(summary)
    findings: dict[str, list[Finding]] = {}
    for scenario, rows in scenarios.items():
        if not any(s.successes for s in rows):
            findings[scenario] = []
            continue
        found = [_success_finding(scenario, rows)]
        found += [f for f in (_median_finding(scenario, rows, m) for m in METRICS) if f is not None]
        findings[scenario] = found
    return findings


def comparison_section(summaries: Sequence[ConfigSummary]) -> str:
    """The markdown "Comparison" section for report.md."""
    lines = [
        "## Comparison",
        "",
        "Derived from the summary table: per scenario, the best configuration on each criterion with its numbers, "
        "and whether its interval (Wilson 95% for success, the interquartile range otherwise) overlaps the next "
        "best one's. Lower is better for time, length, turning and clearance (the lowest clearance stays closest "
        "to obstacles).",
        "",
    ]
    for scenario, found in compare(summaries).items():
        lines += [f"### {scenario}", ""]
        if not found:
            runs = sum(s.runs for s in summaries if s.scenario == scenario)
            lines += [f"- No configuration found a path in any of the {runs} runs; there is nothing to compare.", ""]
            continue
        lines += [f"- {f.sentence}" for f in found]
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"
