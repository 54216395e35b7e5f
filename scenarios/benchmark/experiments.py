"""Benchmark records grouped the way OMPL's benchmark tools see them.

``ompl::tools::Benchmark`` calls one problem an *experiment* and each planner
configuration in it a *planner*, whose runs carry typed properties
(``"time REAL"``, ``"solved BOOLEAN"``, ...) and optional progress samples.
``ompl_log`` writes this model as OMPL log files and ``arena_db`` as a
Planner Arena database, so both describe the same runs with the same
property names.
"""

from __future__ import annotations

import math
import os
import platform
import socket
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from datetime import datetime, timezone

from motionlab.scenarios.benchmark.record import RunRecord

PLANNER_STATUSES = (
    "Unknown status",
    "Invalid start",
    "Invalid goal",
    "Unrecognized goal type",
    "Timeout",
    "Approximate solution",
    "Exact solution",
    "Crash",
    "Abort",
    "Infeasible",
)
"""``ompl::base::PlannerStatus`` values in enum order: the ``status`` enum of logs and databases."""

OMPL_VERSION = "1.7.0"

Value = float | int | None


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


RUN_PROPERTIES: tuple[tuple[str, str, Callable[[RunRecord], Value]], ...] = (
    ("time", "REAL", lambda r: r.total_time_s),
    ("memory", "REAL", lambda r: _finite(r.run_memory_mb)),
    ("solved", "BOOLEAN", lambda r: int(r.solved)),
    ("invalid path", "BOOLEAN", lambda r: int(r.invalid_path)),
    ("approximate solution", "BOOLEAN", lambda r: int(r.solved and not r.exact)),
    ("status", "ENUM", lambda r: PLANNER_STATUSES.index(r.status)),
    ("time to first solution", "REAL", lambda r: _finite(r.time_to_first_solution_s)),
    ("first solution cost", "REAL", lambda r: _finite(r.first_solution_cost)),
    ("solution length", "REAL", lambda r: _finite(r.raw_length)),
    ("simplification time", "REAL", lambda r: _finite(r.simplify_time_s) if r.shortcut else None),
    ("simplified solution length", "REAL", lambda r: _finite(r.length) if r.shortcut else None),
    ("solution clearance", "REAL", lambda r: _finite(r.min_clearance)),
    ("solution turning angle", "REAL", lambda r: _finite(r.smoothness_rad)),
    ("solution segments", "INTEGER", lambda r: r.waypoints - 1 if r.solved else None),
    ("graph states", "INTEGER", lambda r: r.roadmap_vertices),
    ("graph motions", "INTEGER", lambda r: r.roadmap_edges),
    ("state checks", "INTEGER", lambda r: r.state_checks),
    ("edge checks", "INTEGER", lambda r: r.edge_checks),
    ("sampled states", "INTEGER", lambda r: r.sampled_states),
    ("peak rss", "REAL", lambda r: _finite(r.peak_rss_mb)),
    ("seed", "INTEGER", lambda r: r.seed),
)
"""(name, type, value) of every per-run property, in column order."""

PROGRESS_PROPERTIES = (("time", "REAL"), ("best cost", "REAL"))
"""Progress samples of optimizing planners: (s, path length)."""


@dataclass(frozen=True)
class PlannerBlock:
    """The runs of one planner configuration within an experiment that planned with the same settings.

    A configuration's runs may differ in their settings: OMPL's default ``range`` follows the
    problem's bounds, so the problems ``bench_families`` groups under one family can each have
    their own. Each distinct set of settings is then a block of its own, under the same name.
    """

    name: str
    settings: tuple[tuple[str, str], ...]
    runs: tuple[tuple[Value, ...], ...]
    progress: tuple[tuple[tuple[float, float], ...], ...] | None


@dataclass(frozen=True)
class Experiment:
    """One scenario's runs, with the preamble fields OMPL's log format carries."""

    name: str
    host: str
    date: str
    setup: str
    cpuinfo: str
    seed: int
    time_limit_s: float
    run_count: int
    total_time_s: float
    planners: tuple[PlannerBlock, ...]


def experiment_name(scenario: str) -> str:
    """A scenario name without whitespace (OMPL's log parser splits lines on it)."""
    return "_".join(scenario.split()) or "NO_NAME"


def _planner_settings(record: RunRecord) -> tuple[tuple[str, str], ...]:
    """The settings run ``record`` planned with, each name once: the run's own, then its recorded parameters.

    The run's own are ``planner``, ``shortcut`` and ``time_limit`` (s); the parameters are its
    ``params`` (``name=value;...``) in their recorded order. A parameter of the same name as one of
    the run's own settings states it again (Klampt runs recorded ``shortcut=1.0`` among their
    params before they left it to the run's ``shortcut``), so it is not written a second time.
    """
    own = {"planner": record.planner, "shortcut": str(record.shortcut).lower(), "time_limit": repr(record.time_limit_s)}
    params = (item.partition("=") for item in record.params.split(";") if item)
    return (*own.items(), *((name, value) for name, _, value in params if name not in own))


def _blocks(config: str, rows: Sequence[RunRecord]) -> list[PlannerBlock]:
    """The blocks of configuration ``config``'s runs ``rows``: one per distinct ``_planner_settings``, in order of first appearance.

    Runs that overran recorded no parameters (their process took them along), so they join the first
    block of runs that did, or make one block of their own when none did.
    """
    by_settings: dict[tuple[tuple[str, str], ...], list[RunRecord]] = {}
    for record in rows:
        if not record.overran:
            by_settings.setdefault(_planner_settings(record), []).append(record)
    overran = [record for record in rows if record.overran]
    if overran:
        first = next(iter(by_settings), _planner_settings(overran[0]))
        by_settings.setdefault(first, []).extend(overran)
    return [
        PlannerBlock(
            name=f"geometric_{config}",
            settings=settings,
            runs=tuple(tuple(get(r) for _, _, get in RUN_PROPERTIES) for r in group),
            progress=tuple(r.progress for r in group) if any(r.optimizing for r in group) else None,
        )
        for settings, group in by_settings.items()
    ]


def group_experiments(records: Sequence[RunRecord]) -> list[Experiment]:
    """One ``Experiment`` per scenario, planners in order of first appearance."""
    by_scenario: dict[str, dict[str, list[RunRecord]]] = {}
    for record in records:
        by_scenario.setdefault(record.scenario, {}).setdefault(record.config, []).append(record)
    host = socket.gethostname() or "UNKNOWN"
    date = datetime.now(timezone.utc).replace(microsecond=0).isoformat()
    cpuinfo = f"{platform.machine()} {platform.processor() or 'unknown CPU'}, {os.cpu_count()} logical cores\n"
    experiments = []
    for scenario, configs in by_scenario.items():
        rows = [r for group in configs.values() for r in group]
        experiments.append(
            Experiment(
                name=experiment_name(scenario),
                host=host,
                date=date,
                setup=f"motionlab bench: scenario '{scenario}', disk fleet, exact edge checks\n",
                cpuinfo=cpuinfo,
                seed=min(r.seed for r in rows),
                time_limit_s=max(r.time_limit_s for r in rows),
                run_count=max(len(group) for group in configs.values()),
                total_time_s=sum(r.worker_time_s for r in rows),
                planners=tuple(block for config, group in configs.items() for block in _blocks(config, group)),
            )
        )
    return experiments
