"""Budgets: set-up is not charged to the clock, a check budget does not depend on machine load, cold caches still solve,
and a user's Python hooks are not called once the clock has run out."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest

from motionlab import PlanOptions
from motionlab.geometry.errors import InputError, SamplingError
from motionlab.planning.cspace.disk_fleet import DiskFleetCSpace
from motionlab.planning.cspace.protocol import cut_short_when, full_cspace
from motionlab.planning.ompl import ob
from motionlab.planning.ompl.adapters import Checks
from motionlab.planning.ompl.solve import solve
from motionlab.planning.ompl.spaces import OmplSpace
from motionlab.planning.ompl.state_memory import StateMemory
from motionlab.planning.ompl.termination import Stopper
from motionlab.scenarios.disks.builtin import builtin_scenario
from tests.conftest import REPO_ROOT

SLOW_SETUP_S = 0.6


class SlowToSetUp(DiskFleetCSpace):
    """A C-space whose goal preparation (part of set-up) takes ``SLOW_SETUP_S``."""

    def goal_configurations(self, goal: np.ndarray) -> np.ndarray:
        time.sleep(SLOW_SETUP_S)
        return super().goal_configurations(goal)


def test_set_up_is_reported_apart_and_not_charged_to_the_budget() -> None:
    scenario = builtin_scenario("empty")
    result = solve(SlowToSetUp(scenario), scenario.start, scenario.goal, "rrtconnect", time_limit=0.4)
    assert result.solved and result.verified
    assert result.setup_s >= SLOW_SETUP_S  # the sleep happened before the clock started ...
    assert result.total_time_s < result.setup_s  # ... and the solve's own clock did not include it


_SEEDED_RUN = """
import json, sys
from motionlab import PlanOptions, builtin_scenario, plan
result = plan(builtin_scenario("narrow_passage"), "lazyprmstar", time_limit=120.0, seed=3,
              options=PlanOptions(iterations=int(sys.argv[1])))
print(json.dumps({"path": result.path.tolist(), "checks": result.state_checks + result.edge_checks,
                  "solved": result.solved, "total": result.total_time_s}))
"""


def _seeded_run(checks: int) -> dict:
    completed = subprocess.run([sys.executable, "-c", _SEEDED_RUN, str(checks)], capture_output=True, text=True, timeout=300, cwd=REPO_ROOT)
    assert completed.returncode == 0, completed.stderr
    return json.loads(completed.stdout)


def test_a_seeded_run_with_a_check_budget_gives_the_same_path_on_a_busy_machine() -> None:
    idle = _seeded_run(4000)
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(os.cpu_count() or 2)]
    try:
        busy = _seeded_run(4000)
    finally:
        for hog in hogs:
            hog.kill()
            hog.wait()
    assert idle["solved"] and idle["path"] == busy["path"]
    assert idle["checks"] == busy["checks"]
    assert 4000 <= idle["checks"] <= 4000 + 64  # stops at the budget (plus the checks of the iteration under way)


def test_the_first_plan_with_a_cold_compile_cache_solves_like_later_ones(tmp_path) -> None:
    code = (
        "from motionlab import builtin_scenario, plan\n"
        "r = plan(builtin_scenario('big_circle'), 'rrtconnect', time_limit=2.0, seed=1)\n"
        "print(r.solved, r.setup_s, r.total_time_s)\n"
    )
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba-cache")}
    completed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600, cwd=REPO_ROOT, env=env)
    assert completed.returncode == 0, completed.stderr
    solved, setup_s, total_s = completed.stdout.split()
    assert solved == "True"
    assert float(setup_s) > float(total_s)  # compiling happened during set-up, not inside the 2 s budget
    assert any((tmp_path / "numba-cache").rglob("*.nbi"))  # it really compiled into the cold cache


@pytest.mark.parametrize(
    ("resolution", "message"),
    [(2.0, "resolution: expected a step in \\(0, "), (1e-12, "resolution: 1e-12 would check up to .* states per edge")],
)
def test_discrete_resolutions_outside_what_ompl_can_do_are_refused(resolution: float, message: str) -> None:
    scenario = builtin_scenario("empty")
    with pytest.raises(InputError, match=message):
        solve(DiskFleetCSpace(scenario), scenario.start, scenario.goal, "rrt", 1.0,
              options=PlanOptions(motion_check="discrete", resolution=resolution))


@pytest.mark.parametrize("planner", ["rrtconnect", "prm"])
@pytest.mark.parametrize("budget", [1, 3, 15])
def test_a_small_check_budget_is_spent_by_the_solve_not_by_the_warm_up(planner: str, budget: int) -> None:
    """The warm-up's checks counted against the budget: the solve was stopped before its first check (with 3 or fewer, and
    with up to 21 once the warm-up called each callback 10 times)."""
    scenario = builtin_scenario("big_circle")
    result = solve(DiskFleetCSpace(scenario), scenario.start, scenario.goal, planner, 5.0, options=PlanOptions(iterations=budget))
    assert budget <= result.state_checks + result.edge_checks <= budget + 64  # the budget, plus the checks of the iteration under way


@pytest.mark.parametrize("bad", [0, -3, 2.5, True, "100"])
def test_a_check_budget_must_be_a_positive_whole_number(bad: object) -> None:
    with pytest.raises(InputError, match="iterations: expected a positive whole number"):
        PlanOptions(iterations=bad)  # type: ignore[arg-type]


class CountedSquare:
    """A user's C-space (all of [0, 1]^2 free) that counts the calls of its Python hooks."""

    low, high = np.array([0.0, 0.0]), np.array([1.0, 1.0])

    def __init__(self) -> None:
        self.calls = 0

    def is_valid(self, q: np.ndarray) -> bool:
        self.calls += 1
        return True

    def is_motion_valid(self, a: np.ndarray, b: np.ndarray) -> bool:
        self.calls += 1
        return True

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        return rng.uniform(self.low, self.high)


def test_python_hooks_are_not_called_once_the_clock_has_run_out_and_are_again_after_the_solve() -> None:
    user = CountedSquare()
    cspace = full_cspace(user)
    space = OmplSpace(cspace.topology)
    memory = StateMemory.for_space(space)
    stopper = Stopper()
    checks = Checks(ob.SpaceInformation(space.space), cspace, memory, stopper)
    handle = ob.State(space.space)
    memory.write(np.array([0.5, 0.5]), handle())
    state = handle()
    stopper.timed(0.0)  # a solve whose clock has run out: an iteration under way must not wait for the hooks
    assert not checks.validity.isValid(state) and not checks.motion.checkMotion(state, state)
    assert user.calls == 0 and checks.state_checks == checks.edge_checks == 0
    stopper.solve_ended()  # the solve returned: a shortcut step's checks get the hooks' answers
    assert checks.validity.isValid(state) and checks.motion.checkMotion(state, state)
    assert user.calls == 2


def test_free_sampling_of_a_cspace_without_batch_members_stops_calling_its_hooks_with_the_clock() -> None:
    # the free-space sampler's batch of such a C-space is up to 32 rounds of is_valid calls, begun before the deadline
    user = CountedSquare()
    cspace = full_cspace(user)
    stopper = Stopper()
    cut_short_when(cspace, lambda: stopper.expired)
    stopper.timed(0.0)  # the clock has run out while the batch is drawn
    with pytest.raises(SamplingError, match="found 0 of 4"):
        cspace.sample_free(np.random.default_rng(0), 4)
    assert user.calls == 0
    stopper.solve_ended()
    assert len(cspace.sample_free(np.random.default_rng(0), 4)) == 4 and user.calls == 4


@pytest.mark.parametrize("planner", ["rrtconnect", "prm", "lazyprmstar", "RRTstar", "EST"])
def test_no_sampler_is_built_on_the_clock(monkeypatch: pytest.MonkeyPatch, planner: str) -> None:
    """OMPL planners given by name (not primed before the clock, as the built-ins are) asked for their sampler inside their
    first solve, and it was built there, 0.17-0.7 ms of their budget."""
    import motionlab.planning.ompl.solve as solve_module
    from motionlab.planning.ompl.adapters import FreeSpaceSampler

    on_clock = {"now": False, "built": 0, "all": 0}
    build, timed = FreeSpaceSampler.__init__, solve_module.timed_solve

    def counted_build(self, *args, **kwargs) -> None:  # type: ignore[no-untyped-def]
        on_clock["built"] += on_clock["now"]
        on_clock["all"] += 1
        build(self, *args, **kwargs)

    def clocked(*args, **kwargs):  # type: ignore[no-untyped-def]
        on_clock["now"] = True
        try:
            return timed(*args, **kwargs)
        finally:
            on_clock["now"] = False

    monkeypatch.setattr(FreeSpaceSampler, "__init__", counted_build)
    monkeypatch.setattr(solve_module, "timed_solve", clocked)
    scenario = builtin_scenario("big_circle")
    result = solve(DiskFleetCSpace(scenario), scenario.start, scenario.goal, planner, 0.5, options=PlanOptions(stop_at_first_solution=True))
    assert result.total_time_s > 0.0
    assert on_clock["all"] >= 2 and on_clock["built"] == 0  # the warm-up's throwaway and the planner's, all before the clock
