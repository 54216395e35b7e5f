"""Summary statistics: success rates with Wilson score intervals, medians and quartiles.

Reference
---------
Wilson, E. B. (1927), "Probable inference, the law of succession, and
statistical inference", JASA 22(158). Unlike the normal-approximation
interval it stays inside [0, 1] and is informative at 0 or n successes,
which is where planner benchmarks often are.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.stats import binomtest

from motionlab.geometry.errors import InputError
from motionlab.scenarios.benchmark.record import RunRecord

def wilson_interval(successes: int, trials: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (``scipy.stats.binomtest``).

    Parameters
    ----------
    successes, trials
        Counts, ``0 <= successes <= trials``, ``trials >= 1``.
    confidence
        Confidence level of the two-sided interval, in (0, 1).

    Returns
    -------
    (low, high)
        Bounds of the interval, within [0, 1]; exactly 0 at no successes and exactly 1 when all succeed.
    """
    if trials < 1 or not 0 <= successes <= trials:
        raise InputError(f"wilson_interval: expected 0 <= successes <= trials and trials >= 1, got {successes}/{trials}")
    interval = binomtest(successes, trials).proportion_ci(confidence_level=confidence, method="wilson")
    return float(interval.low), float(interval.high)


@dataclass(frozen=True)
class Quartiles:
    """First quartile, median and third quartile of the finite values, and how many there were."""

    q1: float
    median: float
    q3: float
    count: int


def quartiles(values: Sequence[float]) -> Quartiles:
    """Quartiles (numpy's linear interpolation) of the finite ``values``; NaNs when there are none."""
    finite = np.asarray([v for v in values if math.isfinite(v)], dtype=float)
    if len(finite) == 0:
        return Quartiles(math.nan, math.nan, math.nan, 0)
    q1, median, q3 = np.percentile(finite, [25.0, 50.0, 75.0])
    return Quartiles(float(q1), float(median), float(q3), len(finite))


@dataclass(frozen=True)
class ConfigSummary:
    """How one planner configuration did on one scenario.

    Attributes
    ----------
    scenario, config
        Group keys.
    runs, successes
        Number of runs and of runs that returned an exact, verified path.
    invalid_paths
        Runs whose planner returned a path that fails the exact check (failures).
    overran
        Runs killed still busy at their deadline (failures; ``RunRecord.overran``).
    success_interval
        Wilson 95% interval of the success rate.
    time
        Time to first solution (s) over successful runs.
    length
        Final path length over successful runs (workspace units).
    clearance
        Minimum clearance along the path over successful runs (workspace units).
    smoothness
        Sum of turning angles over successful runs (rad).
    peak_memory_mb
        Median peak resident memory of the worker over the runs that measured it (all but those that
        overran; MB, NaN if none did).
    """

    scenario: str
    config: str
    runs: int
    successes: int
    success_interval: tuple[float, float]
    time: Quartiles
    length: Quartiles
    clearance: Quartiles
    smoothness: Quartiles
    peak_memory_mb: float
    invalid_paths: int = 0
    overran: int = 0

    @property
    def success_rate(self) -> float:
        """Fraction of runs that found an exact path."""
        return self.successes / self.runs


def summarize(records: Sequence[RunRecord]) -> list[ConfigSummary]:
    """One summary per (scenario, configuration), grouped by scenario.

    Scenarios come in the order they first appear in ``records``, and the
    configurations within each in the order they first appear anywhere in
    ``records``, so every scenario lists them alike. Runs finish out of order under parallel
    workers, so the order of the groups' first rows alone would interleave
    scenarios (a ``big_circle`` row between two ``narrow_passage`` ones).
    """
    groups: dict[tuple[str, str], list[RunRecord]] = {}
    scenario_rank: dict[str, int] = {}
    config_rank: dict[str, int] = {}
    for record in records:
        groups.setdefault((record.scenario, record.config), []).append(record)
        scenario_rank.setdefault(record.scenario, len(scenario_rank))
        config_rank.setdefault(record.config, len(config_rank))
    summaries = []
    for (scenario, config), rows in sorted(groups.items(), key=lambda item: (scenario_rank[item[0][0]], config_rank[item[0][1]])):
        solved = [r for r in rows if r.solved and r.exact]
        summaries.append(
            ConfigSummary(
                scenario=scenario,
                config=config,
                runs=len(rows),
                successes=len(solved),
                invalid_paths=sum(r.invalid_path for r in rows),
                overran=sum(r.overran for r in rows),
                success_interval=wilson_interval(len(solved), len(rows)),
                time=quartiles([r.time_to_first_solution_s for r in solved]),
                length=quartiles([r.length for r in solved]),
                clearance=quartiles([r.min_clearance for r in solved]),
                smoothness=quartiles([r.smoothness_rad for r in solved]),
                peak_memory_mb=quartiles([r.peak_rss_mb for r in rows]).median,
            )
        )
    return summaries
