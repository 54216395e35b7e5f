"""Running a pure-Python planner (``planners.PythonPlanner``) under motionlab's budget, checks and verification.

A Python planner gets a ``PlanningProblem``: the start and goal
configurations, the seeded random generator, the C-space's hooks (each
state and edge check counted), and ``done()``, which turns true when the
time or check budget is spent. It returns a (k, d) path or None. ``solve``
then verifies the path exactly, like any OMPL planner's, and it is solved
only if it passes and runs from the start to a goal.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import numpy as np

from motionlab.geometry.errors import PlanningError
from motionlab.geometry.types import Array
from motionlab.planning.cspace.protocol import FullCSpace

logger = logging.getLogger(__name__)

GOAL_TOLERANCE = 1e-9
"""How close (per coordinate) a path's last configuration must be to a goal configuration."""


@dataclass
class PlanningProblem:
    """What a Python planner plans with.

    Attributes
    ----------
    cspace
        The C-space (all ``FullCSpace`` members); prefer the counted hooks below.
    start
        (d,) start configuration.
    goals
        (k, d) goal configurations; reaching any of them solves the problem.
    rng
        The seeded generator to draw every random number from.
    time_limit
        The budget (s); ``done()`` says when it is spent.
    check_budget
        Most collision checks (states plus edges), or None.
    """

    cspace: FullCSpace
    start: Array
    goals: Array
    rng: np.random.Generator
    time_limit: float
    check_budget: int | None = None
    state_checks: int = 0
    edge_checks: int = 0
    _clock: float = field(default_factory=time.perf_counter)

    def is_valid(self, q: Array) -> bool:
        """The C-space's ``is_valid``, counted."""
        self.state_checks += 1
        return bool(self.cspace.is_valid(np.asarray(q, dtype=float)))

    def is_motion_valid(self, a: Array, b: Array) -> bool:
        """The C-space's ``is_motion_valid``, counted."""
        self.edge_checks += 1
        return bool(self.cspace.is_motion_valid(np.asarray(a, dtype=float), np.asarray(b, dtype=float)))

    def sample(self) -> Array:
        """One configuration uniform in the C-space's sampling region (``sample``), valid or not."""
        return np.asarray(self.cspace.sample(self.rng), dtype=float)

    def sample_free(self, count: int) -> Array:
        """Exactly ``count`` collision-free configurations (``sample_free``)."""
        return self.cspace.sample_free(self.rng, count)

    def distance(self, a: Array, b: Array) -> float:
        """The planning metric (the one OMPL plans with)."""
        return float(self.cspace.distance(a, b))

    def interpolate(self, a: Array, b: Array, t: float) -> Array:
        """The configuration at fraction ``t`` of the edge a -> b."""
        return np.asarray(self.cspace.interpolate(a, b, t), dtype=float)

    def is_goal(self, q: Array) -> bool:
        """Whether ``q`` is one of the goal configurations (to ``GOAL_TOLERANCE``)."""
        return bool(np.any(np.all(np.abs(self.goals - np.asarray(q, dtype=float)) <= GOAL_TOLERANCE, axis=1)))

    def elapsed(self) -> float:
        """Seconds since the clock started."""
        return time.perf_counter() - self._clock

    def done(self) -> bool:
        """Whether the time or check budget is spent."""
        spent = self.check_budget is not None and self.state_checks + self.edge_checks >= self.check_budget
        return spent or self.elapsed() >= self.time_limit


LATE_S = 0.05
"""A Python planner's path returned more than this past its budget (s) does not count, as for Klampt's planners."""


def run_python_planner(planner: object, problem: PlanningProblem, name: str) -> tuple[Array | None, float]:
    """Run ``planner.solve(problem)``; returns its path as a (k, d) array (or None) and the seconds it took.

    A path returned more than ``LATE_S`` after the budget is None, with a warning: like Klampt's
    planners, a Python planner cannot be interrupted, and a late path would skew a benchmark.

    Raises
    ------
    PlanningError
        If the planner returns something that is not a (k, d) array of numbers.
    """
    problem._clock = time.perf_counter()
    path = planner.solve(problem)  # type: ignore[attr-defined]
    took = problem.elapsed()
    if path is None:
        return None, took
    d = problem.cspace.dimension
    try:
        array = np.asarray(path, dtype=float)
    except (TypeError, ValueError):
        raise PlanningError(f"{name} returned {type(path).__name__}, not a (k, {d}) path") from None
    if array.ndim != 2 or array.shape[1] != d:
        raise PlanningError(f"{name} returned an array of shape {array.shape}, not a (k, {d}) path")
    if took > problem.time_limit + LATE_S:
        logger.warning("%s: returned its path %.3f s after its %.3g s budget; not counted as solved", name, took - problem.time_limit, problem.time_limit)
        return None, took
    return (array if len(array) else None), took
