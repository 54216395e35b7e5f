"""Run an OMPL planner against its budget and record when solutions appear.

The clock is a C++ termination condition (``termination``), so nothing in
OMPL's loop calls Python except the checks themselves.

- One ``solve`` call serves planners that stop at their first solution
  (resumed on the same roadmap if a stop at the roadmap's first connection,
  ``first_connection``, left the planner without a path):
  the feasible planners, the optimizing ones asked to stop there (their
  objective's cost threshold is then infinite, see ``solve``), and every
  planner under a check budget (slices would make the run depend on timing).
- Optimizing planners that use the whole budget are solved in consecutive
  slices (OMPL's PRM-family and LazyPRM planners keep their roadmap between
  ``solve`` calls): after each slice the best solution cost is read from the
  problem definition, giving the cost over time and, for LazyPRM*, the
  first-solution time to within one slice (5 ms at first, doubling up to the
  sampling interval). PRM-family first solutions are timed exactly by the
  roadmap monitor (``first_connection``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

from motionlab.planning.ompl import ob
from motionlab.planning.ompl.termination import Stopper, StopReason

FIRST_SLICE_S = 0.005
"""Length of the first solve slice of an optimizing planner (s); slices double up to the sampling interval."""


@dataclass(frozen=True)
class SolveRecord:
    """What happened during a timed solve.

    Attributes
    ----------
    solved
        OMPL reported an exact or approximate solution.
    total_s
        Wall-clock time of the whole solve (s).
    first
        (time s, cost) of the first exact solution, or None.
    samples
        (time s, best cost) samples taken during the solve.
    """

    solved: bool
    total_s: float
    first: tuple[float, float] | None
    samples: tuple[tuple[float, float], ...]


def _best_cost(pdef: ob.ProblemDefinition) -> float | None:
    return float(pdef.getSolutionPath().length()) if pdef.hasExactSolution() else None


def timed_solve(
    planner: ob.Planner,
    pdef: ob.ProblemDefinition,
    stopper: Stopper,
    time_limit: float,
    one_call: bool,
    interval: float,
) -> SolveRecord:
    """Solve within ``time_limit`` seconds: in one call when ``one_call``, else in slices sampled every ``interval`` s.

    ``stopper`` can end the solve early (a callback error, a spent check budget).
    """
    try:
        return _timed_solve(planner, pdef, stopper, time_limit, one_call, interval)
    finally:
        stopper.solve_ended()


def _timed_solve(planner: ob.Planner, pdef: ob.ProblemDefinition, stopper: Stopper, time_limit: float, one_call: bool, interval: float) -> SolveRecord:
    start = time.perf_counter()

    def elapsed() -> float:
        return time.perf_counter() - start

    if one_call:
        solved = bool(planner.solve(stopper.timed(time_limit)))
        while stopper.reason is StopReason.FIRST_SOLUTION and not pdef.hasExactSolution() and elapsed() < time_limit:
            solved = bool(planner.solve(stopper.timed(time_limit - elapsed()))) or solved  # resume the same roadmap
        total = elapsed()
        cost = _best_cost(pdef)
        first = None if cost is None else (total, cost)
        return SolveRecord(solved, total, first, () if first is None else (first,))
    samples: list[tuple[float, float]] = []
    solved, slice_s = False, FIRST_SLICE_S
    while not stopper.stopped and elapsed() < time_limit:
        solved = bool(planner.solve(stopper.timed(min(slice_s, time_limit - elapsed())))) or solved
        cost = _best_cost(pdef)
        if cost is not None and math.isfinite(cost) and (not samples or cost <= samples[-1][1]):
            samples.append((elapsed(), cost))
        slice_s = min(2.0 * slice_s, interval)
    return SolveRecord(solved, elapsed(), samples[0] if samples else None, tuple(samples))
