"""Differential-drive kinematics against numerical integration and closed forms; input checks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from motionlab.geometry.errors import InputError
from motionlab.robots.diff_drive import DiffDrive, steer, wrap_angle

FOOTPRINT = [[-0.25, -0.25], [0.3, -0.25], [0.35, 0.0], [0.3, 0.25], [-0.25, 0.25]]
ROBOT = DiffDrive(0.4, 0.2, FOOTPRINT)

speeds = st.floats(-6.0, 6.0, allow_nan=False)
poses = st.tuples(st.floats(-5, 5), st.floats(-5, 5), st.floats(-math.pi, math.pi))


def _integrate(robot: DiffDrive, pose: np.ndarray, vl: float, vr: float, dt: float) -> np.ndarray:
    v, omega = robot.body_velocity(vl, vr)
    rhs = lambda _t, s: [v * math.cos(s[2]), v * math.sin(s[2]), omega]  # noqa: E731
    return solve_ivp(rhs, (0.0, dt), pose, rtol=1e-11, atol=1e-12).y[:, -1]


@settings(max_examples=60, deadline=None)
@given(poses, speeds, speeds, st.floats(0.0, 3.0))
def test_propagation_matches_numerical_integration(pose, vl, vr, dt):
    start = np.array(pose)
    np.testing.assert_allclose(ROBOT.propagate(start, vl, vr, dt), _integrate(ROBOT, start, vl, vr, dt), atol=1e-7)


@given(poses, speeds, st.floats(0.0, 3.0))
def test_equal_wheels_drive_straight(pose, w, dt):
    start = np.array(pose)
    end = ROBOT.propagate(start, w, w, dt)
    travelled = ROBOT.wheel_radius * w * dt
    expected = start + [travelled * math.cos(start[2]), travelled * math.sin(start[2]), 0.0]
    np.testing.assert_allclose(end, expected, atol=1e-12)


@given(poses, speeds, st.floats(0.0, 3.0))
def test_opposite_wheels_spin_in_place(pose, w, dt):
    start = np.array(pose)
    end = ROBOT.propagate(start, -w, w, dt)
    np.testing.assert_allclose(end[:2], start[:2], atol=1e-12)
    assert end[2] == pytest.approx(start[2] + 2.0 * ROBOT.wheel_radius * w * dt / ROBOT.wheel_base, abs=1e-12)


def test_body_and_wheel_velocities_invert():
    assert ROBOT.body_velocity(1.0, 3.0) == pytest.approx((0.4, 1.0))
    assert ROBOT.wheel_velocities(*ROBOT.body_velocity(-2.0, 5.0)) == pytest.approx((-2.0, 5.0))


def test_trajectory_interpolates_simulation_knots():
    commands = [(1.0, 2.0, 0.5), (-1.0, 1.0, 0.3), (2.0, 2.0, 0.7)]
    knots = ROBOT.simulate([0.1, 0.2, 0.3], commands)
    times = np.cumsum([0.0, 0.5, 0.3, 0.7])
    np.testing.assert_allclose(ROBOT.trajectory([0.1, 0.2, 0.3], commands, times), knots, atol=1e-12)


@settings(max_examples=80)
@given(poses, poses)
def test_steer_reaches_the_target(a, b):
    q0, q1 = np.array(a), np.array(b)
    m = steer(q0, q1)
    heading = q0[2] + m.turn_first
    end = q0[:2] + m.distance * np.array([math.cos(heading), math.sin(heading)])
    np.testing.assert_allclose(end, q1[:2], atol=1e-9)
    final = heading + m.turn_last
    np.testing.assert_allclose([math.cos(final), math.sin(final)], [math.cos(q1[2]), math.sin(q1[2])], atol=1e-9)
    assert abs(m.turn_first) <= math.pi and abs(m.turn_last) <= math.pi


def test_steer_drives_backwards_when_that_turns_less():
    m = steer(np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 0.0]))
    assert m.distance == pytest.approx(-1.0) and m.rotation == 0.0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"wheel_base": 0.0}, "robot.wheel_base"),
        ({"wheel_base": -1.0}, "robot.wheel_base"),
        ({"wheel_radius": 0.0}, "robot.wheel_radius"),
        ({"wheel_radius": float("nan")}, "robot.wheel_radius"),
        ({"max_wheel_speed": -2.0}, "robot.max_wheel_speed"),
        ({"footprint": [[0.1, -0.1], [0.5, -0.1], [0.5, 0.1], [0.1, 0.1]]}, "reference point"),
        ({"footprint": [[0, 0], [1, 0], [0.2, 0.2], [0, 1]]}, "convex"),
    ],
)
def test_bad_robot_parameters_are_rejected(kwargs, message):
    args = {"wheel_base": 0.4, "wheel_radius": 0.2, "footprint": FOOTPRINT} | kwargs
    with pytest.raises(InputError, match=message):
        DiffDrive(**args)


def test_wheel_speed_limit_is_enforced():
    limited = DiffDrive(0.4, 0.2, FOOTPRINT, max_wheel_speed=2.0)
    with pytest.raises(InputError, match="exceed the limit"):
        limited.simulate([0, 0, 0], [(1.0, 2.5, 1.0)])
    with pytest.raises(InputError, match="dt >= 0"):
        limited.simulate([0, 0, 0], [(1.0, 1.0, -1.0)])


def test_only_a_goal_may_leave_its_heading_free():
    assert np.isnan(ROBOT.validate_configuration([1.0, 2.0], "goal")[2])
    with pytest.raises(InputError, match=r"start: expected \[x, y, theta\]"):
        ROBOT.validate_configuration([1.0, 2.0], "start")
    with pytest.raises(InputError, match="start heading"):
        ROBOT.validate_configuration([1.0, 2.0, float("nan")], "start")


@pytest.mark.parametrize("heading", [1.5 * math.pi, -4.0, 7.0, 1e5])
def test_a_heading_beyond_pi_is_wrapped(heading):
    pose = ROBOT.validate_configuration([1.0, 2.0, heading], "start")
    assert -math.pi <= pose[2] < math.pi
    assert (math.cos(pose[2]), math.sin(pose[2])) == pytest.approx((math.cos(heading), math.sin(heading)), abs=1e-9)
    assert ROBOT.validate_configuration([1.0, 2.0, math.pi], "start")[2] == math.pi  # [-pi, pi] is left alone


def test_bad_footprints_and_commands_name_the_field_once():
    with pytest.raises(InputError, match=r"^robot\.footprint: expected numbers"):
        DiffDrive(0.4, 0.2, None)
    with pytest.raises(InputError, match=r"^commands: expected a sequence of \(vl, vr, dt\), got 5"):
        ROBOT.simulate([0, 0, 0], 5)
    np.testing.assert_allclose(ROBOT.simulate([0, 0, 0], np.array([[1.0, 1.0, 1.0]]))[-1], [0.2, 0.0, 0.0])


@pytest.mark.parametrize(
    ("call", "message"),
    [
        # IndexError in footprint_at, TypeError (len of an int) in check_command, ValueError (float('a')) in steer
        (lambda: ROBOT.footprint_at([1, 2]), r"^q: expected \[x, y, theta\], got 2 numbers$"),
        (lambda: ROBOT.footprint_at("abc"), r"^q: expected \[x, y, theta\], got 'abc'$"),
        (lambda: ROBOT.check_command(5), r"^command: expected \(vl, vr, dt\), got 5$"),
        (lambda: ROBOT.check_command("abc"), r"^command: expected \(vl, vr, dt\), got 'abc'$"),
        (lambda: ROBOT.check_command(np.array(5.0)), r"^command: expected \(vl, vr, dt\)"),
        (lambda: ROBOT.simulate([0, 0, 0], [[1.0, 1.0, 1.0], 7]), r"^commands\[1\]: expected \(vl, vr, dt\), got 7$"),
        (lambda: steer("abc", [0.0, 0.0, 0.0]), r"^q0: expected numbers, got 'abc'$"),
        (lambda: steer([0.0, 0.0, 0.0], [1.0, 2.0]), r"^q1: expected an array of shape \(3\), got shape \(2,\)$"),
        (lambda: steer([0.0, 0.0, 0.0], [1.0, math.inf, 0.0]), r"^q1: expected finite numbers"),
        # ValueError (float('a')) in propagate, TypeError from numpy in body_velocity and wrap_angle
        (lambda: ROBOT.propagate("abc", 1.0, 1.0, 0.5), r"^pose: expected numbers, got 'abc'$"),
        (lambda: ROBOT.propagate([0.0, 0.0], 1.0, 1.0, 0.5), r"^pose: expected an array of shape \(3\)"),
        (lambda: ROBOT.propagate([0.0, 0.0, 0.0], 1.0, 1.0, [0.5, math.nan]), r"^dt: expected finite durations \(s\), got \[0.5, nan\]$"),
        (lambda: ROBOT.propagate([0.0, 0.0, 0.0], 1.0, 1.0, "1"), r"^dt: expected numbers, got '1'$"),
        (lambda: ROBOT.body_velocity(None, 1.0), r"^vl: expected a number, got None$"),
        (lambda: ROBOT.body_velocity(1.0, math.inf), r"^vr: expected a finite number, got inf$"),
        (lambda: wrap_angle("pi"), r"^angle: expected numbers, got 'pi'$"),
    ],
)
def test_poses_and_commands_of_the_wrong_kind_are_named(call, message):
    with pytest.raises(InputError, match=message):
        call()


def test_footprint_at_places_the_footprint_at_a_valid_pose():
    placed = ROBOT.footprint_at(np.array([1.0, 2.0, math.pi / 2]))
    np.testing.assert_allclose(placed.vertices()[0], [1.25, 1.75])  # (-0.25, -0.25) turned a quarter and moved
    np.testing.assert_allclose(ROBOT.check_command(np.array([1.0, -1.0, 0.5])), (1.0, -1.0, 0.5))
