"""Resampling paths into animation frames, for every scene that animates a path."""

from __future__ import annotations

import math

import numpy as np

from motionlab.geometry.types import Array

MAX_FRAMES = 3600
"""Longest animation ``resample_path`` makes (frames); slower paths are sped up."""


def resample(path: Array, frames: int) -> Array:
    """``frames`` points evenly spaced by arc length along the (k, 2) polyline."""
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    s = np.linspace(0.0, arc[-1], frames)
    return np.column_stack([np.interp(s, arc, path[:, 0]), np.interp(s, arc, path[:, 1])])


def resample_path(path: Array, robot_count: int, frames_per_unit: float) -> Array:
    """Waypoints (k, 2N) resampled uniformly in the largest per-robot distance travelled.

    Returns (T, 2N) with T = ceil(length * frames_per_unit) + 1, at least 2
    and at most ``MAX_FRAMES``; a path that does not move gives 2 equal frames.
    """
    steps = np.linalg.norm(np.diff(path, axis=0).reshape(-1, robot_count, 2), axis=2).max(axis=1, initial=0.0)
    along = np.concatenate([[0.0], np.cumsum(steps)]) if len(path) > 1 else np.zeros(1)
    total = float(along[-1])
    count = int(min(MAX_FRAMES, max(2, math.ceil(total * frames_per_unit) + 1)))
    if total == 0.0:
        return np.repeat(path[:1], count, axis=0)
    times = np.linspace(0.0, total, count)
    return np.column_stack([np.interp(times, along, path[:, j]) for j in range(path.shape[1])])
