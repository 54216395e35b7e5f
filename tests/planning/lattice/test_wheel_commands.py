"""Wheel-command following: exact round trips through every vertex, merging, limits, swept safety."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.geometry.errors import InputError
from motionlab.scenarios.problems.robot_kinds import cspace_for
from motionlab.planning.lattice.wheel_commands import DEFAULT_WHEEL_SPEED, commands_are_free, dd_path_follow, follow_plan
from motionlab.planning.lattice.search import LatticeOptions, lattice_search
from motionlab.planning.cspace.diff_drive import SE2CSpace
from motionlab.planning.problem import Scenario
from motionlab.robots.diff_drive import DiffDrive
from motionlab.robots.gripper import Gripper
from motionlab.scenarios.ddrive.room import load_ddrive_scenario
from tests.conftest import SPIN_POSE, pebble_spin_room

FOOTPRINT = [[-0.25, -0.25], [0.3, -0.25], [0.35, 0.0], [0.3, 0.25], [-0.25, 0.25]]
ROBOT = DiffDrive(0.4, 0.2, FOOTPRINT)
LIMITED = DiffDrive(0.4, 0.2, FOOTPRINT, max_wheel_speed=3.0)


def _assert_round_trip(robot: DiffDrive, path: np.ndarray) -> None:
    plan = follow_plan(path, robot)
    simulated = robot.trajectory(path[0], plan.commands, plan.vertex_times)
    np.testing.assert_allclose(simulated[:, :2], path[:, :2], atol=1e-6)
    np.testing.assert_allclose(np.cos(simulated[:, 2]), np.cos(path[:, 2]), atol=1e-6)
    np.testing.assert_allclose(np.sin(simulated[:, 2]), np.sin(path[:, 2]), atol=1e-6)


pose = st.tuples(st.floats(-3, 3), st.floats(-3, 3), st.floats(-math.pi, math.pi))


@settings(max_examples=60, deadline=None)
@given(st.lists(pose, min_size=1, max_size=8))
def test_round_trip_through_every_vertex_of_any_path(poses):
    _assert_round_trip(LIMITED, np.array(poses))


@pytest.fixture(scope="module")
def room():
    return load_ddrive_scenario()


@pytest.mark.parametrize("headings", [4, 8])
def test_lattice_path_round_trip_and_swept_trajectory_is_free(room, headings):
    result = lattice_search(room, LatticeOptions(resolution=0.1, headings=headings, edge_check="swept"))
    assert result.status == "solved"
    _assert_round_trip(room.robot, result.path)
    commands = dd_path_follow(result.path, room.robot)
    assert commands_are_free(cspace_for(room), result.path[0], commands)
    final = room.robot.simulate(result.path[0], commands)[-1]
    np.testing.assert_allclose(final[:2], [3.2, 1.3], atol=1e-6)


def test_consecutive_identical_motions_are_merged():
    path = np.array([[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.2, 0, math.pi / 4], [0.2, 0, math.pi / 2], [0.2, 0.1, math.pi / 2]])
    w = DEFAULT_WHEEL_SPEED
    commands = dd_path_follow(path, ROBOT)
    expected = [(w, w, 0.2 / (0.2 * w)), (-w, w, (math.pi / 2) * 0.2 / (0.2 * w)), (w, w, 0.1 / (0.2 * w))]
    assert len(commands) == 3
    for got, want in zip(commands, expected):
        assert got == pytest.approx(want)


def test_wheel_speed_limit_is_respected():
    path = np.array([[0, 0, 0], [1.0, 1.0, 2.0], [0.0, 2.0, -1.0]])
    commands = dd_path_follow(path, LIMITED)
    assert max(max(abs(vl), abs(vr)) for vl, vr, _ in commands) == pytest.approx(3.0)
    slow = dd_path_follow(path, LIMITED, wheel_speed=1.5)
    assert sum(c[2] for c in slow) == pytest.approx(2 * sum(c[2] for c in commands))
    with pytest.raises(InputError, match="exceeds the robot's limit 3"):
        dd_path_follow(path, LIMITED, wheel_speed=4.0)


def test_backward_drive_uses_negative_wheel_speeds():
    commands = dd_path_follow(np.array([[1.0, 0.0, 0.0], [0.5, 0.0, 0.0]]), ROBOT)
    assert len(commands) == 1 and commands[0][0] == commands[0][1] < 0


@pytest.mark.parametrize("bad", [np.zeros((0, 3)), np.zeros((3, 2)), [[0, 0, float("nan")]]])
def test_malformed_paths_are_rejected(bad):
    with pytest.raises(InputError, match="path"):
        dd_path_follow(bad, ROBOT)


def test_a_robot_of_another_kind_is_refused_by_name():
    with pytest.raises(InputError, match="^robot: expected a DiffDrive, got Gripper"):
        dd_path_follow([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], Gripper(0.0, 0.0, 1.0, 1.0))  # type: ignore[arg-type]


def test_curving_commands_cannot_be_sweep_checked(room):
    with pytest.raises(InputError, match="only spins"):
        commands_are_free(cspace_for(room), room.start, [(1.0, 2.0, 0.1)])


def test_a_drive_along_the_workspace_edge_is_not_rounded_out_of_it(room):
    """Backing up along x = 0 facing -90 degrees simulates to x = -6e-18: rounding, still on the edge."""
    space = cspace_for(room)
    along_edge = dd_path_follow(np.array([[0.0, 0.0, -math.pi / 2], [0.0, 0.1, -math.pi / 2]]), room.robot)
    assert room.robot.simulate(np.array([0.0, 0.0, -math.pi / 2]), along_edge)[-1][0] < 0.0  # the rounding itself
    assert commands_are_free(space, np.array([0.0, 0.0, -math.pi / 2]), along_edge)
    outside = dd_path_follow(np.array([[0.0, 0.0, -math.pi / 2], [-1e-3, 0.1, -math.pi / 2]]), room.robot)
    assert not commands_are_free(space, np.array([0.0, 0.0, -math.pi / 2]), outside)  # a real excursion still fails


def test_off_lattice_start_and_goal_in_the_room_execute_free(room):
    scenario = Scenario(room.name, room.workspace, room.robot, room.obstacles, room.obstacle_names,
                        np.array([0.0, 0.0, 0.3]), room.robot.validate_configuration([3.23, 1.27], "goal"))
    result = lattice_search(scenario, LatticeOptions(resolution=0.1, edge_check="swept"))
    assert result.status == "solved"
    assert commands_are_free(cspace_for(scenario), scenario.start, dd_path_follow(result.path, room.robot))


def test_two_turns_merged_into_one_spin_still_execute_free():
    """Regression: a path OMPL found had two turns that ``follow_plan`` merges into one spin.

    The planner accepted each turn with the conservative turning test, stepped from its own start; the merged
    spin, checked with that test stepped from the first turn's start, over-reached onto an obstacle that neither
    turn touches, and the path's wheel commands were called not free.
    """
    scenario = pebble_spin_room(0.0002)
    space = SE2CSpace(scenario)
    path = np.array([SPIN_POSE, SPIN_POSE + [0.0, 0.0, 0.05], scenario.goal])
    assert all(space.is_motion_valid(a, b) for a, b in zip(path[:-1], path[1:]))  # as the planner saw it
    commands = dd_path_follow(path, scenario.robot)
    assert len(commands) == 1  # the two turns, merged
    assert space.kernel.rotation_hits(SPIN_POSE[None], np.array([math.pi / 4]))[0, 0]  # the old check of that spin
    assert commands_are_free(space, SPIN_POSE, commands)


@pytest.mark.parametrize("cspace", ["room", None])
def test_commands_are_free_names_a_cspace_that_is_not_an_se2_cspace(cspace: object) -> None:
    with pytest.raises(InputError, match=rf"^cspace: expected an SE2CSpace, got {type(cspace).__name__}$"):
        commands_are_free(cspace, np.zeros(3), [])  # type: ignore[arg-type]
