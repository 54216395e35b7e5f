"""One seeded benchmark run, executed in a process that runs nothing else.

OMPL's seed only takes effect before the first sampler exists in a process
(see ``motionlab.planning.ompl.solve``), so every run needs a fresh process. ``execute`` is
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
from pathlib import Path

import numpy as np

from motionlab.geometry.shapes import ConvexPolygon, Disk, Pose2, Rectangle
from motionlab.scenarios.problems.robot_kinds import cspace_for
from motionlab.scenarios.problems.plan import plan, scenario_cspace
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet
from motionlab.scenarios.benchmark.record import RunRecord, run_record
from motionlab.scenarios.benchmark.runs import RunSpec, spec_from_json
from motionlab.scenarios.problems.json_format import scenario_from_json

logger = logging.getLogger(__name__)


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
    config = spec.config
    scenario = scenario_from_json(spec.scenario_json)
    if config.is_klampt:
        from motionlab.planning.interop.klampt import klampt_solve

        result = klampt_solve(
            scenario_cspace(scenario), scenario.start, scenario.goal, config.planner, spec.time_limit, spec.seed, config.shortcut, scenario.name,
            stop_at_first=config.options().stop_at_first_solution,
        )
    else:
        result = plan(scenario, config.planner, spec.time_limit, spec.seed, config.shortcut, config.options(), dict(config.params))
    peak_mb = _rss_mb("VmHWM")
    return run_record(spec, result, peak_mb, max(0.0, peak_mb - start_mb), time.perf_counter() - t0)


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
