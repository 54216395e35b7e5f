"""``RunRecord``: the measured outcome of one benchmark run, one row of results.csv / results.jsonl.

Plain data with no OMPL, so the store, the statistics, the report and the
plots can read results without loading a planner. ``run_record`` builds one
from a run and its ``PlanResult``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from motionlab.planning.result import PlanResult
    from motionlab.scenarios.benchmark.runs import RunSpec


@dataclass(frozen=True)
class RunRecord:
    """The measured outcome of one run: one row of results.csv / results.jsonl.

    Times in seconds, lengths and clearances in workspace units, angles in
    radians, memory in MB. Path metrics are NaN when the run found no path.

    Attributes
    ----------
    key, scenario, config, planner, shortcut, seed, time_limit_s
        The run (see ``RunSpec``).
    solved, exact, status
        Whether a path was returned, whether it reaches the goal, and OMPL's status string.
    time_to_first_solution_s, total_time_s, simplify_time_s
        First solution, the whole solve, and the shortcut step.
    first_solution_cost, final_cost
        Path length at the first solution and when the planner stopped.
    raw_length, length
        Length before and after shortcutting.
    smoothness_rad
        Sum of turning angles along the final path.
    min_clearance
        Exact smallest gap between a disk and an obstacle, wall or other disk along the final path.
    waypoints
        States on the final path.
    roadmap_vertices, roadmap_edges
        Size of the planner's graph.
    state_checks, edge_checks, sampled_states
        Validity-callback calls, edge-callback calls, states drawn by the batch sampler.
    peak_rss_mb
        Peak resident memory of the worker process during the run (Linux ``VmHWM``),
        including the interpreter and libraries, so it depends on the back end.
    run_memory_mb
        ``peak_rss_mb`` minus the resident memory when the run started: what planning added.
    worker_time_s
        Wall time inside the worker for this run: rebuilding the scenario, planning, measuring.
    progress
        (t, best cost) samples of optimizing planners.
    path
        The final path as rows of configurations.
    """

    key: str
    scenario: str
    config: str
    planner: str
    shortcut: bool
    seed: int
    time_limit_s: float
    solved: bool
    exact: bool
    status: str
    time_to_first_solution_s: float
    total_time_s: float
    simplify_time_s: float
    first_solution_cost: float
    final_cost: float
    raw_length: float
    length: float
    smoothness_rad: float
    min_clearance: float
    waypoints: int
    roadmap_vertices: int
    roadmap_edges: int
    state_checks: int
    edge_checks: int
    sampled_states: int
    peak_rss_mb: float
    run_memory_mb: float
    worker_time_s: float
    progress: tuple[tuple[float, float], ...] = ()
    path: tuple[tuple[float, ...], ...] = ()

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict; NaN becomes None."""
        data = asdict(self)
        return {k: (None if isinstance(v, float) and not np.isfinite(v) else v) for k, v in data.items()}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> RunRecord:
        """Inverse of ``to_json``; raises ``KeyError``/``TypeError`` on a malformed row."""
        values: dict[str, Any] = {}
        for f in fields(cls):
            value = data[f.name]
            if f.name in _FLOAT_FIELDS:
                value = float("nan") if value is None else float(value)
            elif f.name == "progress":
                value = tuple((float(t), float(c)) for t, c in value)
            elif f.name == "path":
                value = tuple(tuple(float(x) for x in row) for row in value)
            values[f.name] = value
        return cls(**values)


_FLOAT_FIELDS = frozenset(f.name for f in fields(RunRecord) if f.type in (float, "float"))

SCALAR_FIELDS = tuple(f.name for f in fields(RunRecord) if f.name not in ("progress", "path"))
"""Columns of results.csv (the jsonl rows also carry ``progress`` and ``path``)."""


def _status(solved: bool, exact: bool) -> str:
    if solved:
        return "Exact solution" if exact else "Approximate solution"
    return "Timeout"


_RUN_FIELDS = frozenset({"key", "scenario", "config", "planner", "shortcut", "seed", "time_limit_s"})
"""Fields that come from the run itself (``RunSpec``)."""
_MEASURED_FIELDS = frozenset({"status", "waypoints", "peak_rss_mb", "run_memory_mb", "worker_time_s", "progress", "path"})
"""Fields the worker measures or derives; every other field is copied from the ``PlanResult`` of the same name."""
_RESULT_FIELDS = tuple(f.name for f in fields(RunRecord) if f.name not in _RUN_FIELDS | _MEASURED_FIELDS)


def run_record(spec: RunSpec, result: PlanResult, peak_rss_mb: float, run_memory_mb: float, worker_time_s: float) -> RunRecord:
    """The record of run ``spec`` from its ``PlanResult`` and the worker's measurements (MB, MB, s).

    The planning metrics are the ``PlanResult`` fields of the same names, so a
    metric added to both classes flows through without a line here.
    """
    return RunRecord(
        key=spec.key,
        scenario=spec.scenario,
        config=spec.config.name,
        planner=spec.config.planner,
        shortcut=spec.config.shortcut,
        seed=spec.seed,
        time_limit_s=spec.time_limit,
        status=_status(result.solved, result.exact),
        waypoints=len(result.path),
        peak_rss_mb=peak_rss_mb,
        run_memory_mb=run_memory_mb,
        worker_time_s=worker_time_s,
        progress=tuple(result.progress),
        path=tuple(tuple(row) for row in result.path.tolist()),
        **{name: getattr(result, name) for name in _RESULT_FIELDS},
    )
