"""A differential-drive robot: two wheels on one axle and a convex polygonal footprint.

The configuration is the pose ``(x, y, theta)`` of the axle midpoint (the
reference point, workspace units) and the heading (rad, counter-clockwise
from the world x axis). With wheel angular velocities ``vl``, ``vr`` (rad/s),
wheel radius ``r`` and wheel base ``L`` (distance between the wheels),

    v     = r (vl + vr) / 2        forward speed (units/s)
    omega = r (vr - vl) / L        turn rate (rad/s)

(Siegwart, Nourbakhsh & Scaramuzza 2011, "Introduction to Autonomous Mobile
Robots", 2nd ed., section 3.2). For constant wheel velocities the reference
point moves along a circular arc of radius v / omega, or a straight line when
vl = vr; ``propagate`` integrates this in closed form.

Between two poses the robot moves by ``steer``: turn in place, drive
straight (forwards or backwards), turn in place. That is the only motion a
differential drive can make between poses without curving, and it is what
the planners' edges mean.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from motionlab.geometry.shapes import ConvexPolygon, Pose2, squared_size
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_array, finite_float, is_sequence, meaningful_length, numbers_found, numeric_array, positive_float, short_repr

Command = tuple[float, float, float]
"""One piecewise-constant wheel command ``(vl, vr, dt)`` in rad/s, rad/s, s."""


def wrap_angle(angle: Array | float) -> Array:
    """Angles wrapped into [-pi, pi) (rad), of any shape; NaN stays NaN.

    Raises ``InputError`` naming ``angle`` for anything but numbers (a string, a boolean, ragged nesting).
    """
    return np.mod(numeric_array(angle, "angle") + math.pi, 2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class SteerMotion:
    """The turn-drive-turn motion between two poses.

    Attributes
    ----------
    turn_first
        Rotation in place at the start (rad, signed, |.| <= pi).
    heading
        Heading while driving (rad).
    distance
        Signed straight drive (workspace units); negative drives backwards.
    turn_last
        Rotation in place at the end (rad, signed).
    """

    turn_first: float
    heading: float
    distance: float
    turn_last: float

    @property
    def rotation(self) -> float:
        """Total absolute rotation (rad)."""
        return abs(self.turn_first) + abs(self.turn_last)


MIN_WHEEL_SPEED = 1e-3
"""Slowest wheel speed a robot or a command may use, rad/s (one wheel turn in about 100 minutes); slower ones
give durations that stop meaning anything (1e-300 rad/s is 1e300 s per metre)."""

ANGLE_EPS = 1e-12
"""Turns smaller than this (rad) are rounding noise and become zero."""


def _turn(angle: float) -> float:
    """``angle`` (rad, a float) wrapped into [-pi, pi), zero below ``ANGLE_EPS``.

    Plain float arithmetic, unchecked: ``steer`` turns five times in every motion check, and ``wrap_angle``'s
    input check cost a microsecond each. Python's ``%`` is numpy's ``mod`` for floats, bit for bit.
    """
    wrapped = (angle + math.pi) % (2.0 * math.pi) - math.pi
    return 0.0 if abs(wrapped) < ANGLE_EPS else wrapped


def _pose_numbers(q: object, field: str) -> tuple[float, float, float]:
    """``q`` as three finite floats (x, y, theta), or an ``InputError`` naming ``field``.

    A float (3,) array, the planners' own pose, takes the fast path: ``steer`` runs in every motion check.
    """
    if isinstance(q, np.ndarray) and q.shape == (3,) and q.dtype == np.float64:
        x, y, theta = q.tolist()
        if math.isfinite(x + y + theta):  # NaN or inf anywhere makes the sum NaN or inf
            return x, y, theta
    x, y, theta = finite_array(q, field, (3,)).tolist()
    return x, y, theta


def steer(q0: Array, q1: Array) -> SteerMotion:
    """The turn-drive-turn motion from pose ``q0`` to pose ``q1`` with the least rotation.

    The robot turns to face the target position (or to face away from it and
    drive backwards, whichever needs less total rotation; forwards on a tie),
    drives straight, then turns to the target heading. Poses at the same
    position give a single rotation along the shorter arc.

    ``InputError`` naming ``q0`` or ``q1`` if it is not three finite numbers (x, y, theta).
    """
    x0, y0, t0 = _pose_numbers(q0, "q0")
    x1, y1, t1 = _pose_numbers(q1, "q1")
    dx, dy = x1 - x0, y1 - y0
    distance = math.hypot(dx, dy)
    if distance <= 1e-12 * max(1.0, abs(x0), abs(y0), abs(x1), abs(y1)):  # rounding noise at these coordinates
        return SteerMotion(_turn(t1 - t0), t0, 0.0, 0.0)
    bearing = math.atan2(dy, dx)
    forward = (_turn(bearing - t0), _turn(t1 - bearing))
    backward_heading = bearing + math.pi
    backward = (_turn(backward_heading - t0), _turn(t1 - backward_heading))
    if abs(backward[0]) + abs(backward[1]) < abs(forward[0]) + abs(forward[1]) - 1e-12:
        return SteerMotion(backward[0], t0 + backward[0], -distance, backward[1])
    return SteerMotion(forward[0], t0 + forward[0], distance, forward[1])


def wheel_speed_value(value: object, field: str) -> float:
    """``value`` as a wheel speed (rad/s) of at least ``MIN_WHEEL_SPEED``; raises naming ``field``."""
    speed = positive_float(value, field)
    if speed < MIN_WHEEL_SPEED:
        raise InputError(f"{field}: expected a wheel speed of at least {MIN_WHEEL_SPEED:g} rad/s, got {speed:g}")
    return speed


@dataclass(frozen=True, eq=False)
class DiffDrive:
    """A differential-drive robot.

    Attributes
    ----------
    wheel_base
        Distance L between the two wheels (workspace units, > 0).
    wheel_radius
        Wheel radius r (workspace units, > 0).
    footprint
        (k, 2) strictly convex polygon in the robot frame (x forward, y left),
        stored counter-clockwise. It must contain the reference point (the
        origin, the axle midpoint) so that turning in place sweeps a region the
        swept checks can bound (``motionlab.geometry.footprint_kernels``).
    max_wheel_speed
        Optional limit on |vl| and |vr| (rad/s); None means unlimited.
    """

    wheel_base: float
    wheel_radius: float
    footprint: Array
    max_wheel_speed: float | None = None

    def __post_init__(self) -> None:
        vertices = finite_array(self.footprint, "robot.footprint", (None, 2))  # its message names the field
        try:
            polygon = ConvexPolygon(vertices)
        except InputError as error:
            raise InputError(f"robot.footprint: {error}") from None
        v = polygon.local_vertices
        edges = np.roll(v, -1, axis=0) - v
        if np.any(edges[:, 0] * (-v[:, 1]) - edges[:, 1] * (-v[:, 0]) < -1e-12 * squared_size(v)):
            raise InputError("robot.footprint: expected a polygon containing the reference point (0, 0), the axle midpoint")
        object.__setattr__(self, "footprint", v)
        size = math.sqrt(squared_size(v))  # its size against the workspace is the scenario's check (robot_kinds)
        for name in ("wheel_base", "wheel_radius"):
            object.__setattr__(self, name, meaningful_length(getattr(self, name), f"robot.{name}", size, "the footprint's diagonal"))
        if self.max_wheel_speed is not None:
            object.__setattr__(self, "max_wheel_speed", wheel_speed_value(self.max_wheel_speed, "robot.max_wheel_speed"))

    @property
    def radius(self) -> float:
        """Largest distance from the reference point to the footprint (workspace units)."""
        return float(np.linalg.norm(self.footprint, axis=1).max())

    @property
    def dimension(self) -> int:
        """C-space dimension (3: x, y, theta)."""
        return 3

    def body_velocity(self, vl: float, vr: float) -> tuple[float, float]:
        """Forward speed (units/s) and turn rate (rad/s) for wheel velocities (rad/s); ``InputError`` naming ``vl`` or ``vr``
        unless each is a finite number."""
        vl, vr = finite_float(vl, "vl"), finite_float(vr, "vr")
        return self.wheel_radius * (vl + vr) / 2.0, self.wheel_radius * (vr - vl) / self.wheel_base

    def wheel_velocities(self, v: float, omega: float) -> tuple[float, float]:
        """Wheel velocities (vl, vr) in rad/s giving forward speed ``v`` and turn rate ``omega``."""
        half = omega * self.wheel_base / 2.0
        return (v - half) / self.wheel_radius, (v + half) / self.wheel_radius

    def check_command(self, command: Sequence[float], field: str = "command") -> Command:
        """Validate one ``(vl, vr, dt)`` (rad/s, rad/s, s): a sequence of three finite numbers, dt >= 0, wheel speeds within the limit."""
        if not is_sequence(command) or len(command) != 3:
            raise InputError(f"{field}: expected (vl, vr, dt), got {short_repr(command)}")
        vl, vr, dt = (finite_float(c, f"{field}[{i}]") for i, c in enumerate(command))
        if dt < 0.0:
            raise InputError(f"{field}: expected dt >= 0 s, got {dt:g}")
        limit = self.max_wheel_speed
        if limit is not None and max(abs(vl), abs(vr)) > limit * (1.0 + 1e-12):
            raise InputError(f"{field}: wheel speeds ({vl:g}, {vr:g}) rad/s exceed the limit {limit:g} rad/s")
        return vl, vr, dt

    def propagate(self, pose: Array, vl: float, vr: float, dt: Array | float) -> Array:
        """Exact pose after constant wheel velocities for ``dt`` seconds.

        Parameters
        ----------
        pose
            Start pose (3,).
        vl, vr
            Wheel angular velocities (rad/s).
        dt
            Duration(s) in seconds, scalar or (T,).

        Returns
        -------
        ndarray
            (3,) for scalar ``dt``, else (T, 3). The heading is not wrapped.

        Raises
        ------
        InputError
            Naming ``pose`` (not 3 finite numbers), ``vl``/``vr`` or ``dt`` (not finite numbers).

        The chord of the arc has length v dt sinc(omega dt / 2) and direction
        theta + omega dt / 2, which is exact for every omega including 0 and
        stable for tiny omega.
        """
        x, y, theta = finite_array(pose, "pose", (3,)).tolist()
        v, omega = self.body_velocity(vl, vr)
        t = numeric_array(dt, "dt")
        if not np.all(np.isfinite(t)):
            raise InputError(f"dt: expected finite durations (s), got {short_repr(dt)}")
        half = 0.5 * omega * t
        chord = v * t * np.sinc(half / math.pi)
        out = np.stack([x + chord * np.cos(theta + half), y + chord * np.sin(theta + half), theta + 2.0 * half], axis=-1)
        return out

    def simulate(self, start: Array, commands: Sequence[Sequence[float]]) -> Array:
        """Poses (n + 1, 3) at the start and after each of ``n`` wheel commands (exact)."""
        pose = self.validate_configuration(start, "start")
        if isinstance(commands, str) or not hasattr(commands, "__iter__"):
            raise InputError(f"commands: expected a sequence of (vl, vr, dt), got {short_repr(commands)}")
        poses = [pose]
        for i, command in enumerate(commands):
            vl, vr, dt = self.check_command(command, f"commands[{i}]")
            pose = self.propagate(pose, vl, vr, dt)
            poses.append(pose)
        return np.array(poses)

    def trajectory(self, start: Array, commands: Sequence[Sequence[float]], times: Array) -> Array:
        """Exact poses (T, 3) at absolute ``times`` (s) while executing ``commands`` from ``start``.

        Times past the last command give the final pose; negative times are rejected.
        """
        t = finite_array(times, "times", (None,))
        if np.any(t < 0.0):
            raise InputError("times: expected times >= 0 s")
        knots = self.simulate(start, commands)
        ends = np.cumsum([0.0] + [float(c[2]) for c in commands])
        out = np.repeat(knots[-1:], len(t), axis=0)
        for i, (vl, vr, dt) in enumerate(commands):
            inside = (t >= ends[i]) & (t < ends[i + 1])
            if np.any(inside):
                out[inside] = self.propagate(knots[i], float(vl), float(vr), t[inside] - ends[i])
        return out

    def validate_configuration(self, q: object, field: str = "configuration") -> Array:
        """Validate a pose ``[x, y, theta]`` and return it as a (3,) array.

        Only a ``goal`` may leave its heading free, written ``[x, y]`` (or with
        a NaN heading); it is returned with ``theta = NaN``. A heading outside
        [-pi, pi] (rad) is the same heading wrapped into [-pi, pi), e.g.
        3 pi / 2 -> -pi / 2, and is returned wrapped.
        """
        try:
            array = numeric_array(q, field).reshape(-1)
        except InputError:
            raise InputError(f"{field}: expected [x, y, theta], got {short_repr(q)}") from None
        free_allowed = field == "goal"
        if free_allowed and array.size == 2:
            array = np.append(array, np.nan)
        if array.size != 3:
            expected = "[x, y, theta] or [x, y]" if free_allowed else "[x, y, theta]"
            raise InputError(f"{field}: expected {expected}, got {numbers_found(q)}")
        finite_array(array[:2], f"{field} position", (2,))
        if math.isnan(array[2]) and free_allowed:
            return array.copy()
        heading = finite_float(array[2], f"{field} heading")
        if abs(heading) > math.pi:
            array[2] = float(wrap_angle(heading))
        return array.copy()

    def footprint_at(self, q: Array) -> ConvexPolygon:
        """The footprint placed at pose ``q`` (x, y, theta) as a shape; ``InputError`` naming ``q`` unless it is a pose."""
        x, y, theta = (float(v) for v in self.validate_configuration(q, "q"))
        return ConvexPolygon(self.footprint, Pose2(x, y, theta))
