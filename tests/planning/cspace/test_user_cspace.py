"""A user's own C-space: answers that are not True or False, samples and paths outside the bounds.

The oracle is the C-space's own honest geometry: a unit square with a wall
x in [0.45, 0.55] for y < 0.9, checked exactly by segment tests.
"""

from __future__ import annotations

import numpy as np
import pytest

from motionlab import PlanOptions, plan, plan_isolated
from motionlab.geometry.errors import InputError
from motionlab.geometry.segments import segments_collide
from motionlab.planning.cspace.protocol import PER_ROW_BATCH_LIMIT, full_cspace
from motionlab.planning.cspace.topology import RealVectorBlock, SE2Block
from motionlab.planning.cspace.verification import first_collision
from motionlab.planning.ompl.planners import register_planner, unregister_planner


class WallSquare:
    """A point in [0, 1]^2 with a wall it can only pass above (y > 0.9)."""

    low, high = np.array([0.0, 0.0]), np.array([1.0, 1.0])

    def is_valid(self, q: np.ndarray) -> bool:
        return not (0.45 <= q[0] <= 0.55 and q[1] < 0.9)

    def is_motion_valid(self, a: np.ndarray, b: np.ndarray) -> bool:
        edges = [([0.45, 0.0], [0.45, 0.9]), ([0.55, 0.0], [0.55, 0.9]), ([0.45, 0.9], [0.55, 0.9])]
        if not (self.is_valid(a) and self.is_valid(b)):
            return False
        return bool(np.array_equal(a, b)) or not any(segments_collide(a, b, c, d) for c, d in edges)

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        return rng.uniform(self.low, self.high)


START, GOAL = [0.2, 0.2], [0.8, 0.2]


@pytest.mark.parametrize(("answer", "shown"), [(float("nan"), "nan"), ("no", "'no'"), (np.array([True, False]), "array")])
@pytest.mark.parametrize("hook", ["is_valid", "is_motion_valid"])
def test_a_check_that_answers_anything_but_true_or_false_is_refused(hook: str, answer: object, shown: str) -> None:
    honest = WallSquare()
    broken = type("Broken", (WallSquare,), {hook: lambda self, *q: answer})()
    with pytest.raises(InputError, match=rf"^{hook}: expected True or False, got .*{shown}"):
        plan(broken, "rrtconnect", time_limit=1.0, start=START, goal=GOAL)
    assert plan(honest, "rrtconnect", time_limit=10.0, start=START, goal=GOAL).solved  # the honest one plans


def test_numpy_booleans_are_answers() -> None:
    numpy_answers = type("NumpyAnswers", (WallSquare,), {"is_valid": lambda self, q: np.bool_(WallSquare.is_valid(self, q))})()
    result = plan(numpy_answers, "rrtconnect", time_limit=10.0, start=START, goal=GOAL)
    assert result.solved and first_collision(full_cspace(WallSquare()), result.path) is None


@pytest.mark.parametrize(
    ("draw", "message"),
    [
        (lambda self, rng: rng.uniform(-100.0, 100.0, 2), r"^sample: expected a configuration within low and high"),
        (lambda self, rng: rng.uniform(0.0, 1.0, 3), r"^sample: expected 2 finite numbers, got array"),
        (lambda self, rng: [np.nan, 0.5], r"^sample: expected 2 finite numbers"),
    ],
)
def test_samples_outside_the_cspace_are_refused(draw: object, message: str) -> None:
    wild = type("Wild", (WallSquare,), {"sample": draw})()
    with pytest.raises(InputError, match=message):
        full_cspace(wild).sample(np.random.default_rng(0))


def test_a_path_that_leaves_the_bounds_is_not_verified() -> None:
    around = np.array([START, [0.2, -5.0], [0.8, -5.0], GOAL])  # collision-free by the wall, but outside [0, 1]^2
    space = full_cspace(WallSquare())
    assert all(space.is_motion_valid(a, b) for a, b in zip(around[:-1], around[1:]))
    hit = first_collision(space, around)
    assert hit is not None and hit.what == "configuration 1 is outside the C-space bounds on axis 1 (-5 not in [0, 1])"
    assert first_collision(space, np.array([START, [0.2, 0.95], [0.8, 0.95], GOAL])) is None


@pytest.mark.parametrize(
    ("start", "goal", "message"),
    [
        (START, [20.0, 20.0], r"goal is invalid: coordinate 0 is 20, outside the C-space bounds \[0, 1\]"),
        ([-5.0, 0.5], GOAL, r"start is invalid: coordinate 0 is -5, outside the C-space bounds \[0, 1\]"),
        ([np.nan, 0.5], GOAL, r"start is invalid: it has NaN coordinates"),
    ],
)
def test_endpoints_outside_the_cspace_are_refused_before_planning(start: list[float], goal: list[float], message: str) -> None:
    with pytest.raises(InputError, match=message):
        plan(WallSquare(), "rrtconnect", time_limit=5.0, start=start, goal=goal)


def test_a_shortcut_step_checks_its_edges_with_the_users_hooks_after_the_solve() -> None:
    # PRM* uses its whole budget, so its clock has run out when it returns, which cuts Python checks short
    # (compiled_checks); the shortcut step after it must get real answers.
    result = plan(WallSquare(), "prmstar", time_limit=1.0, shortcut=True, start=START, goal=GOAL)
    assert result.solved and result.verified
    assert result.length < result.raw_length  # the simplifier removed detours, which takes valid edge checks
    assert first_collision(full_cspace(WallSquare()), result.path) is None


class VectorizedSquare(WallSquare):
    def are_valid(self, q: np.ndarray) -> np.ndarray:
        return np.array([self.is_valid(row) for row in q], dtype=bool)


@pytest.mark.parametrize(("cspace", "limit"), [(WallSquare(), PER_ROW_BATCH_LIMIT), (VectorizedSquare(), None)])
def test_free_sampling_draws_few_rows_per_call_when_each_costs_a_python_check(cspace: object, limit: int | None) -> None:
    assert full_cspace(cspace).free_batch_limit == limit


@pytest.mark.parametrize("bad", [0, 2.5, "8"])
def test_a_users_own_free_batch_limit_must_be_a_positive_whole_number(bad: object) -> None:
    with_limit = type("WithLimit", (WallSquare,), {"free_batch_limit": bad})()
    with pytest.raises(InputError, match="^free_batch_limit: expected a positive integer"):
        plan(with_limit, "rrtconnect", time_limit=1.0, start=START, goal=GOAL)


class OneWayWall(WallSquare):
    """A check that depends on the direction: a -> b ignores the wall when b is left of a."""

    def is_motion_valid(self, a: np.ndarray, b: np.ndarray) -> bool:
        return bool(b[0] < a[0] and self.is_valid(a) and self.is_valid(b)) or WallSquare.is_motion_valid(self, a, b)


def test_a_direction_dependent_edge_check_gives_unverified_paths_never_errors_or_solved_ones() -> None:
    honest = full_cspace(WallSquare())
    outcomes = []
    for seed in range(1, 4):
        # prm checks an edge from each new milestone to its neighbours, so often right to left, where the wall is
        # ignored; the path runs left to right, where the forward check sees it
        result = plan_isolated(OneWayWall(), "prm", time_limit=5.0, seed=seed, start=START, goal=GOAL)
        outcomes.append(result.solved)
        if result.solved:
            assert first_collision(honest, result.path) is None  # solved paths pass the honest check
        else:
            assert result.first_collision is not None and len(result.unverified_path) >= 2
    assert not all(outcomes)  # the one-way shortcut through the wall was taken and caught


class NanBlind(WallSquare):
    """The common ``not any(d < r)`` idiom: a NaN compares False, so a NaN configuration passes every check."""

    def is_valid(self, q: np.ndarray) -> bool:
        return bool(np.any(np.isnan(q))) or WallSquare.is_valid(self, q)

    def is_motion_valid(self, a: np.ndarray, b: np.ndarray) -> bool:
        return bool(np.any(np.isnan(a)) or np.any(np.isnan(b))) or WallSquare.is_motion_valid(self, a, b)


class ThroughNan:
    def solve(self, problem: object) -> np.ndarray:
        return np.array([START, [np.nan, np.nan], GOAL])


def test_a_path_with_a_nan_waypoint_is_not_verified_even_when_the_hooks_pass_it() -> None:
    register_planner("through_nan", lambda si: ThroughNan())
    try:
        result = plan(NanBlind(), "through_nan", time_limit=1.0, start=START, goal=GOAL)
    finally:
        unregister_planner("through_nan")
    assert not result.solved and not result.verified
    assert result.first_collision is not None and "nan not in [0, 1]" in result.first_collision.what


def test_a_nan_goal_coordinate_is_refused_where_nothing_completes_it() -> None:
    with pytest.raises(InputError, match=r"^goal: expected finite numbers, got \[nan, 0.2\]; a NaN is allowed only where"):
        plan(WallSquare(), "rrtconnect", time_limit=1.0, start=START, goal=[float("nan"), 0.2])


class ZeroWidthWall:
    """Every configuration is free, but no motion may cross x = 0.5: only ``is_motion_valid`` sees the wall."""

    low, high = np.array([0.0, 0.0]), np.array([1.0, 1.0])

    def is_valid(self, q: np.ndarray) -> bool:
        return True

    def is_motion_valid(self, a: np.ndarray, b: np.ndarray) -> bool:
        return bool((a[0] - 0.5) * (b[0] - 0.5) > 0.0)

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        return rng.uniform(self.low, self.high)


def test_a_planner_that_never_calls_is_motion_valid_is_named_as_the_reason_its_path_fails(caplog: pytest.LogCaptureFixture) -> None:
    options = PlanOptions(stop_at_first_solution=True)
    result = plan(ZeroWidthWall(), "EITstar", time_limit=5.0, options=options, start=[0.2, 0.5], goal=[0.8, 0.5])
    assert not result.solved and result.edge_checks == 0 and result.first_collision is not None  # crossing is refused
    assert "EITstar never called is_motion_valid: it checks edges by discrete states" in caplog.text


@pytest.mark.parametrize(
    ("low", "high", "message"),
    [
        ([-1e308, -1e308], [1e308, 1e308], r"^cspace: bounds must lie within \+-1e\+150"),
        ([0.0, 0.0], [1e-100, 1e-100], r"^cspace: the bounds' diagonal is 1.41421e-100; expected at least 1e-09"),
        # these were "low and high must be finite (d,) arrays of one length, got shapes (2,) and (2,)": the shapes were fine
        ([float("nan"), 0.0], [1.0, 1.0], r"^cspace: low must be finite numbers, got \[nan, 0.0\]$"),
        ([0.0, 0.0], [1.0, float("inf")], r"^cspace: high must be finite numbers, got \[1.0, inf\]$"),
        ([0.0, 0.0], [1.0, 1.0, 1.0], r"^cspace: low and high must be \(d,\) arrays of one length, got shapes \(2,\) and \(3,\)$"),
    ],
)
def test_bounds_that_overflow_a_distance_or_leave_no_motion_step_are_refused(low: list[float], high: list[float], message: str) -> None:
    extreme = type("Extreme", (WallSquare,), {"low": np.array(low), "high": np.array(high)})()
    with pytest.raises(InputError, match=message):
        full_cspace(extreme)


@pytest.mark.parametrize("planner", ["RRTstar", "AITstar", "LBTRRT", "rrtconnect", "lazyprmstar"])
def test_a_start_that_is_the_goal_is_solved_at_once_by_every_planner(planner: str) -> None:
    # RRT*, LBTRRT and SST never reported a zero-length solution and spent their budget; AIT* raised
    result = plan(WallSquare(), planner, time_limit=30.0, start=START, goal=START)
    assert result.solved and result.verified and result.length == 0.0
    np.testing.assert_array_equal(result.path, [START, START])
    assert result.total_time_s == 0.0 and result.edge_checks == 0  # no planner ran


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"shortcut": "no"}, r"^shortcut: expected True or False, got 'no'"),
        ({"options": {"stop_at_first_solution": True}}, r"^options: expected a PlanOptions, got dict"),
    ],
)
def test_plan_arguments_of_the_wrong_kind_are_refused_naming_them(arguments: dict, message: str) -> None:
    with pytest.raises(InputError, match=message):
        plan(WallSquare(), "rrtconnect", time_limit=1.0, start=START, goal=GOAL, **arguments)


@pytest.mark.parametrize(
    ("answer", "message"),
    [
        (np.zeros((2, 3)), r"^goal_configurations: expected an array of shape \(k, 2\) with k >= 1, got shape \(2, 3\)$"),  # read as (3, 2)
        (np.array([[0.5]]), r"^goal_configurations: expected an array of shape \(k, 2\) with k >= 1, got shape \(1, 1\)$"),
        (np.zeros((0, 2)), r"^goal_configurations: expected an array of shape \(k, 2\) with k >= 1, got shape \(0, 2\)$"),
        (np.array([0.8, 0.2]), r"^goal_configurations: expected an array of shape \(k, 2\) with k >= 1, got shape \(2,\)$"),
        (None, r"^goal_configurations: expected numbers, got None$"),
        ("ab", r"^goal_configurations: expected numbers, got 'ab'$"),
        (np.array([[True, False]]), r"^goal_configurations: expected numbers, got a boolean"),
        (np.array([[0.8, 0.2], [np.nan, 0.2]]), r"^goal_configurations: expected finite numbers, got \[nan, 0.2\] at row 1$"),
        (np.array([[5.0, 5.0]]), r"^goal_configurations: expected configurations within low and high, got \[5.0, 5.0\] at row 0$"),
    ],
)
def test_a_users_goal_configurations_must_be_goal_states_of_the_cspace(answer: object, message: str) -> None:
    completing = type("Completing", (WallSquare,), {"goal_configurations": lambda self, goal: answer})()
    with pytest.raises(InputError, match=message):
        plan(completing, "rrtconnect", time_limit=1.0, start=START, goal=GOAL)


def test_a_users_goal_configurations_may_offer_several_goal_states() -> None:
    two = np.array([[0.8, 0.2], [0.2, 0.95]])
    either = type("Either", (WallSquare,), {"goal_configurations": lambda self, goal: two})()
    result = plan(either, "rrtconnect", time_limit=10.0, start=START, goal=GOAL)
    assert result.solved and any(np.allclose(result.path[-1], q) for q in two)


@pytest.mark.parametrize(
    ("answer", "message"),
    [
        # one row too many: the warm-up's batches hold a single row, so a fixed-length answer could be right there
        (lambda q: np.ones(len(q) + 1, bool), r"^are_valid: expected (\d+) booleans \(an array of shape \(\1,\), one per row\), got shape \(\d+,\) of bool$"),
        (lambda q: np.ones(len(q), int), r"^are_valid: expected \d+ booleans .*got shape \(\d+,\) of int64$"),  # 0/1 would index rows
        (lambda q: None, r"^are_valid: expected \d+ booleans .*got None$"),
    ],
)
def test_a_users_batch_check_must_answer_one_boolean_per_row(answer: object, message: str) -> None:
    batch = type("Batch", (WallSquare,), {"are_valid": lambda self, q: answer(q)})()
    with pytest.raises(InputError, match=message):
        plan(batch, "rrtconnect", time_limit=1.0, start=START, goal=GOAL)
    with pytest.raises(InputError, match=message):
        full_cspace(batch).state_clearance(np.array([START, GOAL, START]))


def test_a_users_honest_batch_check_plans() -> None:
    assert plan(VectorizedSquare(), "rrtconnect", time_limit=10.0, start=START, goal=GOAL).solved


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: RealVectorBlock((1.0, 1.0), (0.0, 0.0)), r"^high: expected every high bound above its low bound, got 0.0 <= 1.0 on axis 0$"),
        (lambda: RealVectorBlock((0.0, 0.0), (1.0, 0.0)), r"^high: expected every high bound above its low bound, got 0.0 <= 0.0 on axis 1$"),
        (lambda: RealVectorBlock((np.nan, 0.0), (1.0, 1.0)), r"^low: expected finite numbers, found NaN or inf"),
        (lambda: RealVectorBlock((0.0, 0.0), (np.inf, 1.0)), r"^high: expected finite numbers, found NaN or inf"),
        (lambda: RealVectorBlock("ab", "cd"), r"^low: expected numbers, got 'ab'$"),
        (lambda: RealVectorBlock((False, False), (True, True)), r"^low: expected numbers, got a boolean"),
        (lambda: RealVectorBlock((), ()), r"^low: expected at least one bound, got none$"),
        (lambda: RealVectorBlock((0.0, 0.0), (1.0, 1.0, 1.0)), r"^high: expected an array of shape \(2\), got shape \(3,\)$"),
        (lambda: RealVectorBlock(((0.0, 0.0),), ((1.0, 1.0),)), r"^low: expected an array of shape \(N\), got shape \(1, 2\)$"),
        (lambda: RealVectorBlock((0.0, 0.0), (1e300, 1e300)), r"^high: expected numbers within \+-1e\+150, got 1e\+300$"),
        (lambda: RealVectorBlock((0.0, 0.0), (1.0, 1.0), 5), r"^name: expected a string, got int$"),
        (lambda: SE2Block((0.0, 0.0, 0.0), (1.0, 1.0, 1.0)), r"^low: expected an array of shape \(2\), got shape \(3,\)$"),
        (lambda: SE2Block((1.0, 1.0), (0.0, 0.0)), r"^high: expected every high bound above its low bound"),
        (lambda: SE2Block((np.nan, 0.0), (1.0, 1.0)), r"^low: expected finite numbers, found NaN or inf"),
    ],
)
def test_a_topology_block_with_bounds_ompl_could_not_hold_is_refused_when_made(make: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        make()


def test_a_blocks_bounds_are_kept_as_floats() -> None:
    block = RealVectorBlock([0, 0], np.array([1, 2]), "arm")
    assert block.low == (0.0, 0.0) and block.high == (1.0, 2.0) and block.dimension == 2
    assert SE2Block((0, 0), (4, 3)).high == (4.0, 3.0)


@pytest.mark.parametrize(
    ("topology", "message"),
    [
        ("x", r"^topology: expected a tuple of RealVectorBlock and SE2Block factors, got 'x'$"),
        (None, r"^topology: expected a tuple of RealVectorBlock and SE2Block factors, got None$"),
        ((), r"^topology: expected at least one factor \(a RealVectorBlock or SE2Block\), got none$"),
        ((RealVectorBlock((0.0,), (1.0,)), object()), r"^topology\[1\]: expected a RealVectorBlock or SE2Block, got object$"),
        ((SE2Block((0.0, 0.0), (1.0, 1.0)),), r"^topology: expected factors of 2 coordinates in all \(the length of low and high\), got 3$"),
        ((RealVectorBlock((0.0,), (1.0,)),), r"^topology: expected factors of 2 coordinates in all \(the length of low and high\), got 1$"),
        # blocks of [0, 10] on the [0, 1] square planned, OMPL sampling where the C-space's bounds do not reach
        ((RealVectorBlock((0.0, 0.0), (10.0, 10.0)),), r"^topology\[0\]: expected the bounds of coordinates 0-1, low \[0.0, 0.0\] and high \[1.0, 1.0\], got \[0.0, 0.0\] and \[10.0, 10.0\]$"),
        ((RealVectorBlock((0.0,), (1.0,)), RealVectorBlock((0.5,), (1.0,))), r"^topology\[1\]: expected the bounds of coordinate 1, low \[0.0\]"),
    ],
)
def test_a_users_topology_must_be_factors_covering_its_coordinates(topology: object, message: str) -> None:
    shaped = type("Shaped", (WallSquare,), {"topology": topology})()
    with pytest.raises(InputError, match=message):
        full_cspace(shaped)
    with pytest.raises(InputError, match=message):
        plan(shaped, "rrtconnect", time_limit=1.0, start=START, goal=GOAL)


@pytest.mark.parametrize("topology", [(RealVectorBlock((0.0,), (1.0,)), RealVectorBlock((0.0,), (1.0,))), [RealVectorBlock((0.0, 0.0), (1.0, 1.0))]])
def test_a_users_topology_of_its_own_factors_plans(topology: object) -> None:
    shaped = type("Shaped", (WallSquare,), {"topology": topology})()
    assert plan(shaped, "rrtconnect", time_limit=10.0, start=START, goal=GOAL).solved


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"start": [True, False]}, r"^start: expected numbers, got a boolean in \[True, False\]$"),
        ({"goal": np.array([True, True])}, r"^goal: expected numbers, got a boolean in array"),
        ({"start": "0.2 0.2"}, r"^start: expected numbers, got '0.2 0.2'$"),
    ],
)
def test_boolean_or_text_endpoints_are_refused_naming_them(arguments: dict, message: str) -> None:
    with pytest.raises(InputError, match=message):
        plan(WallSquare(), "rrtconnect", time_limit=1.0, **{"start": START, "goal": GOAL, **arguments})


@pytest.mark.parametrize("bound", ["low", "high"])
def test_boolean_bounds_are_refused_naming_them(bound: str) -> None:
    flags = type("Flags", (WallSquare,), {bound: np.array([False, False]) if bound == "low" else np.array([True, True])})()
    with pytest.raises(InputError, match=rf"^cspace\.{bound}: expected numbers, got a boolean in array"):
        full_cspace(flags)


@pytest.mark.parametrize(
    ("hook", "answer", "message"),
    [
        # rows of three numbers for a 2-D C-space: the sampler wrote them into OMPL's states unchecked
        ("sample_free", lambda self, rng, count: np.zeros((count, 3)), r"^sample_free: expected an array of shape \((\d+), 2\), got shape \(\1, 3\)$"),
        ("sample_free", lambda self, rng, count: np.full((count, 2), 0.3)[:-1], r"^sample_free: expected an array of shape \((\d+), 2\), got shape"),
        ("sample_free", lambda self, rng, count: "free", r"^sample_free: expected numbers, got 'free'$"),
        ("state_clearance", lambda self, q: np.zeros(len(np.atleast_2d(q)) + 1), r"^state_clearance: expected an array of shape \(\d+,\), got shape"),
    ],
)
def test_a_users_sampling_hooks_must_answer_one_row_per_draw(hook: str, answer: object, message: str) -> None:
    # "rrt" draws through the reuse sampler; with two factors it mixes the free draws and filters them with
    # state_clearance (one factor has nothing to mix).
    two_factors = (RealVectorBlock((0.0,), (1.0,), "x"), RealVectorBlock((0.0,), (1.0,), "y"))
    broken = type("Broken", (WallSquare,), {hook: answer, "topology": two_factors})()
    with pytest.raises(InputError, match=message):
        plan(broken, "rrt", time_limit=1.0, seed=None, start=START, goal=GOAL)
