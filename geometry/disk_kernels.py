"""Vectorized (numpy, broadcasting) point-to-segment distance in the plane.

A disk of radius r centred at p misses the segment [a, b] exactly when this
distance is at least r. The function broadcasts over leading axes of (..., 2)
arrays, so one call measures many points against many segments. Distances are
in workspace units. The compiled per-fleet planning kernels are in
``disk_fleet_kernels``; segment-segment tests are in ``segments``.
"""

from __future__ import annotations

import numpy as np

from motionlab.geometry.types import Array


def point_segment_distance(p: Array, a: Array, b: Array) -> Array:
    """Distance from points ``p`` to segments ``[a, b]``; all (..., 2), broadcast together."""
    ab = b - a
    denom = np.einsum("...i,...i->...", ab, ab)
    t = np.einsum("...i,...i->...", p - a, ab) / np.where(denom > 0.0, denom, 1.0)
    t = np.clip(np.where(denom > 0.0, t, 0.0), 0.0, 1.0)
    closest = a + t[..., None] * ab
    return np.linalg.norm(p - closest, axis=-1)
