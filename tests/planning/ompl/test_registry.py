"""The planner registry: OMPL classes by name, a user's Python planner, a user's C-space, import order."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import shapely

from motionlab import PlanOptions, plan
from motionlab.geometry.errors import InputError, PlanningError, UnknownPlannerError
from motionlab.planning.ompl import og
from motionlab.planning.ompl.planners import PLANNERS, planner_spec, register_planner, unregister_planner
from motionlab.planning.ompl.python_planners import PlanningProblem
from motionlab.scenarios.disks.builtin import builtin_scenario
from tests.conftest import REPO_ROOT
from tests.planning.ompl.test_plan import verify_with_fcl


class PlainBox:
    """A user's C-space with only the required members: a unit square with a square hole in the middle."""

    low = np.array([0.0, 0.0])
    high = np.array([1.0, 1.0])

    def is_valid(self, q: np.ndarray) -> bool:
        return not bool(np.all(np.abs(np.asarray(q) - 0.5) < 0.2))

    def is_motion_valid(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Exact: whether segment a-b misses the open hole (0.3, 0.7)^2 (slab clipping, Liang & Barsky 1984).

        A check at 200 points let an edge clip a corner between them, which a denser oracle then caught.
        """
        a, d = np.asarray(a, dtype=float), np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
        enter, leave = 0.0, 1.0
        for k in range(2):
            low, high = 0.3 - a[k], 0.7 - a[k]
            if d[k] == 0.0:
                if not low < 0.0 < high:
                    return True
                continue
            t_low, t_high = sorted((low / d[k], high / d[k]))
            enter, leave = max(enter, t_low), min(leave, t_high)
        return not enter < leave

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        return rng.uniform(self.low, self.high)


class TinyRRT:
    """A 30-line RRT on motionlab's hooks, in the style of caelan's motion-planners."""

    def __init__(self, step: float = 0.1, goal_bias: float = 0.1) -> None:
        self.step, self.goal_bias = step, goal_bias

    def solve(self, problem: PlanningProblem) -> np.ndarray | None:
        nodes, parents = [problem.start], [-1]
        goal = problem.goals[0]
        while not problem.done():
            target = goal if problem.rng.random() < self.goal_bias else problem.sample()
            near = min(range(len(nodes)), key=lambda i: problem.distance(nodes[i], target))
            gap = problem.distance(nodes[near], target)
            new = target if gap <= self.step else problem.interpolate(nodes[near], target, self.step / gap)
            if not problem.is_motion_valid(nodes[near], new):
                continue
            nodes.append(new)
            parents.append(near)
            if problem.is_goal(new):
                path, i = [], len(nodes) - 1
                while i >= 0:
                    path.append(nodes[i])
                    i = parents[i]
                return np.array(path[::-1])
        return None


@pytest.mark.parametrize("name", ["RRTstar", "LBTRRT", "TRRT", "RRTsharp", "FMT"])
def test_any_ompl_geometric_planner_class_resolves_and_solves(name: str) -> None:
    # FMT* takes its start state inside each solve call: it must not be primed with a first call (PlannerSpec.resumable).
    # (EST and BiEST are left out: their near-samples, clipped onto the bounds, touch a wall, which our checks
    # count as free and the fcl oracle as contact.)
    spec = planner_spec(name)
    assert spec.ompl_name == name
    scenario = builtin_scenario("empty")
    # a cap, not a timing: FMT* alone spends about 4 s in its own tree expansion here, and a loaded machine doubles that
    result = plan(scenario, name, 30.0, options=PlanOptions(stop_at_first_solution=True))
    assert result.solved and result.verified
    verify_with_fcl(scenario, result.path)


@pytest.mark.parametrize(("name", "says"), [("BITstar", "PathLengthDirectInfSampler"), ("KPIECE1", "No projection evaluator"), ("SBL", "No projection evaluator")])
def test_a_planner_that_cannot_plan_in_a_space_says_so_and_plans_where_it_can(name: str, says: str) -> None:
    # informed samplers and projections exist for single real-vector spaces, not for a compound of disks
    with pytest.raises(InputError, match=f"planner: {name} cannot plan in this C-space; OMPL says: {says}"):
        plan(builtin_scenario("empty"), name, 1.0)
    result = plan(PlainBox(), name, 10.0, options=PlanOptions(stop_at_first_solution=True), start=np.array([0.1, 0.1]), goal=np.array([0.9, 0.9]))
    assert result.solved and result.verified


def test_whether_a_class_optimizes_comes_from_ompls_own_planner_specs() -> None:
    assert planner_spec("RRTstar").optimizing and planner_spec("PRMstar").optimizing
    assert not planner_spec("RRTConnect").optimizing and not planner_spec("EST").optimizing
    # OMPL's specs say LBTRRT does not optimize, but it refines its path until the budget ends (it publishes a best cost)
    assert planner_spec("LBTRRT").optimizing and planner_spec("LazyLBTRRT").optimizing
    assert not planner_spec("PRM").optimizing  # PRM stops at its first solution, as the built-in prm does


CHECK_CAP = 20_000
"""A check budget far beyond what a first solution in ``PlainBox`` takes; a planner that ignored the stop would spend it."""


@pytest.mark.parametrize("name", ["RRTstar", "InformedRRTstar", "BITstar", "AITstar", "LBTRRT"])
def test_optimizing_classes_stop_at_their_first_solution_when_asked(name: str) -> None:
    # BIT*, AIT* and the informed RRT* draw from their own samplers, where motionlab's best-cost monitor never looks;
    # LBTRRT never asks its objective whether a path is good enough. Each is stopped all the same.
    options = PlanOptions(stop_at_first_solution=True, iterations=CHECK_CAP)
    result = plan(PlainBox(), name, 60.0, seed=None, options=options, start=np.array([0.1, 0.1]), goal=np.array([0.9, 0.9]))
    assert result.solved and result.verified and not result.optimizing
    assert result.state_checks + result.edge_checks < CHECK_CAP // 4
    assert result.first_solution_cost == pytest.approx(result.final_cost)
    assert result.time_to_first_solution_s <= result.total_time_s  # the first solution is within the solve it ended


@pytest.mark.parametrize("name", ["BITstar", "InformedRRTstar"])
def test_planners_with_their_own_samplers_report_each_better_path_as_they_find_it(name: str) -> None:
    # a check budget, so a loaded machine gives the planner the same work to improve its path in; 1500 checks left
    # BIT* at its first path once in a full-suite run (40 runs here gave 3-4 reports at the least), 6000 gave 5 or more
    options = PlanOptions(iterations=6000)
    result = plan(PlainBox(), name, 60.0, seed=None, options=options, start=np.array([0.1, 0.1]), goal=np.array([0.9, 0.9]))
    assert result.solved and result.verified and result.optimizing
    costs = [cost for _, cost in result.progress]
    assert len(costs) > 1 and costs == sorted(costs, reverse=True)  # several reports, each no worse than the last
    assert result.first_solution_cost == costs[0] and result.final_cost <= costs[0]


def test_ompl_class_names_take_their_own_parameters() -> None:
    result = plan(builtin_scenario("empty"), "RRTstar", 1.0, params={"range": 0.5, "rewire_factor": 1.5})
    assert float(result.params["rewire_factor"]) == pytest.approx(1.5)
    with pytest.raises(InputError, match="param goal_biass: RRTstar has no parameter"):
        plan(builtin_scenario("empty"), "RRTstar", 1.0, params={"goal_biass": 0.1})


def test_a_registered_python_planner_gets_the_same_result_type_and_verification() -> None:
    register_planner("tiny_rrt", lambda si: TinyRRT(), citation="LaValle 1998")
    try:
        assert "tiny_rrt" in PLANNERS
        start, goal = np.array([0.1, 0.1]), np.array([0.9, 0.9])
        result = plan(PlainBox(), "tiny_rrt", 5.0, seed=None, start=start, goal=goal)
        assert result.solved and result.verified and result.planner == "tiny_rrt"
        np.testing.assert_array_equal(result.path[0], start)
        np.testing.assert_array_equal(result.path[-1], goal)
        dense = [a + t * (b - a) for a, b in zip(result.path[:-1], result.path[1:]) for t in np.linspace(0, 1, 400)]
        assert all(PlainBox().is_valid(q) for q in dense)  # independent dense check
        assert result.edge_checks > 0 and result.length == pytest.approx(np.linalg.norm(np.diff(result.path, axis=0), axis=1).sum())
    finally:
        unregister_planner("tiny_rrt")
    assert "tiny_rrt" not in PLANNERS


def test_a_python_planner_that_returns_a_colliding_path_is_not_solved() -> None:
    class Straight:
        def solve(self, problem: PlanningProblem) -> np.ndarray:
            return np.array([problem.start, problem.goals[0]])  # straight through the hole

    register_planner("straight_line", lambda si: Straight())
    try:
        result = plan(PlainBox(), "straight_line", 1.0, start=np.array([0.1, 0.5]), goal=np.array([0.9, 0.5]))
        assert not result.solved and not result.verified and result.first_collision is not None
        assert result.first_collision.fraction == pytest.approx(0.25, abs=1e-6)  # enters |x - 0.5| < 0.2 at x = 0.3
    finally:
        unregister_planner("straight_line")


def test_a_python_planner_that_returns_after_its_budget_is_not_solved() -> None:
    class Late:
        def solve(self, problem: PlanningProblem) -> np.ndarray:
            while problem.elapsed() < problem.time_limit + 0.2:  # cannot be interrupted, like Klampt's planners
                pass
            return np.array([problem.start, [0.1, 0.95], [0.9, 0.95], problem.goals[0]])  # a valid path, but late

    register_planner("late", lambda si: Late())
    try:
        result = plan(PlainBox(), "late", 0.1, start=np.array([0.1, 0.5]), goal=np.array([0.9, 0.5]))
        assert not result.solved and result.total_time_s > 0.3
    finally:
        unregister_planner("late")


def test_a_python_planner_whose_path_has_the_wrong_width_is_refused() -> None:
    class Wide:
        def solve(self, problem: PlanningProblem) -> np.ndarray:
            return np.zeros((4, 3))  # four configurations of 3 numbers in a 2-D C-space

    register_planner("wide", lambda si: Wide())
    try:
        with pytest.raises(PlanningError, match=r"^wide returned an array of shape \(4, 3\), not a \(k, 2\) path$"):
            plan(PlainBox(), "wide", 0.5, start=np.array([0.1, 0.5]), goal=np.array([0.9, 0.5]))
    finally:
        unregister_planner("wide")


def test_spars_plans_and_counts_its_roadmap() -> None:
    # SPARS has milestoneCount but no edgeCount, which counting the roadmap tripped over after planning.
    result = plan(builtin_scenario("empty"), "SPARS", 1.0)  # SPARS spends its whole budget
    assert result.solved and result.roadmap_vertices > 0
    verify_with_fcl(builtin_scenario("empty"), result.path)


def test_eit_stars_graph_is_counted_only_when_recorded() -> None:
    # Copying EIT*'s graph into PlannerData took 0.25-0.67 s after 1-2 s budgets; unrecorded, its size is unknown.
    budget = PlanOptions(iterations=400)
    unrecorded = plan(PlainBox(), "EITstar", 10.0, options=budget, start=np.array([0.1, 0.1]), goal=np.array([0.9, 0.9]))
    assert unrecorded.roadmap_vertices is None and unrecorded.roadmap_edges is None and unrecorded.graph is None
    recorded = plan(PlainBox(), "EITstar", 10.0, options=PlanOptions(iterations=400, record_graph=True), start=np.array([0.1, 0.1]), goal=np.array([0.9, 0.9]))
    assert recorded.graph is not None and recorded.roadmap_vertices == len(recorded.graph.vertices) > 2
    assert recorded.roadmap_edges == len(recorded.graph.edges)
    tree = plan(PlainBox(), "RRT", 10.0, options=budget, start=np.array([0.1, 0.1]), goal=np.array([0.9, 0.9]))
    assert tree.roadmap_vertices is not None and tree.roadmap_vertices > 2  # every other class is still counted


def test_a_users_plain_cspace_plans_with_ompl_planners() -> None:
    for planner in ("rrtconnect", "prm", "lazyprmstar"):
        result = plan(PlainBox(), planner, 10.0, options=PlanOptions(stop_at_first_solution=True), start=np.array([0.1, 0.1]), goal=np.array([0.9, 0.9]))
        assert result.solved and result.verified
        hole = shapely.box(0.3, 0.3, 0.7, 0.7)
        assert not any(shapely.relate_pattern(shapely.LineString([a, b]), hole, "T********") for a, b in zip(result.path[:-1], result.path[1:]))


def test_a_registered_ompl_factory_is_used_with_its_own_settings() -> None:
    register_planner("rrt_short_steps", lambda si: _short_rrt(si))
    try:
        result = plan(builtin_scenario("empty"), "rrt_short_steps", 10.0)
        assert result.solved and float(result.params["range"]) == pytest.approx(0.05)
    finally:
        unregister_planner("rrt_short_steps")


def _short_rrt(si: object) -> object:
    planner = og.RRT(si)
    planner.setRange(0.05)
    return planner


@pytest.mark.parametrize(
    ("call", "error", "message"),
    [
        (lambda: register_planner("prm", lambda si: None), InputError, "already registered"),
        (lambda: register_planner("bad name", lambda si: None), InputError, "expected a planner name"),
        (lambda: register_planner("fine", 3), InputError, "expected a callable factory"),
        (lambda: unregister_planner("rrt"), InputError, "not a planner added with register_planner"),
        (lambda: planner_spec("NotAPlanner"), UnknownPlannerError, "or an OMPL geometric planner class"),
        (lambda: plan(PlainBox(), "rrt", 1.0), InputError, "needs both start= and goal="),
        (lambda: plan(object(), "rrt", 1.0, start=[0, 0], goal=[1, 1]), InputError, "cspace: object lacks low, high"),
    ],
)
def test_registry_and_cspace_misuse_is_refused_clearly(call, error, message) -> None:
    with pytest.raises(error, match=message):
        call()


def _exit(code: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=REPO_ROOT)


def test_importing_ompl_after_motionlab_is_safe_at_exit() -> None:
    completed = _exit(
        "import motionlab\n"
        "from ompl import base as ob, geometric as og\n"
        "from motionlab import builtin_scenario, plan\n"
        "assert ob.RealVectorStateSpace(2).getDimension() == 2\n"
        "print(plan(builtin_scenario('empty'), 'rrtconnect', 2.0).solved)\n"
    )
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.strip() == "True"


def test_importing_an_ompl_submodule_before_motionlab_is_refused_with_what_to_do() -> None:
    completed = _exit("import ompl.base\nimport motionlab\n")
    assert "Import motionlab first" in completed.stderr and "ImportError" in completed.stderr
    assert "an ompl submodule (ompl.base, ompl.geometric, ompl.util, ...) was imported before motionlab" in completed.stderr


def test_a_bare_import_ompl_before_motionlab_is_harmless() -> None:
    """The package alone loads no library; only its submodules do."""
    completed = _exit("import ompl\nimport motionlab\nfrom motionlab import builtin_scenario, plan\nprint(plan(builtin_scenario('empty'), 'rrt', 1.0).solved)\n")
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.strip() == "True"


def test_the_public_ompl_handle_is_the_safe_one() -> None:
    completed = _exit(
        "from motionlab.planning.ompl import ob, og, ou\n"
        "import ompl.base\n"
        "assert ob is ompl.base\n"
        "print(og.RRTConnect(ob.SpaceInformation(ob.RealVectorStateSpace(3))).getName())\n"
    )
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.strip() == "RRTConnect"


def test_a_class_that_never_reaches_an_exact_goal_is_refused_up_front() -> None:
    with pytest.raises(InputError, match=r"^planner: SST cannot plan to motionlab's goals: SST ends only within a goal region"):
        plan(PlainBox(), "SST", 1.0, start=np.array([0.1, 0.1]), goal=np.array([0.9, 0.9]))
