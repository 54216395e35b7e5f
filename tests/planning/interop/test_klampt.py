"""Klampt both ways. Oracles: motionlab's exact disk checks, python-fcl at dense samples, and Klampt's own feasible."""

from __future__ import annotations

import time

import numpy as np
import pytest

from klampt.plan.cspace import CSpace, MotionPlan  # the `peers` extra; make test installs it

from motionlab import PlanOptions, plan
from motionlab.geometry.errors import InputError
from motionlab.planning.interop.klampt import KLAMPT_PLANNERS, from_klampt, klampt_solve, to_klampt
from motionlab.scenarios.disks.builtin import RADII, builtin_scenario
from motionlab.scenarios.problems.robot_kinds import cspace_for
from tests.planning.ompl.test_plan import verify_with_fcl


class CourseDisks(CSpace):
    """The course's pattern: four disks in the unit square around a central disk, in pure Python, no visible()."""

    def __init__(self) -> None:
        super().__init__()
        self.radii = RADII
        self.setBounds([(r, 1.0 - r) for r in RADII for _ in range(2)])
        self.eps = 0.002

    def feasible(self, q: list[float]) -> bool:
        centres = np.asarray(q).reshape(4, 2)
        if any(np.hypot(*(c - 0.5)) < 0.25 + r for c, r in zip(centres, self.radii)):
            return False
        for i in range(4):
            for j in range(i + 1, 4):
                if np.hypot(*(centres[i] - centres[j])) < self.radii[i] + self.radii[j]:
                    return False
        return all(self.bound[k][0] <= x <= self.bound[k][1] for k, x in enumerate(q))


def test_a_course_style_klampt_cspace_plans_with_ompl_through_motionlab() -> None:
    scenario = builtin_scenario("big_circle")  # the same disks, circle and corners
    space = from_klampt(CourseDisks())
    result = plan(space, "rrtconnect", 30.0, start=scenario.start, goal=scenario.goal)
    assert result.solved and result.verified
    exact = cspace_for(scenario)
    assert all(exact.is_motion_valid(a, b) for a, b in zip(result.path[:-1], result.path[1:]))
    verify_with_fcl(scenario, result.path)


def test_a_users_visible_is_the_edge_check_when_given() -> None:
    class WithVisible(CourseDisks):
        calls = 0

        def visible(self, a: list[float], b: list[float]) -> bool:
            type(self).calls += 1
            return all(self.feasible(np.asarray(a) + t * (np.asarray(b) - np.asarray(a))) for t in np.linspace(0, 1, 50))

    space = from_klampt(WithVisible())
    scenario = builtin_scenario("big_circle")
    assert space.is_motion_valid(scenario.start, scenario.start)
    assert WithVisible.calls == 1


def test_a_motionlab_scenario_plans_with_klampts_own_motion_plan() -> None:
    scenario = builtin_scenario("narrow_passage")
    cspace = cspace_for(scenario)
    space = to_klampt(cspace, np.random.default_rng(4))
    MotionPlan.setOptions(type="rrt", bidirectional=1, shortcut=0, restart=0)
    motion_plan = MotionPlan(space)
    try:
        motion_plan.setEndpoints(scenario.start.tolist(), scenario.goal.tolist())
        path = []
        for _ in range(2000):
            motion_plan.planMore(20)
            path = motion_plan.getPath()
            if path:
                break
    finally:
        motion_plan.close()
        space.close()
    assert path, "Klampt found no path"
    path = np.asarray(path)
    np.testing.assert_allclose(path[0], scenario.start)
    np.testing.assert_allclose(path[-1], scenario.goal)
    verify_with_fcl(scenario, path)
    assert space.counts.edge_checks > 0  # Klampt called motionlab's exact edge check


@pytest.mark.parametrize("planner", sorted(KLAMPT_PLANNERS))
def test_every_klampt_planner_returns_a_verified_path_under_motionlabs_budget(planner: str) -> None:
    scenario = builtin_scenario("empty")
    result = klampt_solve(cspace_for(scenario), scenario.start, scenario.goal, planner, 3.0, seed=2, name="empty")
    assert result.solved and result.verified and result.planner == planner
    np.testing.assert_allclose(result.path[0], scenario.start)
    np.testing.assert_allclose(result.path[-1], scenario.goal)
    verify_with_fcl(scenario, result.path)
    assert result.time_to_first_solution_s <= result.total_time_s
    assert result.optimizing == KLAMPT_PLANNERS[planner].optimizing


def test_stop_at_first_ends_klampts_optimizing_planners_at_their_first_path() -> None:
    scenario = builtin_scenario("empty")
    result = klampt_solve(cspace_for(scenario), scenario.start, scenario.goal, "klampt:lazyprm*", 3.0, seed=2, stop_at_first=True)
    assert result.solved and not result.optimizing
    assert len(result.progress) == 1 and result.progress[0][0] == result.time_to_first_solution_s


def test_klampt_finds_nothing_where_nothing_exists() -> None:
    scenario = builtin_scenario("barrier")
    result = klampt_solve(cspace_for(scenario), scenario.start, scenario.goal, "klampt:rrt", 1.0, seed=1)
    assert not result.solved and result.path.shape == (0, 8)


def test_bad_klampt_inputs_are_named() -> None:
    scenario = builtin_scenario("empty")
    with pytest.raises(InputError, match="planner: unknown Klampt planner 'klampt:sbl'"):
        klampt_solve(cspace_for(scenario), scenario.start, scenario.goal, "klampt:sbl", 1.0)
    with pytest.raises(InputError, match="space: object has no feasible"):
        from_klampt(object())  # type: ignore[arg-type]

    class NoBounds(CSpace):
        def feasible(self, q: list[float]) -> bool:
            return True

    space = NoBounds()
    space.bound = "everywhere"
    with pytest.raises(InputError, match="space.bound: expected a list of \\(low, high\\) pairs"):
        from_klampt(space)


def test_a_klampt_path_that_appears_after_the_budget_is_not_counted() -> None:
    class SlowOpenSquare(CourseDisks):
        """Every configuration and edge free, as if the disks never met, but each edge check takes 50 ms."""

        def feasible(self, q: list[float]) -> bool:
            return True

        def visible(self, a: list[float], b: list[float]) -> bool:
            time.sleep(0.05)
            return True

    scenario = builtin_scenario("empty")
    result = klampt_solve(from_klampt(SlowOpenSquare()), scenario.start, scenario.goal, "klampt:rrt", time_limit=0.01)
    assert result.total_time_s > 0.01  # the first Klampt iteration alone outlasts the budget
    assert not result.solved and len(result.path) == 0 and np.isnan(result.time_to_first_solution_s)


class OpenSquare(CSpace):
    """Every configuration of the unit square free; its edge-check step ``eps`` as given."""

    def __init__(self, eps: object) -> None:
        super().__init__()
        self.setBounds([(0.0, 1.0), (0.0, 1.0)])
        self.eps = eps

    def feasible(self, q: list[float]) -> bool:
        return True


@pytest.mark.parametrize(
    ("eps", "message"),
    [
        ("a", r"^space.eps: expected a positive edge-check resolution, got 'a'$"),  # float()'s own ValueError before
        (True, r"^space.eps: expected a positive edge-check resolution, got True$"),
        (0.0, r"^space.eps: expected a positive edge-check resolution, got 0.0$"),
        # an edge across the unit square (diagonal sqrt 2) at 1e-12 is 1.4e12 feasible() calls: a hang, past any budget
        (1e-12, r"^space.eps: 1e-12 would check up to 1.41e\+12 states on an edge across the bounds \(at most 1,000,000\); use an eps of at least 1.41e-06$"),
    ],
)
def test_an_edge_step_that_is_no_number_or_too_fine_to_finish_is_refused(eps: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        from_klampt(OpenSquare(eps))


def test_the_finest_edge_step_accepted_checks_at_most_a_million_states_per_edge() -> None:
    """Closed form: at the floor eps = sqrt(2) / 1e6, the diagonal edge visits ceil(sqrt 2 / eps) + 1 states."""
    space = from_klampt(OpenSquare(np.sqrt(2.0) / 1e6))
    calls = []
    space.space.feasible = lambda q: calls.append(q) or True
    assert space.is_motion_valid(np.zeros(2), np.ones(2))
    assert len(calls) <= 1_000_001


EMPTY = builtin_scenario("empty")


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda space: to_klampt(space, 3), r"^rng: expected a numpy.random.Generator .*got int$"),  # AttributeError at the first sample() before
        (lambda space: klampt_solve(space, EMPTY.start, EMPTY.goal, "klampt:rrt", 0.2, shortcut="yes"), r"^shortcut: expected True or False, got 'yes'$"),
        (lambda space: klampt_solve(space, EMPTY.start, EMPTY.goal, "klampt:rrt", 0.2, stop_at_first="no"), r"^stop_at_first: expected True or False, got 'no'$"),
        (lambda space: klampt_solve(space, EMPTY.start, EMPTY.goal, "klampt:rrt", 0.2, name=3), r"^name: expected a string, got 3$"),
    ],
)
def test_klampt_solve_and_to_klampt_refuse_what_plan_refuses(call, message: str) -> None:
    """A truthy string was read as shortcut=True (plan() refuses it), and an int rng failed deep inside Klampt's sampling."""
    with pytest.raises(InputError, match=message):
        call(cspace_for(EMPTY))
