"""The N-disk scaling study: N = 2, 3, 4, ... equal disks until success collapses.

Each (N, seed) is its own problem: random collision-free start and goal
configurations (``random_disk_scenario``, generator seeded with ``[N, seed]``)
for N disks in the unit square around a central disk obstacle. N grows until
the best planner configuration's success rate falls to ``collapse_rate`` or
below, or N reaches ``max_disks``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from motionlab.geometry.budget import require_memory
from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import Disk, Pose2
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import MAX_DISKS
from motionlab.scenarios.benchmark.executors import Backend
from motionlab.scenarios.benchmark.runs import FIRST_SEED, PlannerConfig, RunSpec, sweep_cost, validate_sweep
from motionlab.scenarios.problems.json_format import scenario_to_json
from motionlab.scenarios.benchmark.stats import ConfigSummary, summarize
from motionlab.scenarios.benchmark.store import ResultStore
from motionlab.scenarios.benchmark.sweep import run_sweep
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.disks.random_problems import random_disk_scenario


@dataclass(frozen=True)
class ScalingOptions:
    """Parameters of the scaling study.

    Attributes
    ----------
    radius
        Radius of every disk (workspace units; the workspace is the unit square).
    obstacle_radius
        Radius of the central disk obstacle (0 for none).
    first_disks, max_disks
        The range of N.
    collapse_rate
        Stop after the first N at which no configuration succeeds more often than this.
    """

    radius: float = 0.08
    obstacle_radius: float = 0.15
    first_disks: int = 2
    max_disks: int = 12
    collapse_rate: float = 0.2

    def __post_init__(self) -> None:
        if not 0 < self.radius < 0.5 or not 0 <= self.obstacle_radius < 0.5:
            raise InputError("scaling: expected disk and obstacle radii below 0.5 (the workspace is the unit square)")
        if not 1 <= self.first_disks <= self.max_disks:
            raise InputError(f"--max-disks: expected at least {self.first_disks}, got {self.max_disks}")
        if self.max_disks > MAX_DISKS:
            raise InputError(f"--max-disks: expected at most {MAX_DISKS}, the largest fleet, got {self.max_disks:,}")
        if not 0 <= self.collapse_rate < 1:
            raise InputError(f"scaling: collapse_rate must be in [0, 1), got {self.collapse_rate}")


def scenario_name(disks: int) -> str:
    """Group name of the problems with ``disks`` disks."""
    return f"{disks}_disks"


def scaling_scenario(disks: int, seed: int, options: ScalingOptions) -> Scenario:
    """The random problem for ``disks`` disks and ``seed``."""
    obstacles = (Disk(options.obstacle_radius, Pose2(0.5, 0.5)),) if options.obstacle_radius > 0 else ()
    return random_disk_scenario(
        np.full(disks, options.radius),
        np.random.default_rng([disks, seed]),
        obstacles=obstacles,
        obstacle_names=("centre",) * len(obstacles),
        name=scenario_name(disks),
    )


def scaling_specs(disks: int, configs: Sequence[PlannerConfig], seeds: int, time_limit: float, options: ScalingOptions) -> list[RunSpec]:
    """The runs for one N: one random problem per seed, every configuration on each.

    ``InputError`` as ``validate_sweep``, or naming ``seeds`` if the runs' records would not fit in memory
    (``sweep_cost``), before any problem is drawn.
    """
    validate_sweep(seeds, time_limit)
    require_memory(sweep_cost(seeds * len(configs), time_limit, f"{seeds:,} seeds x {len(configs)} planners at {disks} disks"))
    specs = []
    for seed in range(FIRST_SEED, FIRST_SEED + seeds):
        text = scenario_to_json(scaling_scenario(disks, seed, options))
        specs += [RunSpec(scenario_name(disks), text, config, seed, float(time_limit)) for config in configs]
    return specs


@dataclass(frozen=True)
class ScalingResult:
    """Records, specs and per-N summaries of a scaling study; ``disk_counts`` maps group names to N."""

    records: list[RunRecord]
    specs: list[RunSpec]
    summaries: list[ConfigSummary]
    disk_counts: dict[str, int]
    collapsed: bool


def run_scaling(
    configs: Sequence[PlannerConfig],
    seeds: int,
    time_limit: float,
    store: ResultStore,
    backend: Backend,
    options: ScalingOptions = ScalingOptions(),
    show_progress: bool = True,
) -> ScalingResult:
    """Run N = first_disks, first_disks + 1, ... until success collapses (see the module notes).

    With ``show_progress``, each N draws its own bar on stderr, labelled with N.
    """
    records: list[RunRecord] = []
    specs: list[RunSpec] = []
    counts: dict[str, int] = {}
    collapsed = False
    for disks in range(options.first_disks, options.max_disks + 1):
        batch = scaling_specs(disks, configs, seeds, time_limit, options)
        done = run_sweep(batch, store, backend, show_progress, label=f"{disks} disks")
        records += done
        specs += batch
        counts[scenario_name(disks)] = disks
        if max(s.success_rate for s in summarize(done)) <= options.collapse_rate:
            collapsed = True
            break
    return ScalingResult(records, specs, summarize(records), counts, collapsed)


def scaling_section(result: ScalingResult, plot_file: str) -> str:
    """Markdown section of report.md: success per N and configuration, and the plot."""
    configs = list(dict.fromkeys(s.config for s in result.summaries))
    lines = [
        "## N-disk scaling",
        "",
        f"![success, time and length against N]({plot_file})",
        "",
        "| N | " + " | ".join(configs) + " |",
        "|---|" + "---|" * len(configs),
    ]
    by_key = {(s.scenario, s.config): s for s in result.summaries}
    for name, disks in result.disk_counts.items():
        cells = [f"{100 * by_key[name, c].success_rate:.0f}%" for c in configs]
        lines.append(f"| {disks} | " + " | ".join(cells) + " |")
    verdict = "success collapsed" if result.collapsed else "the largest N tried was reached before success collapsed"
    lines += ["", f"Success rate per N (one random problem per seed); {verdict}."]
    return "\n".join(lines)
