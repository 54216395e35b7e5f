"""An optimizing planner's best cost over time: read between its iterations, or reported by the planner.

LazyPRM* publishes its best solution cost as the progress property
``"best cost REAL"`` the moment it finds a path, but adds the path to the
problem definition only when ``solve`` returns. The sampler is called once
per LazyPRM* iteration on the planning thread, so reading the property there
gives the exact time of the first solution, the cost over time, and a way to
stop at the first solution with OMPL's own C++ objective (a Python-built one
would slow every cost comparison of its graph search). PRM*'s property stays
NaN in OMPL 1.7.0; its first solution is timed by ``first_connection``.

The informed-tree planners (BIT*, ABIT*, AIT*, EIT*) name the property
``"best cost DOUBLE"`` (``planners.BEST_COST_PROPERTIES``), and they, like
RRT* and its informed variants, draw from their own samplers, so they are
watched through OMPL's intermediate-solution callback instead: the planner
calls it with each better path, rarely enough that a Python call costs
nothing measurable.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

from motionlab.planning.ompl import ob
from motionlab.planning.ompl.planners import BEST_COST_PROPERTIES
from motionlab.planning.ompl.termination import Stopper, StopReason



class BestCostWatch:
    """An optimizing planner's best cost over time, from its progress property and the solutions it reports.

    Two sources feed it. ``observe``, called after each of motionlab's
    samples, reads the planner's best-cost property every ``interval``
    seconds (and at its first finite value). ``solution_reported`` is OMPL's
    intermediate-solution callback, which RRT*, BIT*, AIT* and EIT* call
    with each better path they find, at the moment they find it, also when
    they draw from their own samplers.

    Parameters
    ----------
    best_cost
        Reads the property (returns NaN or inf while there is no solution), or None if the planner has none.
    clock_start
        ``time.perf_counter()`` value that sample times are measured from (s).
    interval
        Seconds between samples after the first solution.
    stop_at_first
        Stop the solve (``stopper``) as soon as the first solution appears.
    stopper
        The solve's stopper.
    """

    def __init__(
        self, best_cost: Callable[[], float] | None, clock_start: float, interval: float, stop_at_first: bool, stopper: Stopper
    ) -> None:
        self._best_cost, self._clock_start, self._interval = best_cost, clock_start, interval
        self._stop_at_first, self._stopper = stop_at_first, stopper
        self._next = 0.0
        self.samples: list[tuple[float, float]] = []
        """(time s, best cost) samples, costs non-increasing."""

    @classmethod
    def of(cls, planner: ob.Planner, clock_start: float, interval: float, stop_at_first: bool, stopper: Stopper) -> BestCostWatch:
        """A watch on ``planner``, reading its best-cost property if it has one."""
        properties = planner.getPlannerProgressProperties()
        name = next((name for name in BEST_COST_PROPERTIES if name in properties), None)
        read = None if name is None else properties[name]
        return cls(None if read is None else lambda: float(read()), clock_start, interval, stop_at_first, stopper)

    @property
    def reads_property(self) -> bool:
        """Whether ``observe`` has a property to read."""
        return self._best_cost is not None

    def observe(self) -> None:
        """Read the best cost if a sample is due; stop the solve at the first solution when asked to."""
        t = time.perf_counter() - self._clock_start
        if self._best_cost is None or (self.samples and t < self._next):
            return
        self._record(t, self._best_cost())

    def solution_reported(self, planner: ob.Planner, states: object, cost: ob.Cost) -> None:
        """OMPL's ``ReportIntermediateSolutionFn``: ``planner`` found a path of ``cost`` through ``states``."""
        try:
            self._record(time.perf_counter() - self._clock_start, float(cost.value()))
        except BaseException as error:  # noqa: BLE001 - must not cross into C++
            self._stopper.fail(error)

    def _record(self, t: float, cost: float) -> None:
        if not math.isfinite(cost):
            return
        if not self.samples or cost <= self.samples[-1][1]:
            self.samples.append((t, cost))
        self._next = t + self._interval
        if self._stop_at_first:
            self._stopper.stop(StopReason.FIRST_SOLUTION)
