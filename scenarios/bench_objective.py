"""Benchmark: an optimization objective built from Python slows OMPL's graph search.

Python-constructed OMPL objects are Boost.Python wrappers: every virtual call
on them first looks up a Python override. LazyPRM* makes thousands of cost
calls per graph search. This compares, on ``narrow_passage`` in one process,
LazyPRM*'s time to first solution with OMPL's own C++ path-length objective
(what ``plan`` does) and with a ``PathLengthOptimizationObjective`` set from
Python.

Usage::

    python -m scenarios.bench_objective [--runs 5] [--time 5]
"""

from __future__ import annotations

import argparse
import statistics
import sys

from planning._ompl import ob
from planning.cspace import cspace_for
from planning.plan import PlanOptions, _Setup
from planning.planners import planner_spec
from planning.timed_solve import timed_solve
from scenarios.builtin import builtin_scenario


def _solve(planner: str, time_limit: float, python_objective: bool) -> tuple[bool, float, int]:
    scenario = builtin_scenario("narrow_passage")
    spec = planner_spec(planner)
    setup = _Setup(scenario, cspace_for(scenario), spec, PlanOptions(), None)
    if python_objective:
        setup.pdef.setOptimizationObjective(ob.PathLengthOptimizationObjective(setup.si))
        setup.planner = spec.create(setup.si)  # a planner reads the objective in its setup()
        setup.planner.setProblemDefinition(setup.pdef)
        setup.planner.setup()
    record = timed_solve(setup.planner, setup.pdef, spec.optimizing, time_limit, 0.05, setup.trap, stop_at_first_solution=True)
    first = record.first[0] if record.first else float("nan")
    return record.first is not None, first, setup.counters.edge_checks


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--time", type=float, default=5.0, help="LazyPRM* budget per run (s)")
    args = parser.parse_args(argv)

    for python_objective in (False, True):
        runs = [_solve("lazyprmstar", args.time, python_objective) for _ in range(args.runs)]
        times = [t for ok, t, _ in runs if ok]
        label = "objective set from Python" if python_objective else "OMPL's own C++ objective "
        median = statistics.median(times) if times else float("nan")
        print(f"LazyPRM* {label}: solved {len(times)}/{len(runs)} in {args.time:g} s, median first solution {median:.3f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
