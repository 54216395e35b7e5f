"""An optimizing planner's best cost, read between its iterations from motionlab's sampler.

LazyPRM* publishes its best solution cost as the progress property
``"best cost REAL"`` the moment it finds a path, but adds the path to the
problem definition only when ``solve`` returns. The sampler is called once
per LazyPRM* iteration on the planning thread, so reading the property there
gives the exact time of the first solution, the cost over time, and a way to
stop at the first solution with OMPL's own C++ objective (a Python-built one
would slow every cost comparison of its graph search). PRM*'s property stays
NaN in OMPL 1.7.0; its first solution is timed by ``first_connection``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

from motionlab.planning.ompl import ob
from motionlab.planning.ompl.termination import Stopper, StopReason

BEST_COST = "best cost REAL"


class BestCostWatch:
    """Samples a planner's "best cost" property every ``interval`` seconds (and at its first finite value).

    Parameters
    ----------
    best_cost
        Reads the property (returns NaN or inf while there is no solution).
    clock_start
        ``time.perf_counter()`` value that sample times are measured from (s).
    interval
        Seconds between samples after the first solution.
    stop_at_first
        Stop the solve (``stopper``) as soon as the first solution appears.
    stopper
        The solve's stopper.
    """

    def __init__(self, best_cost: Callable[[], float], clock_start: float, interval: float, stop_at_first: bool, stopper: Stopper) -> None:
        self._best_cost, self._clock_start, self._interval = best_cost, clock_start, interval
        self._stop_at_first, self._stopper = stop_at_first, stopper
        self._next = 0.0
        self.samples: list[tuple[float, float]] = []
        """(time s, best cost) samples, costs non-increasing."""

    @classmethod
    def of(cls, planner: ob.Planner, clock_start: float, interval: float, stop_at_first: bool, stopper: Stopper) -> BestCostWatch | None:
        """A watch on ``planner``'s best-cost property, or None if it has none."""
        properties = planner.getPlannerProgressProperties()
        if BEST_COST not in properties:
            return None
        read = properties[BEST_COST]
        return cls(lambda: float(read()), clock_start, interval, stop_at_first, stopper)

    def observe(self) -> None:
        """Read the best cost if a sample is due; stop the solve at the first solution when asked to."""
        t = time.perf_counter() - self._clock_start
        if self.samples and t < self._next:
            return
        cost = self._best_cost()
        if not math.isfinite(cost):
            return
        if not self.samples or cost <= self.samples[-1][1]:
            self.samples.append((t, cost))
        self._next = t + self._interval
        if self._stop_at_first:
            self._stopper.stop(StopReason.FIRST_SOLUTION)
