"""Ending a solve from inside OMPL's callbacks, with termination conditions that never call Python.

OMPL evaluates a planner's termination condition (PTC) every iteration, and
PRM-family planners evaluate it in their solution thread too. A PTC built
from a Python function costs a Python call each time and, in that thread,
has to take the GIL from the planning thread first. So the clock is OMPL's
own C++ ``timedPlannerTerminationCondition``, and whatever must stop a solve
early, a callback that raised or a spent check budget, calls the PTC's
``terminate()`` from the callback, which runs on the planning thread.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from enum import Enum

from motionlab.planning.ompl import ob


class StopReason(Enum):
    """Why a solve was stopped before its clock ran out."""

    ERROR = "a callback raised"
    CHECK_BUDGET = "the check budget is spent"
    FIRST_SOLUTION = "a first solution exists and the planner should stop there"


class Stopper:
    """Ends the running solve early: records the first callback error, counts the check budget.

    Attributes
    ----------
    error
        The first exception raised inside a callback, or None.
    check_budget
        Collision checks (states plus edges) the solve may make, or None for no limit.
    reason
        Why the solve was stopped early, or None while it runs on its clock.
    """

    def __init__(self, check_budget: int | None = None) -> None:
        self.error: BaseException | None = None
        self.check_budget = check_budget
        self.reason: StopReason | None = None
        self._ptc: ob.PlannerTerminationCondition | None = None

    @property
    def stopped(self) -> bool:
        """Whether the solve must end for good: a callback error or a spent budget."""
        return self.reason in (StopReason.ERROR, StopReason.CHECK_BUDGET)

    def timed(self, seconds: float) -> ob.PlannerTerminationCondition:
        """A C++ PTC that fires after ``seconds``, or at once when the solve was stopped for good.

        A stop for ``FIRST_SOLUTION`` only ends the call it happened in.
        """
        if self.reason is StopReason.FIRST_SOLUTION:
            self.reason = None
        self._ptc = ob.timedPlannerTerminationCondition(max(0.0, seconds))
        if self.stopped:
            self._ptc.terminate()
        return self._ptc

    @property
    def expired(self) -> bool:
        """Whether the running solve's termination condition has fired (its clock ran out, or it was stopped)."""
        return self._ptc is not None and bool(self._ptc())

    def solve_ended(self) -> None:
        """Forget the finished solve's termination condition, so checks made after it (a shortcut step) are not cut short."""
        self._ptc = None

    def stop(self, reason: StopReason) -> None:
        """End the running solve at the planner's next termination check."""
        if not self.stopped:
            self.reason = reason
        if self._ptc is not None:
            self._ptc.terminate()

    def fail(self, error: BaseException) -> None:
        """Record ``error`` (the first one wins) and stop for good."""
        if self.error is None:
            self.error = error
        self.stop(StopReason.ERROR)

    @contextmanager
    def budget_paused(self) -> Iterator[None]:
        """Checks made inside (the set-up's warm-up, before the clock) spend none of the check budget."""
        budget, self.check_budget = self.check_budget, None
        try:
            yield
        finally:
            self.check_budget = budget

    def spend(self, checks_made: int) -> None:
        """Stop for good once ``checks_made`` reaches the check budget."""
        if self.check_budget is not None and checks_made >= self.check_budget:
            self.stop(StopReason.CHECK_BUDGET)

    def reraise(self) -> None:
        """Raise the recorded callback error, if any, in the caller's frame."""
        if self.error is not None:
            raise self.error
