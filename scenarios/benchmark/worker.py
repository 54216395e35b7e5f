"""One seeded benchmark run, executed in a process that runs nothing else.

OMPL's seed only takes effect before the first sampler exists in a process
(see ``motionlab.planning.solve``), so every run needs a fresh process. ``execute`` is
what a pool worker calls; ``python -m motionlab.scenarios.benchmark.worker`` runs one
spec read as JSON from stdin and writes the record as JSON to stdout (the
Dask back end uses this).

``warm_up`` loads the compiled collision kernels without creating any OMPL
sampler or planner, so a process forked after it can still be seeded.
"""

from __future__ import annotations

import json
import logging
import resource
import sys
import time
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from motionlab.geometry.shapes import ConvexPolygon, Disk, Pose2, Rectangle
from motionlab.planning.cspace import cspace_for
from motionlab.planning.solve import plan
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet
from motionlab.scenarios.benchmark.runs import RunSpec, spec_from_json
from motionlab.scenarios.problems.json_format import scenario_from_json

logger = logging.getLogger(__name__)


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


_STATUS_FILE = Path("/proc/self/status")
_CLEAR_REFS = Path("/proc/self/clear_refs")


def _reset_peak_rss() -> None:
    # Linux >= 4.0: writing 5 resets the VmHWM high-water mark to the current RSS.
    try:
        _CLEAR_REFS.write_text("5")
    except OSError:
        logger.debug("cannot reset the peak RSS; peak_rss_mb includes process start-up")


def _rss_mb(field: str) -> float:
    """``VmHWM`` (peak) or ``VmRSS`` (current) in MB; ``ru_maxrss`` where /proc is missing."""
    try:
        for line in _STATUS_FILE.read_text().splitlines():
            if line.startswith(field + ":"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def execute(spec: RunSpec) -> RunRecord:
    """Run ``spec`` in this process; call it at most once per process (OMPL seeding).

    The peak-memory high-water mark is reset first where Linux allows it, so
    ``peak_rss_mb`` covers this run only.
    """
    t0 = time.perf_counter()
    _reset_peak_rss()
    start_mb = _rss_mb("VmRSS")
    result = plan(scenario_from_json(spec.scenario_json), spec.config.planner, spec.time_limit, spec.seed, spec.config.shortcut)
    peak_mb = _rss_mb("VmHWM")
    return RunRecord(
        key=spec.key,
        scenario=spec.scenario,
        config=spec.config.name,
        planner=spec.config.planner,
        shortcut=spec.config.shortcut,
        seed=spec.seed,
        time_limit_s=spec.time_limit,
        solved=result.solved,
        exact=result.exact,
        status=_status(result.solved, result.exact),
        time_to_first_solution_s=result.time_to_first_solution_s,
        total_time_s=result.total_time_s,
        simplify_time_s=result.simplify_time_s,
        first_solution_cost=result.first_solution_cost,
        final_cost=result.final_cost,
        raw_length=result.raw_length,
        length=result.length,
        smoothness_rad=result.smoothness_rad,
        min_clearance=result.min_clearance,
        waypoints=len(result.path),
        roadmap_vertices=result.roadmap_vertices,
        roadmap_edges=result.roadmap_edges,
        state_checks=result.state_checks,
        edge_checks=result.edge_checks,
        sampled_states=result.sampled_states,
        peak_rss_mb=peak_mb,
        run_memory_mb=max(0.0, peak_mb - start_mb),
        worker_time_s=time.perf_counter() - t0,
        progress=tuple(result.progress),
        path=tuple(tuple(row) for row in result.path.tolist()),
    )


def warm_up() -> None:
    """Load every compiled kernel a run uses, without touching OMPL's random generators."""
    scenario = Scenario(
        "warm_up",
        Rectangle(0.0, 0.0, 1.0, 1.0),
        DiskFleet(np.array([0.05, 0.05])),
        (Disk(0.1, Pose2(0.5, 0.5)), ConvexPolygon(np.array([[0.7, 0.1], [0.9, 0.1], [0.8, 0.3]]))),
        ("circle", "wedge"),
        np.array([0.1, 0.1, 0.1, 0.9]),
        np.array([0.9, 0.9, 0.9, 0.5]),
    )
    cspace = cspace_for(scenario)
    path = np.array([scenario.start, [0.2, 0.8, 0.3, 0.7], scenario.goal])
    cspace.is_valid(path[1])
    cspace.is_motion_valid(path[0], path[1])
    cspace.path_length(path)
    cspace.path_clearance(path)
    cspace.path_turning(path)
    cspace.sample_free(np.random.default_rng(0), 4)


def main() -> int:
    """Read one spec as JSON from stdin, run it, print its record as JSON."""
    spec = spec_from_json(json.load(sys.stdin))
    warm_up()
    json.dump(execute(spec).to_json(), sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
