"""Wheel commands that drive a differential drive exactly along a path of poses.

Each path edge is executed as ``motionlab.robots.diff_drive.steer`` plans it: spin in
place (vl = -vr), drive straight (vl = vr), spin in place. Both wheels turn at
the same speed ``w``, so a spin by ``a`` rad takes ``|a| L / (2 r w)`` s and a
drive by ``d`` takes ``|d| / (r w)`` s. Consecutive commands with identical
wheel velocities are merged. Simulating the commands with the exact
propagation (``DiffDrive.propagate``) passes through every path vertex, up to
floating-point rounding.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from motionlab.geometry.errors import InputError

from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_array, require_type
from motionlab.planning.cspace.diff_drive import SE2CSpace
from motionlab.robots.diff_drive import Command, DiffDrive, steer, wheel_speed_value

DEFAULT_WHEEL_SPEED = 2.0 * math.pi
"""Wheel speed (rad/s, one revolution per second) used when neither the caller nor the robot sets one."""

SIMULATION_ROUNDING = 1e-9
"""Workspace units: how far outside the workspace a simulated reference point may land by rounding alone."""


@dataclass(frozen=True, eq=False)
class FollowPlan:
    """Wheel commands for a path and when each path vertex is reached.

    Attributes
    ----------
    commands
        ``(vl, vr, dt)`` in rad/s, rad/s, s; consecutive identical motions merged.
    vertex_times
        (k,) time (s) at which the simulated robot is at path vertex i.
    wheel_speed
        The wheel speed used (rad/s).
    """

    commands: tuple[Command, ...]
    vertex_times: Array
    wheel_speed: float

    @property
    def duration(self) -> float:
        """Total execution time (s)."""
        return float(sum(c[2] for c in self.commands))


def command_wheel_speed(robot: DiffDrive, wheel_speed: float | None) -> float:
    """The wheel speed (rad/s) commands run at: ``wheel_speed``, checked against the robot's limit, else that limit.

    Raises
    ------
    InputError
        Naming ``wheel_speed`` when it is below ``MIN_WHEEL_SPEED`` or above the robot's limit.
    """
    limit = robot.max_wheel_speed
    if wheel_speed is None:
        return DEFAULT_WHEEL_SPEED if limit is None else limit
    speed = wheel_speed_value(wheel_speed, "wheel_speed")
    if limit is not None and speed > limit:
        raise InputError(f"wheel_speed: {speed:g} rad/s exceeds the robot's limit {limit:g} rad/s")
    return speed


def _merge(commands: list[Command]) -> list[Command]:
    merged: list[Command] = []
    for vl, vr, dt in commands:
        if merged and merged[-1][:2] == (vl, vr):
            merged[-1] = (vl, vr, merged[-1][2] + dt)
        else:
            merged.append((vl, vr, dt))
    return merged


def path_poses(path: Array) -> Array:
    """``path`` as finite poses (k, 3), k >= 1 (x, y in workspace units, theta in rad).

    Raises
    ------
    InputError
        Naming ``path`` for another shape, no pose, or a NaN or infinite coordinate.
    """
    poses = finite_array(path, "path", (None, 3))
    if len(poses) == 0:
        raise InputError("path: expected at least one pose (x, y, theta), got none")
    return poses


def follow_plan(path: Array, robot: DiffDrive, wheel_speed: float | None = None) -> FollowPlan:
    """Piecewise-constant wheel commands along ``path`` (spin, drive, spin per edge).

    Parameters
    ----------
    path
        (k, 3) poses (x, y, theta), e.g. a lattice or OMPL SE(2) path.
    robot
        The differential drive; its wheel-speed limit is respected.
    wheel_speed
        |vl| = |vr| during every command (rad/s); default the robot's limit,
        or ``DEFAULT_WHEEL_SPEED`` if it has none.

    Raises
    ------
    InputError
        For a robot that is not a ``DiffDrive``, a malformed path or a wheel speed above the robot's limit.
    """
    if not isinstance(robot, DiffDrive):
        raise InputError(f"robot: expected a DiffDrive, got {type(robot).__name__}")
    poses = path_poses(path)
    w = command_wheel_speed(robot, wheel_speed)
    spin_time = 0.5 * robot.wheel_base / (robot.wheel_radius * w)  # s per rad
    drive_time = 1.0 / (robot.wheel_radius * w)  # s per unit distance
    raw: list[Command] = []
    times = [0.0]
    for q0, q1 in zip(poses[:-1], poses[1:]):
        motion = steer(q0, q1)
        for turn, distance in ((motion.turn_first, 0.0), (0.0, motion.distance), (motion.turn_last, 0.0)):
            if turn:
                s = math.copysign(w, turn)
                raw.append((-s, s, abs(turn) * spin_time))
            if distance:
                s = math.copysign(w, distance)
                raw.append((s, s, abs(distance) * drive_time))
        times.append(sum(c[2] for c in raw))
    return FollowPlan(tuple(_merge(raw)), np.array(times), w)


def dd_path_follow(path: Array, robot: DiffDrive, wheel_speed: float | None = None) -> list[Command]:
    """The wheel commands ``[(vl, vr, dt), ...]`` of ``follow_plan`` (rad/s, rad/s, s)."""
    return list(follow_plan(path, robot, wheel_speed).commands)


def commands_are_free(cspace: SE2CSpace, start: Array, commands: Sequence[Command]) -> bool:
    """Whether executing spin/straight ``commands`` from ``start`` sweeps no obstacle and stays in bounds.

    Each command is simulated exactly and its sweep checked exactly: straight
    drives by the footprint kernel (the hull of the end footprints), spins by
    ``SE2CSpace.is_spin_free``. A spin here may be two of the path's turns
    merged (the last of one edge, the first of the next), and the exact test
    gives the same answer however a turn is split, where the planners'
    conservative test, which steps its turns differently, could refuse a
    merged spin that it accepted as two. A simulated
    reference point within ``SIMULATION_ROUNDING`` outside the workspace (a
    path along its edge, after rounding) counts as on the edge.

    Raises
    ------
    InputError
        Naming ``cspace`` if it is not an ``SE2CSpace``, or for a command that is neither a spin
        (vl = -vr) nor a straight drive (vl = vr).
    """
    require_type(cspace, SE2CSpace, "cspace", "an SE2CSpace")
    robot = cspace.robot
    knots = robot.simulate(start, commands)
    ws = cspace.workspace
    inside = np.clip(knots[:, :2], [ws.xmin, ws.ymin], [ws.xmax, ws.ymax])
    if np.any(np.abs(inside - knots[:, :2]) > SIMULATION_ROUNDING):
        return False
    knots[:, :2] = inside
    for i, (vl, vr, dt) in enumerate(commands):
        a, b = knots[i], knots[i + 1]
        if not (cspace.is_valid(a) and cspace.is_valid(b)):
            return False
        if vl == vr:
            free = not cspace.kernel.translation_hits(a[None], b[None]).any()
        elif vl == -vr:
            free = cspace.is_spin_free(a, b[2] - a[2])
        else:
            raise InputError(f"commands[{i}]: only spins (vl = -vr) and straight drives (vl = vr) can be sweep-checked")
        if not free:
            return False
    return True
