"""Exact start and goal for the lattice: any start heading, goals off the lattice, blocked connections.

The oracle for where the wheel commands take the robot is this file's own
integration of the unicycle equations (closed-form arcs, written out here, not
``DiffDrive.propagate``); collisions along that trajectory are checked with
python-fcl at dense samples.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from motionlab.geometry.footprint_fcl import FclFootprint
from motionlab.geometry.shapes import Disk, Pose2, Rectangle
from motionlab.planning.lattice.connections import GOAL_TOLERANCE, connect_to_goal, lattice_heading_candidates, turn_onto_lattice
from motionlab.planning.lattice.search import LatticeOptions, lattice_search
from motionlab.planning.lattice.wheel_commands import dd_path_follow
from motionlab.planning.problem import Scenario
from motionlab.scenarios.ddrive.room import load_ddrive_scenario
from motionlab.scenarios.problems.robot_kinds import cspace_for
from motionlab.robots.diff_drive import DiffDrive

FOOTPRINT = np.array([[-0.25, -0.25], [0.3, -0.25], [0.35, 0.0], [0.3, 0.25], [-0.25, 0.25]])
ROBOT = DiffDrive(0.4, 0.2, FOOTPRINT, max_wheel_speed=3.0)
SAMPLES_PER_COMMAND = 60


def _scenario(workspace, obstacles, start, goal) -> Scenario:
    names = tuple(f"o{i}" for i in range(len(obstacles)))
    return Scenario("t", workspace, ROBOT, tuple(obstacles), names, np.array(start, float), np.array(goal, float))


def _arc(pose: np.ndarray, vl: float, vr: float, t: float, robot: DiffDrive) -> np.ndarray:
    """The unicycle after ``t`` s of constant wheel speeds: a straight line or a circular arc about the ICC."""
    x, y, theta = pose
    v = robot.wheel_radius * (vl + vr) / 2.0
    omega = robot.wheel_radius * (vr - vl) / robot.wheel_base
    if omega == 0.0:
        return np.array([x + v * t * math.cos(theta), y + v * t * math.sin(theta), theta])
    radius = v / omega
    turned = theta + omega * t
    return np.array([x + radius * (math.sin(turned) - math.sin(theta)), y - radius * (math.cos(turned) - math.cos(theta)), turned])


def _simulate(start: np.ndarray, commands, robot: DiffDrive) -> tuple[np.ndarray, np.ndarray]:
    """End pose and dense samples (including every knot) of executing ``commands`` from ``start``."""
    pose, samples = np.asarray(start, float), [np.asarray(start, float)]
    for vl, vr, dt in commands:
        samples += [_arc(pose, vl, vr, t, robot) for t in np.linspace(0.0, dt, SAMPLES_PER_COMMAND)[1:]]
        pose = _arc(pose, vl, vr, dt, robot)
    return pose, np.array(samples)


def _assert_executes_to_goal(scenario: Scenario, options: LatticeOptions = LatticeOptions()) -> None:
    result = lattice_search(scenario, options)
    assert result.status == "solved" and result.note == ""
    np.testing.assert_array_equal(result.path[0][:2], scenario.start[:2])
    assert abs(math.remainder(result.path[0][2] - scenario.start[2], 2 * math.pi)) <= 1e-12
    commands = dd_path_follow(result.path, scenario.robot)
    end, samples = _simulate(scenario.start, commands, scenario.robot)
    assert math.hypot(*(end[:2] - scenario.goal[:2])) <= 1e-6
    assert result.goal_error <= GOAL_TOLERANCE
    if not math.isnan(scenario.goal[2]):
        assert abs(math.remainder(end[2] - scenario.goal[2], 2 * math.pi)) <= 1e-6
    oracle = FclFootprint(scenario.robot.footprint, scenario.obstacles, scenario.obstacle_names)
    assert not any(oracle.collides(q) for q in samples)
    assert result.cost == pytest.approx(cspace_for(scenario).path_length(result.path))


@pytest.mark.parametrize(
    ("start", "goal"),
    [
        ([0.0, 0.0, 0.0], [3.23, 1.27]),  # the goal, 0.042 from the lattice cell (3.2, 1.3)
        ([0.0, 0.0, 0.0], [3.2, 1.3]),  # on the lattice: no final motion
        ([0.0, 0.0, 0.7], [3.87, 1.61]),  # start heading off the lattice, goal off it
        ([0.35, 0.2, -2.9], [4.41, 0.93, 1.1]),  # fixed goal heading off the lattice too
        ([1.13, 1.95, 3.0], [0.61, 0.37]),
    ],
)
def test_kitchen_wheel_commands_end_at_the_exact_goal(start, goal):
    room = load_ddrive_scenario()
    scenario = Scenario(room.name, room.workspace, room.robot, room.obstacles, room.obstacle_names,
                        np.array(start, float), room.robot.validate_configuration(goal, "goal"))
    _assert_executes_to_goal(scenario)


@pytest.mark.parametrize("headings", [4, 8])
@pytest.mark.parametrize("seed", range(4))
def test_random_off_lattice_starts_and_goals_in_an_empty_room(headings, seed):
    rng = np.random.default_rng(seed)
    start = [*rng.uniform(0.5, 2.5, 2), rng.uniform(-math.pi, math.pi)]
    goal = rng.uniform(0.5, 2.5, 2)
    _assert_executes_to_goal(_scenario(Rectangle(0, 0, 3, 3), [], start, goal), LatticeOptions(resolution=0.1, headings=headings))


def _corridor(start, goal, walls=()) -> Scenario:
    """Only the row y = 0.1 fits the footprint, and only at headings 0 and pi: no turning."""
    sides = [Rectangle(0.0, 0.38, 2.0, 0.6), Rectangle(0.0, -0.4, 2.0, -0.18)]
    return _scenario(Rectangle(0, 0, 2, 0.2), [*sides, *walls], start, goal)


def test_a_blocked_final_motion_from_the_nearest_cell_is_tried_from_farther_cells():
    # From the nearest cell (0.5, 0.1) the goal (0.53, 0.12) needs a 34-degree turn the corridor forbids;
    # from a cell farther along the row the bearing differs from the row's by a few degrees, which fits.
    scenario = _corridor([1.0, 0.1, 0.0], [0.53, 0.12, 0.0])
    assert connect_to_goal(cspace_for(scenario), np.array([0.5, 0.1, 0.0]), scenario.goal) is None
    _assert_executes_to_goal(scenario)
    assert math.hypot(*(lattice_search(scenario).path[-2][:2] - [0.5, 0.1])) > 0.2


def test_a_goal_at_the_end_of_a_robot_wide_corridor_is_reached():
    # The outside tester's case: a corridor 0.52 wide for a 0.4-wide, 0.6-long robot. The cell nearest the goal
    # cannot turn onto its bearing, the cells a few back can; one final motion from there reaches the goal.
    robot = DiffDrive(0.35, 0.1, np.array([[-0.2, -0.2], [0.4, -0.2], [0.4, 0.2], [-0.2, 0.2]]), max_wheel_speed=4.0)
    walls = (Rectangle(1.5, 0.0, 4.5, 0.99), Rectangle(1.5, 1.51, 4.5, 3.0))
    scenario = Scenario("corridor", Rectangle(0, 0, 5, 3), robot, walls, ("low", "high"), np.array([0.5, 1.2, 0.0]), np.array([3.03, 1.25, np.nan]))
    _assert_executes_to_goal(scenario)


def test_a_finer_lattice_does_not_give_a_longer_path():
    room = load_ddrive_scenario()
    scenario = Scenario(room.name, room.workspace, room.robot, room.obstacles, room.obstacle_names, room.start, np.array([3.87, 1.61, np.nan]))
    coarse, fine = (lattice_search(scenario, LatticeOptions(resolution=r)) for r in (0.1, 0.05))
    assert coarse.status == fine.status == "solved"
    assert fine.cost <= coarse.cost + 1e-9


def test_unreachable_goal_cell_but_the_goal_is_reached_from_the_closest_cell():
    # The nose (0.35 ahead) hits the end wall at the goal's nearest cell x = 1.1, but not at the goal x = 1.07.
    scenario = _corridor([0.5, 0.1, 0.0], [1.07, 0.1], walls=[Rectangle(1.43, -0.4, 2.0, 0.6)])
    _assert_executes_to_goal(scenario)
    assert lattice_search(scenario).cost == pytest.approx(0.57)  # straight along the row, from whichever vertex


@pytest.mark.parametrize(
    ("heading", "headings", "expected"),
    [(0.0, 8, [0]), (0.3, 8, [0, 1]), (0.5, 8, [1, 0]), (-0.3, 8, [0, 7]), (2 * math.pi, 8, [0]), (3.0, 4, [2, 1])],
)
def test_lattice_heading_candidates_nearer_first(heading, headings, expected):
    assert lattice_heading_candidates(heading, headings) == expected


def _pebble_on_corner_arc(corner: np.ndarray, heading: float) -> Disk:
    """A pebble where the footprint ``corner`` is when the robot at (1, 1) has ``heading``."""
    rho, phi = float(np.hypot(*corner)), float(np.arctan2(corner[1], corner[0]))
    return Disk(0.002, Pose2(1.0 + rho * math.cos(phi + heading), 1.0 + rho * math.sin(phi + heading)))


@pytest.mark.parametrize(
    ("pebbles", "expected"),
    [
        ((), 0),  # turn -0.3 rad to heading 0, the nearer one
        ((0.15,), 1),  # the right front corner sweeps a pebble turning to 0: turn +0.49 rad to 45 degrees
        ((0.15, 0.55), None),  # and the left front corner one turning to 45 degrees
    ],
)
def test_start_turn_is_swept_and_falls_back_to_the_other_heading(pebbles, expected):
    stones = [_pebble_on_corner_arc(FOOTPRINT[k], a) for k, a in zip((1, 3), pebbles)]
    scenario = _scenario(Rectangle(0, 0, 2, 2), stones, [1.0, 1.0, 0.3], [1.6, 1.4])
    oracle = FclFootprint(FOOTPRINT, scenario.obstacles, scenario.obstacle_names)
    for k, blocked in ((0, len(pebbles) >= 1), (1, len(pebbles) >= 2)):  # the dense-sampled truth
        turn = np.linspace(0.3, k * math.pi / 4, 400)
        assert any(oracle.collides(np.array([1.0, 1.0, t])) for t in turn) == blocked
    assert turn_onto_lattice(cspace_for(scenario), scenario.start, 8) == expected
    result = lattice_search(scenario)
    if expected is None:
        assert result.status == "unreachable" and len(result.path) == 1 and "turn in place" in result.note
    else:
        np.testing.assert_allclose(result.path[1], [1.0, 1.0, expected * math.pi / 4], atol=1e-12)
        _assert_executes_to_goal(scenario)


def test_headings_beyond_pi_are_the_same_headings():
    # 3 pi / 2 is a course's "facing down" and 7 rad is 7 - 2 pi; both used to be refused as outside [-pi, pi].
    scenario = _scenario(Rectangle(0, 0, 3, 3), [], [0.5, 0.5, 1.5 * math.pi], [2.4, 2.1, 7.0])
    assert scenario.start[2] == pytest.approx(-0.5 * math.pi) and scenario.goal[2] == pytest.approx(7.0 - 2 * math.pi)
    _assert_executes_to_goal(scenario)


def _steer_cost(start: np.ndarray, goal_xy: np.ndarray, wheel_base: float) -> float:
    """Closed form: the cheaper of facing the goal or backing onto it, then driving; no final turn."""
    offset = goal_xy - start[:2]
    bearing = math.atan2(offset[1], offset[0])
    turn = min(abs(math.remainder(bearing - start[2], 2 * math.pi)), abs(math.remainder(bearing + math.pi - start[2], 2 * math.pi)))
    return 0.5 * wheel_base * turn + math.hypot(*offset)


@pytest.mark.parametrize(
    ("goal", "expected"),
    [
        ([1.0, 1.0, 0.3], 0.0),  # the goal is the start: nothing to do
        ([1.0, 1.0], 0.0),  # the start's position, heading free
        ([1.03, 1.02], _steer_cost(np.array([1.0, 1.0, 0.3]), np.array([1.03, 1.02]), ROBOT.wheel_base)),  # the same cell
    ],
)
def test_a_start_beside_the_goal_goes_straight_there(goal, expected):
    # Off the lattice heading 0.3, the robot used to turn onto the lattice (and, for a fixed goal heading, back).
    scenario = _scenario(Rectangle(0, 0, 3, 3), [Disk(0.3, Pose2(2.0, 2.0))], [1.0, 1.0, 0.3], goal)
    result = lattice_search(scenario)
    assert result.status == "solved" and result.cost == pytest.approx(expected, abs=1e-12)
    assert len(result.path) == (1 if expected == 0.0 else 2)
    if expected:
        _assert_executes_to_goal(scenario)
