"""Path metrics for a fleet of planar points: length and smoothness."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def fleet_path_length(path: NDArray[np.float64]) -> float:
    """Sum over robots of the distance each travels along a (k, 2N) path (workspace units)."""
    path = np.asarray(path, dtype=float)
    if len(path) < 2:
        return 0.0 if len(path) else float("nan")
    steps = np.diff(path.reshape(len(path), -1, 2), axis=0)
    return float(np.linalg.norm(steps, axis=-1).sum())


def fleet_turning_angle(path: NDArray[np.float64]) -> float:
    """Sum over robots of the absolute turning angle at every interior vertex (radians).

    A straight path scores 0; each robot's zero-length steps are skipped.
    """
    path = np.asarray(path, dtype=float)
    if len(path) < 3:
        return 0.0 if len(path) else float("nan")
    total = 0.0
    for track in np.moveaxis(path.reshape(len(path), -1, 2), 1, 0):
        steps = np.diff(track, axis=0)
        steps = steps[np.linalg.norm(steps, axis=1) > 1e-12]
        if len(steps) < 2:
            continue
        headings = np.arctan2(steps[:, 1], steps[:, 0])
        turns = np.angle(np.exp(1j * np.diff(headings)))
        total += float(np.abs(turns).sum())
    return total
