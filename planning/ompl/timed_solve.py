"""Run an OMPL planner against a time budget and record when solutions appear.

Feasible planners get one ``solve`` call that ends at their first solution.
Optimizing planners are solved in consecutive slices (OMPL's PRM-family and
LazyPRM planners keep their roadmap between ``solve`` calls): after each slice
the best solution cost is read from the problem definition, giving the cost
over time and the first-solution time to within one slice. Where the planner
exposes a finite "best cost" progress property it is also polled inside the
slice, which pins the first solution down more finely. PRM*'s property stays
NaN in OMPL 1.7.0, so slices are what make its first solution observable.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

from motionlab.planning.ompl import ob
from motionlab.planning.ompl.adapters import CallbackErrorTrap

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
        (time s, cost) of the first solution, or None.
    samples
        (time s, best cost) samples taken during the solve.
    """

    solved: bool
    total_s: float
    first: tuple[float, float] | None
    samples: tuple[tuple[float, float], ...]


class _Monitor:
    """A termination condition: slice deadline, callback errors, and best-cost polling."""

    def __init__(self, planner: ob.Planner, trap: CallbackErrorTrap, interval: float) -> None:
        props = planner.getPlannerProgressProperties()
        self._best_cost = props["best cost REAL"] if "best cost REAL" in props else None
        self._trap, self._interval = trap, interval
        self.start = time.perf_counter()
        self.deadline = 0.0
        self.samples: list[tuple[float, float]] = []
        self._next_poll = 0.0

    def elapsed(self) -> float:
        return time.perf_counter() - self.start

    def record(self, t: float, cost: float) -> None:
        if math.isfinite(cost) and (not self.samples or cost <= self.samples[-1][1]):
            self.samples.append((t, cost))

    def __call__(self) -> bool:
        t = self.elapsed()
        if self._best_cost is not None and t >= self._next_poll:
            self._next_poll = t + self._interval
            self.record(t, float(self._best_cost()))
        return self._trap.tripped or t >= self.deadline


def timed_solve(
    planner: ob.Planner,
    pdef: ob.ProblemDefinition,
    optimizing: bool,
    time_limit: float,
    interval: float,
    trap: CallbackErrorTrap,
    stop_at_first_solution: bool = False,
) -> SolveRecord:
    """Solve within ``time_limit`` seconds; sample the best cost every ``interval`` seconds.

    ``stop_at_first_solution`` ends an optimizing planner after the slice in
    which its first solution appears (feasible planners always stop there).
    """
    monitor = _Monitor(planner, trap, interval)
    ptc = ob.PlannerTerminationCondition(ob.PlannerTerminationConditionFn(monitor))
    if not optimizing:
        monitor.deadline = time_limit
        solved = bool(planner.solve(ptc))
        total = monitor.elapsed()
        path = pdef.getSolutionPath() if solved else None
        first = (total, path.length()) if path is not None else None
        return SolveRecord(solved, total, first, () if first is None else (first,))
    solved, slice_s = False, FIRST_SLICE_S
    while not trap.tripped and monitor.elapsed() < time_limit:
        monitor.deadline = min(time_limit, monitor.elapsed() + slice_s)
        solved = bool(planner.solve(ptc)) or solved
        best = pdef.getSolutionPath() if pdef.hasExactSolution() else None
        if best is not None:
            monitor.record(monitor.elapsed(), best.length())
            if stop_at_first_solution:
                break
        slice_s = min(2.0 * slice_s, interval)
    samples = tuple(monitor.samples)
    return SolveRecord(solved, monitor.elapsed(), samples[0] if samples else None, samples)
