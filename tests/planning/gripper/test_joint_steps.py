"""Single-joint motion checks against a dense python-fcl sweep, and the certified grid connection."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from motionlab.geometry.errors import InputError
from motionlab.geometry.obb import shapes_from_boxes
from motionlab.planning.gripper.components import grid_path
from motionlab.planning.gripper.connect import connect_configurations
from motionlab.planning.gripper.fcl_oracle import FclGripperChecker
from motionlab.planning.gripper.grid import GripperEnv, cspace_grid
from motionlab.planning.gripper.joint_steps import StepVerdict, check_joint_steps
from motionlab.robots.gripper import Gripper
from motionlab.scenarios.gripper.env import resolve_gripper_env

DENSE = 400
"""Configurations per step in the oracle's sweep."""

THIN_POSTS = GripperEnv(Gripper(0.0, 0.0, 2.0, 1.5), np.array([[-0.198, 0.9802, 0.03, 0.03, 0.0], [0.198, -0.9802, 0.03, 0.03, 0.0]]))
"""Two posts 0.06 wide that link 1 cannot pass, whatever joints 2 and 3 do; a 16-point grid steps over them."""


def _sweep(start: np.ndarray, joint: int, delta: float) -> np.ndarray:
    return start + np.linspace(0.0, 1.0, DENSE)[:, None] * delta * np.eye(3)[joint]


def _clearance(env: GripperEnv, q: np.ndarray) -> float:
    """Shapely distance from the robot at ``q`` to the obstacles and from link 1 to the gripper."""
    robot = [shapely.Polygon(box.vertices()) for box in env.robot.shapes(q)]
    obstacles = [shapely.Polygon(box.vertices()) for box in shapes_from_boxes(env.obstacles)]
    distances = [part.distance(obstacle) for part in robot for obstacle in obstacles]
    distances += [robot[0].distance(part) for part in robot[2:]]
    return min(distances)


def _random_steps(rng: np.random.Generator, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return rng.uniform(0.0, 2.0 * math.pi, (count, 3)), rng.integers(0, 3, count), rng.uniform(-0.4, 0.4, count)


def test_no_step_found_free_collides_in_a_dense_fcl_sweep() -> None:
    env = resolve_gripper_env("cluttered")
    oracle = FclGripperChecker(env)
    starts, joints, deltas = _random_steps(np.random.default_rng(5), 150)
    verdicts = check_joint_steps(env, starts, joints, deltas)
    swept_free = np.array([all(oracle.is_free(q) for q in _sweep(s, j, d)) for s, j, d in zip(starts, joints, deltas)])
    assert 20 < np.count_nonzero(verdicts == StepVerdict.FREE) < 130  # both outcomes well represented
    assert not np.any((verdicts == StepVerdict.FREE) & ~swept_free)
    # A blocked verdict names a colliding configuration; the sweep finds one for all but grazing steps.
    assert np.mean(swept_free[verdicts == StepVerdict.BLOCKED]) < 0.05
    assert not np.any(verdicts == StepVerdict.UNDECIDED)


def test_steps_with_clearance_to_spare_are_proven_free() -> None:
    env = resolve_gripper_env("one_box")
    starts, joints, deltas = _random_steps(np.random.default_rng(8), 60)
    verdicts = check_joint_steps(env, starts, joints, deltas)
    for start, joint, delta, verdict in zip(starts, joints, deltas, verdicts):
        if min(_clearance(env, q) for q in _sweep(start, joint, delta)[::20]) > 0.05:
            assert verdict == StepVerdict.FREE


def test_a_zero_step_checks_its_configuration() -> None:
    env = resolve_gripper_env("cluttered")
    oracle = FclGripperChecker(env)
    q = np.random.default_rng(2).uniform(0.0, 2.0 * math.pi, (200, 3))
    verdicts = check_joint_steps(env, q, np.zeros(200, dtype=np.int64), np.zeros(200))
    np.testing.assert_array_equal(verdicts == StepVerdict.FREE, [oracle.is_free(row) for row in q])


def test_self_collision_counts_only_when_asked() -> None:
    empty = resolve_gripper_env("empty")
    folded = np.array([[0.0, math.pi - 0.3, 0.0]])  # link 2 folded back over link 1: the gripper hits it
    assert FclGripperChecker(empty).self_hit(folded[0])
    assert check_joint_steps(empty, folded, np.array([1]), np.array([0.1]))[0] == StepVerdict.BLOCKED
    assert check_joint_steps(empty, folded, np.array([1]), np.array([0.1]), self_collision=False)[0] == StepVerdict.FREE


def test_an_exhausted_evaluation_budget_leaves_steps_undecided() -> None:
    env = resolve_gripper_env("cluttered")
    starts, joints, deltas = _random_steps(np.random.default_rng(5), 50)
    verdicts = check_joint_steps(env, starts, joints, deltas, max_evaluations=100)
    assert np.any(verdicts == StepVerdict.UNDECIDED)
    assert not np.any((verdicts == StepVerdict.FREE) & (check_joint_steps(env, starts, joints, deltas) != StepVerdict.FREE))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"starts": np.zeros((2, 2))}, r"starts: .*\(None, 3\)|starts: expected"),
        ({"joints": np.array([0, 3])}, "joints: expected 2 joint indices in 0..2"),
        ({"joints": np.array([0.0, 1.0])}, "joints: expected 2 joint indices"),
        ({"deltas": np.array([0.1, np.nan])}, "deltas"),
        ({"max_evaluations": 0}, "max_evaluations: expected a positive integer"),
        ({"self_collision": "yes"}, "self_collision: expected True or False"),
        ({"env": "cluttered"}, "env: expected a GripperEnv"),
    ],
)
def test_bad_steps_rejected(kwargs: dict[str, object], message: str) -> None:
    arguments: dict[str, object] = {"env": THIN_POSTS, "starts": np.zeros((2, 3)), "joints": np.array([0, 1]), "deltas": np.array([0.1, 0.2])}
    arguments.update(kwargs)
    with pytest.raises(InputError, match=message):
        check_joint_steps(**arguments)  # type: ignore[arg-type]


def test_posts_a_coarse_grid_steps_over_keep_the_two_sides_apart() -> None:
    # Oracle: link 1 alone hits a post at every q1 within 0.02 rad of the post's direction,
    # so q1 = 0 and q1 = pi are in different free components whatever the other joints do.
    oracle = FclGripperChecker(GripperEnv(THIN_POSTS.robot, THIN_POSTS.obstacles))
    for post in THIN_POSTS.obstacles:
        direction = math.atan2(post[1], post[0])
        for q1 in direction + np.linspace(-0.02, 0.02, 9):
            for q2, q3 in np.random.default_rng(0).uniform(0.0, 2.0 * math.pi, (10, 2)):
                assert oracle.obstacle_hits([q1, q2, q3])
    grid = cspace_grid(THIN_POSTS, 16)
    start, goal = [0.0, 1.5, 1.0], [math.pi, 1.5, 1.0]
    assert grid_path(grid.free, start, goal).connected  # the grid alone leaks across the posts
    answer = connect_configurations(THIN_POSTS, grid, start, goal)
    assert not answer.connected and answer.blocked_steps > 0
    assert "different free components" in answer.reason


def test_every_step_of_a_connected_path_passes_a_dense_fcl_sweep() -> None:
    env = resolve_gripper_env("cluttered")
    grid = cspace_grid(env, 40)
    answer = connect_configurations(env, grid, [0.0, 1.5, 1.0], [math.pi, 1.5, 1.0])
    assert answer.connected and len(answer.cells) > 2
    oracle = FclGripperChecker(env)
    angles = 2.0 * math.pi * answer.cells / 40.0
    for a, b in zip(angles[:-1], angles[1:]):
        delta = np.mod(b - a + math.pi, 2.0 * math.pi) - math.pi
        joint = int(np.argmax(np.abs(delta)))
        assert all(oracle.is_free(q) for q in _sweep(a, joint, float(delta[joint])))


def test_a_configuration_in_collision_is_not_connected_even_when_its_cell_is_free() -> None:
    grid = cspace_grid(THIN_POSTS, 16)
    into_post = [math.atan2(0.9802, -0.198), 0.0, 0.0]  # link 1 through the first post
    assert FclGripperChecker(THIN_POSTS).obstacle_hits(into_post)
    answer = connect_configurations(THIN_POSTS, grid, into_post, [math.pi, 1.5, 1.0])
    assert not answer.connected
    assert answer.reason == "the start configuration is in collision"
