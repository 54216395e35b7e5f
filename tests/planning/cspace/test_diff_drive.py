"""The differential drive's SE(2) C-space: fcl agreement, sound swept edges, OMPL planning re-verified."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from motionlab.geometry.footprint_fcl import FclFootprint
from motionlab.geometry.errors import InputError
from motionlab.geometry.errors import ScenarioError
from motionlab.scenarios.problems.robot_kinds import cspace_for
from motionlab.planning.lattice.wheel_commands import commands_are_free, dd_path_follow
from motionlab.planning.ompl.options import PlanOptions
from motionlab.scenarios.problems.plan import plan
from motionlab.planning.ompl.planners import PLANNERS
from motionlab.planning.problem import Scenario
from motionlab.geometry.shapes import Disk, Pose2, Rectangle
from motionlab.robots.diff_drive import DiffDrive
from motionlab.planning.cspace import diff_drive
from motionlab.planning.cspace.diff_drive import SE2CSpace
from motionlab.robots.diff_drive import steer
from motionlab.scenarios.ddrive.room import ROOM_FILE, load_ddrive_scenario
from motionlab.scenarios.problems.toml_format import ScenarioFileError, load_scenario
from tests.conftest import SPIN_POSE, pebble_spin_room


@pytest.fixture(scope="module")
def room():
    return load_ddrive_scenario()


@pytest.fixture(scope="module")
def space(room):
    return cspace_for(room)


def _oracle(room) -> FclFootprint:
    return FclFootprint(room.robot.footprint, room.obstacles, room.obstacle_names)


def _dense_motion(q0: np.ndarray, q1: np.ndarray, step: float = 0.005) -> np.ndarray:
    """Poses along the turn-drive-turn motion; no footprint point (radius <= 0.4) moves more than ``step`` between them."""
    m = steer(q0, q1)
    pieces = []
    for start, turn in ((q0, m.turn_first), (np.array([q1[0], q1[1], m.heading]), m.turn_last)):
        t = np.linspace(0.0, 1.0, max(2, math.ceil(abs(turn) * 0.4 / step) + 1))
        pieces.append(np.column_stack([np.full((len(t), 2), start[:2]), start[2] + t * turn]))
    t = np.linspace(0.0, 1.0, max(2, math.ceil(abs(m.distance) / step) + 1))
    drive = np.column_stack([q0[0] + t * (q1[0] - q0[0]), q0[1] + t * (q1[1] - q0[1]), np.full(len(t), m.heading)])
    return np.vstack([pieces[0], drive, pieces[1]])


def test_room_start_is_valid_and_goal_heading_is_free(room, space):
    assert space.is_valid(room.start)
    assert np.isnan(room.goal[2])
    goal = space.resolve(room.goal)
    np.testing.assert_allclose(goal[:2], [3.2, 1.3])
    assert space.is_valid(goal)


def test_is_valid_agrees_with_fcl(room, space):
    oracle = _oracle(room)
    rng = np.random.default_rng(4)
    poses = rng.uniform(space.low - [0.2, 0.2, 0.0], space.high + [0.2, 0.2, 0.0], size=(1500, 3))
    inside = room.workspace.contains(poses[:, :2])
    expected = [bool(ok) and not oracle.collides(q) for q, ok in zip(poses, inside)]
    assert [space.is_valid(q) for q in poses] == expected
    assert 0.2 < np.mean(expected) < 0.9
    clearance = space.state_clearance(poses)
    np.testing.assert_array_equal(clearance >= 0, expected)


SQUARE = np.array([[-0.2, -0.2], [0.3, -0.2], [0.3, 0.2], [-0.2, 0.2]])
"""A footprint whose faces at the pose (1, 1, 0) lie on x = 0.8, x = 1.3, y = 0.8 and y = 1.2, exactly."""


def _shapely_gap(footprint: shapely.Polygon, obstacle: Rectangle | Disk) -> float:
    if isinstance(obstacle, Disk):
        return footprint.distance(shapely.Point(obstacle.pose.x, obstacle.pose.y)) - obstacle.radius
    return footprint.distance(shapely.box(obstacle.xmin, obstacle.ymin, obstacle.xmax, obstacle.ymax))


@pytest.mark.parametrize(
    ("obstacle", "away"),
    [
        (Rectangle(0.0, 1.2, 3.0, 2.0), (0.0, -1.0)),  # a wall on the footprint's top face
        (Rectangle(0.0, 0.0, 3.0, 0.8), (0.0, 1.0)),  # on its bottom face
        (Rectangle(0.0, 0.0, 0.8, 3.0), (1.0, 0.0)),  # on its back face
        (Rectangle(1.3, 0.0, 3.0, 3.0), (-1.0, 0.0)),  # on its front face
        (Disk(0.1, Pose2(1.4, 1.0)), (-1.0, 0.0)),  # a disk on the front face
        (Disk(0.1, Pose2(1.0, 1.3)), (0.0, -1.0)),  # a disk on the top face
    ],
)
def test_touching_is_a_collision_on_every_side_for_states_and_motions(obstacle, away):
    scenario = Scenario(
        "touch", Rectangle(0, 0, 3, 3), DiffDrive(0.4, 0.1, SQUARE), (obstacle,), ("o",), np.array([1.0, 1.01, 0.0]), np.array([1.0, 0.99, 0.0])
    )
    space = SE2CSpace(scenario)
    pose = np.array([1.0, 1.0, 0.0])
    assert abs(_shapely_gap(shapely.Polygon(SQUARE + pose[:2]), obstacle)) < 1e-12  # the oracle: they touch
    assert not space.is_valid(pose)
    assert "obstacle 'o'" in (space.explain_invalid(pose) or "")
    assert not space.is_motion_valid(pose, pose)
    moved = pose + 0.01 * np.array([*away, 0.0])
    assert space.is_valid(moved) and space.is_motion_valid(moved, moved)


def test_motion_check_is_sound_against_dense_fcl(room, space):
    """No edge judged valid touches an obstacle at any densely sampled pose of its turn-drive-turn motion."""
    oracle = _oracle(room)
    rng = np.random.default_rng(5)
    a = space.sample_free(rng, 400)
    b = np.clip(a + rng.uniform(-0.6, 0.6, size=a.shape), space.low, space.high)
    verdicts = []
    for q0, q1 in zip(a, b):
        valid = space.is_motion_valid(q0, q1)
        dense_free = space.is_valid(q1) and not any(oracle.collides(q) for q in _dense_motion(q0, q1))
        assert not (valid and not dense_free)
        verdicts.append((valid, dense_free))
    agree = np.mean([v == d for v, d in verdicts])
    assert agree > 0.97 and any(v for v, _ in verdicts) and not all(v for v, _ in verdicts)


def test_path_metrics_are_wheel_travel(space):
    path = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, math.pi / 2], [1.0, 0.5, math.pi / 2]])
    assert space.path_length(path) == pytest.approx(1.0 + 0.2 * math.pi / 2 + 0.5)
    assert space.path_turning(path) == pytest.approx(math.pi / 2)


def test_explain_invalid_names_the_obstacle(space):
    assert "table" in space.explain_invalid(np.array([2.3, 1.2, 0.0]))
    assert "outside the workspace" in space.explain_invalid(np.array([5.5, 1.0, 0.0]))


def _room_text(**replace: str) -> str:
    text = ROOM_FILE.read_text()
    for old, new in replace.items():
        text = text.replace(old, new)
    return text


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("start = [0.0, 0.0, 0.0]", "start = [2.3, 1.2, 0.0]", "start is invalid: the footprint .* collides with obstacle 'table'"),
        ("goal = [3.2, 1.3]", "goal = [6.0, 1.3]", "goal is invalid: position \\(6, 1.3\\) is outside the workspace"),
        ("goal = [3.2, 1.3]", "goal = [2.3, 1.2]", "collides at every heading"),
        ("wheel_base = 0.4", "wheel_base = 0.0", "robot.wheel_base: expected a positive number"),
        ("wheel_radius = 0.2", "wheel_radius = -0.2", "robot.wheel_radius: expected a positive number"),
        ("max_wheel_speed = 3.0", "max_wheel_speed = 3.0\nspeed = 1", "unknown keys for kind 'diff_drive': speed"),
    ],
)
def test_bad_room_files_get_clear_errors(tmp_path, old, new, message):
    path = tmp_path / "bad.toml"
    path.write_text(_room_text(**{old: new}))
    with pytest.raises(ScenarioFileError, match=f"bad.toml: .*{message}"):
        load_scenario(path)


def test_discrete_motion_check_is_refused(room):
    with pytest.raises(InputError, match="motion_check='exact'"):
        plan(room, "rrtconnect", time_limit=1.0, options=PlanOptions(motion_check="discrete"))


def test_scenario_error_is_raised_for_a_colliding_start(room):
    bad = Scenario("bad", room.workspace, room.robot, room.obstacles, room.obstacle_names, np.array([2.3, 1.2, 0.0]), room.goal)
    with pytest.raises(ScenarioError, match="table"):
        cspace_for(bad)


@pytest.mark.parametrize("planner", sorted(PLANNERS))
def test_ompl_planners_solve_the_room_and_paths_reverify(room, space, planner):
    # optimizing planners stop at their first solution too: this test is about the path, not its cost
    result = plan(room, planner, time_limit=20.0, options=PlanOptions(stop_at_first_solution=True))
    assert result.solved
    path = result.path
    np.testing.assert_allclose(path[0], room.start, atol=1e-9)
    np.testing.assert_allclose(path[-1][:2], room.goal[:2], atol=1e-9)
    oracle = _oracle(room)
    for q0, q1 in zip(path[:-1], path[1:]):
        assert not any(oracle.collides(q) for q in _dense_motion(q0, q1, step=0.01))
    commands = dd_path_follow(path, room.robot)
    assert commands_are_free(space, path[0], commands)
    assert result.length == pytest.approx(space.path_length(path))


def test_a_free_goal_heading_is_a_set_of_goal_states(room, space):
    goals = space.goal_configurations(room.goal)
    oracle = _oracle(room)
    assert len(goals) > 1
    np.testing.assert_allclose(goals[:, :2], np.tile(room.goal[:2], (len(goals), 1)))
    assert not any(oracle.collides(q) for q in goals)
    assert len(np.unique(np.round(goals[:, 2], 9))) == len(goals)
    fixed = np.array([room.goal[0], room.goal[1], 0.5])
    np.testing.assert_array_equal(space.goal_configurations(fixed), fixed[None])


def test_ompl_paths_end_at_one_of_the_free_goal_headings(room, space):
    result = plan(room, "rrtconnect", time_limit=10.0)
    assert result.solved
    headings = space.goal_configurations(room.goal)[:, 2]
    assert np.min(np.abs(np.angle(np.exp(1j * (headings - result.path[-1][2]))))) < 1e-9



def _shapely_spin_clearance(scenario: Scenario, pose: np.ndarray, turn: float, step: float) -> float:
    """The oracle: the least shapely gap between the footprint and any obstacle at headings ``step`` rad apart along the turn."""
    obstacles = [shapely.Point(*o.center).buffer(o.radius, quad_segs=256) if isinstance(o, Disk) else shapely.Polygon(o.vertices())
                 for o in scenario.obstacles]
    best = math.inf
    for heading in pose[2] + np.linspace(0.0, turn, max(2, math.ceil(abs(turn) / step) + 1)):
        c, s = math.cos(heading), math.sin(heading)
        footprint = shapely.Polygon(scenario.robot.footprint @ np.array([[c, s], [-s, c]]) + pose[:2])
        best = min(best, *(footprint.distance(o) for o in obstacles))
    return best


def test_an_exact_spin_clears_what_the_conservative_turning_test_over_reaches():
    """The pebble is 0.0002 outside the corners' circle, where the conservative test's stepped hulls reach past it."""
    scenario = pebble_spin_room(0.0002)
    space = SE2CSpace(scenario)
    assert space.kernel.rotation_hits(SPIN_POSE[None], np.array([math.pi / 4]))[0, 0]  # conservative: refused
    assert _shapely_spin_clearance(scenario, SPIN_POSE, math.pi / 4, 1e-4) > 1e-4  # the oracle: free
    assert space.is_spin_free(SPIN_POSE, math.pi / 4)
    assert space.is_spin_free(SPIN_POSE + [0.0, 0.0, math.pi / 4], -math.pi / 4)  # turning back
    blocked = pebble_spin_room(-0.001)
    assert _shapely_spin_clearance(blocked, SPIN_POSE, math.pi / 4, 1e-3) == 0.0
    assert not SE2CSpace(blocked).is_spin_free(SPIN_POSE, math.pi / 4)


def test_exact_spins_agree_with_shapely_in_the_room(room, space):
    """Every spin proven free is free at every densely checked heading, and every spin through a collision is refused."""
    rng = np.random.default_rng(12)
    poses = space.sample_free(rng, 1500)
    poses = poses[space.state_clearance(poses) < 0.1][:100]  # near obstacles, where spins are decided narrowly
    turns = rng.uniform(-math.pi, math.pi, len(poses))
    step = 0.01
    verdicts = []
    for pose, turn in zip(poses, turns):
        free = space.is_spin_free(pose, turn)
        clearance = _shapely_spin_clearance(room, pose, turn, step)
        if clearance == 0.0:
            assert not free  # a colliding heading inside the turn
        elif clearance > room.robot.radius * step:
            assert free  # between two checked headings nothing moves farther than radius * step / 2
        verdicts.append(free)
    assert 0.2 < np.mean(verdicts) < 0.9


@pytest.mark.parametrize(("gap", "free"), [(0.0002, True), (-0.001, False)])
def test_a_spin_gets_the_same_answer_however_it_is_split(gap: float, free: bool):
    space = SE2CSpace(pebble_spin_room(gap))
    assert space.is_spin_free(SPIN_POSE, math.pi / 4) is free
    for first in np.linspace(0.05, 0.75, 8):
        halves = space.is_spin_free(SPIN_POSE, first), space.is_spin_free(SPIN_POSE + [0.0, 0.0, first], math.pi / 4 - first)
        assert all(halves) is free


def test_a_spin_still_undecided_after_the_evaluation_cap_is_blocked(monkeypatch, caplog):
    space = SE2CSpace(pebble_spin_room(0.0002))  # free, but only after many sub-turns near the pebble
    monkeypatch.setattr(diff_drive, "SPIN_MAX_EVALUATIONS", 3)
    assert not space.is_spin_free(SPIN_POSE, math.pi / 4)
    assert "still undecided after 3 fcl queries: counted as blocked" in caplog.text


@pytest.mark.parametrize(("pose", "turn"), [([1.5, math.nan, 0.0], 0.1), (SPIN_POSE, math.inf), (SPIN_POSE, math.nan), ([3.5, 1.5, 0.0], 0.1)])
def test_a_spin_from_a_non_finite_or_outside_pose_is_not_free(pose, turn):
    assert not SE2CSpace(pebble_spin_room(0.1)).is_spin_free(pose, turn)


@pytest.mark.parametrize(("pose", "turn", "message"), [
    ([1.5, 1.5], 0.1, "pose: expected one pose"),
    (SPIN_POSE, "a lot", "turn"),
    (SPIN_POSE, [0.1, 0.2], "turn: expected one angle"),
])
def test_spin_checks_name_bad_input(pose, turn, message):
    with pytest.raises(InputError, match=message):
        SE2CSpace(pebble_spin_room(0.1)).is_spin_free(pose, turn)
