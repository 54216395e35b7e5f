"""Resampling paths into animation frames, for every scene that animates a path."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import bounded_array, integer, positive_float

MAX_FRAMES = 3600
"""Longest animation ``resample`` and ``resample_path`` make (frames): ``resample`` refuses more,
``resample_path`` speeds slower paths up."""


def _waypoints(path: Any, shape: Sequence[int | None]) -> Array:
    """``path`` as an array of ``shape`` with at least one row, finite and within +-``MAX_COORDINATE`` (workspace units)."""
    points = bounded_array(path, "path", shape)
    if len(points) == 0:
        raise InputError("path: expected at least one waypoint, got none")
    return points


def resample(path: Array, frames: int) -> Array:
    """``frames`` points evenly spaced by arc length along the (k, 2) polyline, k >= 1 (workspace units).

    Raises
    ------
    InputError
        Naming ``path`` unless it is (k, 2) finite numbers within +-``MAX_COORDINATE``, k >= 1, or
        ``frames`` unless it is an integer from 1 to ``MAX_FRAMES``.
    """
    points = _waypoints(path, (None, 2))
    wanted = f"an integer from 1 to {MAX_FRAMES}"
    count = integer(frames, "frames", 1, wanted)
    if count > MAX_FRAMES:
        raise InputError(f"frames: expected {wanted}, got {count}")
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    s = np.linspace(0.0, arc[-1], count)
    return np.column_stack([np.interp(s, arc, points[:, 0]), np.interp(s, arc, points[:, 1])])


def resample_path(path: Array, robot_count: int, frames_per_unit: float) -> Array:
    """Waypoints (k, 2N) resampled uniformly in the largest per-robot distance travelled.

    Parameters
    ----------
    path
        (k, 2N) waypoints, k >= 1, robot i's centre in columns 2i, 2i + 1 (workspace units, within
        +-``MAX_COORDINATE``).
    robot_count
        N, a positive integer.
    frames_per_unit
        Frames per workspace unit travelled by the robot that moves furthest, a positive number.

    Returns
    -------
    ndarray
        (T, 2N) with T = ceil(length * frames_per_unit) + 1, at least 2 and at most ``MAX_FRAMES``;
        a path that does not move gives 2 equal frames.

    Raises
    ------
    InputError
        Naming the argument that is not as above, ``path`` also when it has not 2 columns per robot.
    """
    robots = integer(robot_count, "robot_count")
    rate = positive_float(frames_per_unit, "frames_per_unit")
    points = _waypoints(path, (None, None))
    if points.shape[1] != 2 * robots:
        raise InputError(f"path: expected {2 * robots} columns (x, y of each of robot_count = {robots} robots), got {points.shape[1]}")
    steps = np.linalg.norm(np.diff(points, axis=0).reshape(-1, robots, 2), axis=2).max(axis=1, initial=0.0)
    along = np.concatenate([[0.0], np.cumsum(steps)])
    total = float(along[-1])
    count = min(MAX_FRAMES, max(2, math.ceil(min(total * rate, float(MAX_FRAMES))) + 1))  # min first: total * rate may be inf
    if total == 0.0:
        return np.repeat(points[:1], count, axis=0)
    times = np.linspace(0.0, total, count)
    return np.column_stack([np.interp(times, along, points[:, j]) for j in range(points.shape[1])])
