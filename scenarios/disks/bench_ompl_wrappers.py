"""Benchmark: what Boost.Python wrappers on Python-built OMPL objects cost the planners.

Python-constructed OMPL objects are wrapper subclasses: every virtual call on
them first looks up a Python override. Two places where that matters, each
measured on the same seeds in fresh processes (OMPL seeds once per process):

1. ``subspaces``: RRT on ``big_circle`` with the R^2 subspaces built from
   Python versus taken from C++-built ``SE2StateSpace``s (what
   ``motionlab.planning.ompl.spaces`` does). Nearest-neighbour queries call ``distance``
   hundreds of times per iteration. With a seed both runs make the same
   search, so the edge-check counts must match and the times compare directly.
2. ``objective``: LazyPRM* on ``narrow_passage`` with OMPL's own C++
   path-length objective (what ``plan`` does) versus a
   ``PathLengthOptimizationObjective`` set from Python; its graph searches
   make thousands of cost calls.

Usage::

    python -m motionlab.scenarios.disks.bench_ompl_wrappers [--seeds 5] [--time 5]
"""

from __future__ import annotations

import argparse
import multiprocessing
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor

from motionlab.planning.ompl import ob, spaces
from motionlab.planning.ompl.options import PlanOptions
from motionlab.planning.ompl.planners import planner_spec
from motionlab.planning.ompl.solve import _monitors, _seed_ompl_once, _Setup, _with_monitors
from motionlab.planning.ompl.timed_solve import timed_solve
from motionlab.scenarios.disks.builtin import builtin_scenario
from motionlab.scenarios.problems.plan import plan
from motionlab.scenarios.problems.robot_kinds import cspace_for


def _rrt_with_subspaces(built_in: str, seed: int, time_limit: float) -> tuple[bool, float, int]:
    if built_in == "python":
        spaces._cpp_owned_plane = lambda: ob.RealVectorStateSpace(2)
    result = plan(builtin_scenario("big_circle"), "rrt", time_limit, seed=seed)
    return result.solved, result.total_time_s, result.edge_checks


def _lazyprmstar_with_objective(built_in: str, seed: int, time_limit: float) -> tuple[bool, float, int]:
    # The steps of ``solve`` (seed, set up, first-solution monitors, one timed call), with the objective swapped in between.
    scenario = builtin_scenario("narrow_passage")
    spec = planner_spec("lazyprmstar")
    options = PlanOptions(stop_at_first_solution=True)
    _seed_ompl_once(seed)
    setup = _Setup(cspace_for(scenario), scenario.start, scenario.goal, spec, options, seed, {})
    if built_in == "python":
        setup.pdef.setOptimizationObjective(ob.PathLengthOptimizationObjective(setup.si))
        setup.planner = spec.create(setup.si, {})  # a planner reads the objective in its setup()
        setup.planner.setProblemDefinition(setup.pdef)
        setup.planner.setup()
    connectivity, watch = _monitors(setup, options, time.perf_counter())
    solved = timed_solve(setup.planner, setup.pdef, setup.stopper, time_limit, True, options.progress_interval)
    setup.stopper.reraise()
    record = _with_monitors(solved, connectivity, watch, setup.stops_at_first)
    first = record.first[0] if record.first else time_limit
    return record.first is not None, first, setup.checks.edge_checks


EXPERIMENTS = {"subspaces": _rrt_with_subspaces, "objective": _lazyprmstar_with_objective}


def _run(job: tuple[str, str, int, float]) -> tuple[str, str, bool, float, int]:
    experiment, built_in, seed, time_limit = job
    return (experiment, built_in, *EXPERIMENTS[experiment](built_in, seed, time_limit))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--time", type=float, default=5.0, help="budget per run (s)")
    parser.add_argument("--jobs", type=int, default=1, help="parallel runs (1 keeps timings clean)")
    args = parser.parse_args(argv)
    jobs = [(e, b, seed, args.time) for e in EXPERIMENTS for seed in range(1, args.seeds + 1) for b in ("python", "cpp")]
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(args.jobs, mp_context=context, max_tasks_per_child=1) as pool:
        rows = list(pool.map(_run, jobs))
    for experiment in EXPERIMENTS:
        print(f"{experiment}:")
        for built_in in ("python", "cpp"):
            picked = [r for r in rows if r[0] == experiment and r[1] == built_in]
            solved = sum(r[2] for r in picked)
            print(
                f"  built in {built_in:<6}: solved {solved}/{len(picked)}, median time {statistics.median(r[3] for r in picked):6.3f} s, "
                f"edge checks per run {[r[4] for r in picked]}"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
