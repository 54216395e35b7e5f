"""klampt_solve's inputs and what it does after the budget. Oracles: Klampt's own roadmap listing, motionlab's plan()."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from klampt.plan.cspace import MotionPlan  # the `peers` extra; make test installs it

from motionlab.geometry.errors import InputError
from motionlab.planning.interop.klampt import KLAMPT_PLANNERS, klampt_solve
from motionlab.scenarios.disks.builtin import builtin_scenario
from motionlab.scenarios.problems.robot_kinds import cspace_for


@pytest.mark.parametrize(
    ("start", "goal", "message"),
    [
        (np.full(3, 0.2), None, r"^start: expected an array of shape \(8\), got shape \(3,\)$"),
        (None, np.full(9, 0.2), r"^goal: expected an array of shape \(8\), got shape \(9,\)$"),
        ("0.1 0.1", None, r"^start: expected numbers, got '0.1 0.1'$"),
        (None, np.full(8, np.nan), r"^goal: expected finite numbers, found NaN or inf"),
        (np.full(8, -1.0), None, r"^scenario 'empty': start is invalid: disk 0 at \(-1, -1\) with radius 0.1 leaves the workspace"),
    ],
)
def test_a_bad_start_or_goal_is_one_line_naming_it(start: Any, goal: Any, message: str) -> None:
    scenario = builtin_scenario("empty")
    start = scenario.start if start is None else start
    goal = scenario.goal if goal is None else goal
    with pytest.raises(InputError, match=message):
        klampt_solve(cspace_for(scenario), start, goal, "klampt:rrt", 1.0, name="empty")


def test_a_budget_past_ompls_clock_is_refused_as_plan_refuses_it() -> None:
    scenario = builtin_scenario("empty")
    with pytest.raises(InputError, match="^time_limit: expected a positive number of seconds, at most 1,000,000, got 10000000000.0$"):
        klampt_solve(cspace_for(scenario), scenario.start, scenario.goal, "klampt:rrt", 1e10)


@pytest.mark.parametrize("planner", sorted(KLAMPT_PLANNERS))
def test_the_roadmap_is_counted_without_copying_it_where_klampt_counts_it(planner: str, monkeypatch: pytest.MonkeyPatch) -> None:
    # The oracle: Klampt's own listing of the roadmap, taken just before the plan is closed.
    fetched: list[int] = []
    listed: list[tuple[int, int]] = []
    get_roadmap, close = MotionPlan.getRoadmap, MotionPlan.close

    def counted_get_roadmap(plan: MotionPlan) -> Any:
        fetched.append(1)
        return get_roadmap(plan)

    def close_after_listing(plan: MotionPlan) -> None:
        vertices, edges = get_roadmap(plan)
        listed.append((len(vertices), len(edges)))
        close(plan)

    monkeypatch.setattr(MotionPlan, "getRoadmap", counted_get_roadmap)
    monkeypatch.setattr(MotionPlan, "close", close_after_listing)
    scenario = builtin_scenario("empty")
    result = klampt_solve(cspace_for(scenario), scenario.start, scenario.goal, planner, 1.0, seed=3)
    assert result.solved
    assert listed == [(result.roadmap_vertices, result.roadmap_edges)] and result.roadmap_edges > 0
    assert len(fetched) == (KLAMPT_PLANNERS[planner].edge_stat is None)  # the lazy planners' 10^5 edges are never copied
