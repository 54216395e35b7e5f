"""Vectorized (numpy, broadcasting) point and segment distance primitives in the plane.

Every function broadcasts over leading axes of (..., 2) point arrays, so a
single call can check many states or many edges. Distances are in workspace
units. The compiled per-fleet planning kernels are in ``disk_fleet_kernels``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


Array = NDArray[np.float64]


def _cross2(u: Array, v: Array) -> Array:
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def point_segment_distance(p: Array, a: Array, b: Array) -> Array:
    """Distance from points ``p`` to segments ``[a, b]``; all (..., 2), broadcast together."""
    ab = b - a
    denom = np.einsum("...i,...i->...", ab, ab)
    t = np.einsum("...i,...i->...", p - a, ab) / np.where(denom > 0.0, denom, 1.0)
    t = np.clip(np.where(denom > 0.0, t, 0.0), 0.0, 1.0)
    closest = a + t[..., None] * ab
    return np.linalg.norm(p - closest, axis=-1)


def segments_intersect(a: Array, b: Array, c: Array, d: Array) -> NDArray[np.bool_]:
    """Whether closed segments [a, b] and [c, d] share a point (touching counts), broadcast."""
    d1 = _cross2(d - c, a - c)
    d2 = _cross2(d - c, b - c)
    d3 = _cross2(b - a, c - a)
    d4 = _cross2(b - a, d - a)
    proper = (d1 * d2 < 0.0) & (d3 * d4 < 0.0)

    def on_segment(p: Array, q: Array, r: Array, orient: Array) -> NDArray[np.bool_]:
        inside_box = (
            (np.minimum(p[..., 0], q[..., 0]) <= r[..., 0])
            & (r[..., 0] <= np.maximum(p[..., 0], q[..., 0]))
            & (np.minimum(p[..., 1], q[..., 1]) <= r[..., 1])
            & (r[..., 1] <= np.maximum(p[..., 1], q[..., 1]))
        )
        return (orient == 0.0) & inside_box

    touching = on_segment(c, d, a, d1) | on_segment(c, d, b, d2) | on_segment(a, b, c, d3) | on_segment(a, b, d, d4)
    return proper | touching


def segment_segment_distance(a: Array, b: Array, c: Array, d: Array) -> Array:
    """Distance between segments [a, b] and [c, d], broadcast; 0 where they intersect."""
    endpoint = np.minimum(
        np.minimum(point_segment_distance(a, c, d), point_segment_distance(b, c, d)),
        np.minimum(point_segment_distance(c, a, b), point_segment_distance(d, a, b)),
    )
    return np.where(segments_intersect(a, b, c, d), 0.0, endpoint)
