"""Vectorized distance kernels for disks: many states or many straight-line edges per call.

All distances are planar and in the workspace's units. Obstacle distances are
measured from a *point* (a disk centre) or a *segment* (the path of a disk
centre along an edge); a disk of radius r collides when that distance is
below r. Each function here is tested against python-fcl.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from geometry.obstacle_set import ObstacleSet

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


def _polygon_edges(polygons: Array) -> tuple[Array, Array]:
    return polygons, np.roll(polygons, -1, axis=-2)


def points_in_convex_polygons(points: Array, polygons: Array) -> NDArray[np.bool_]:
    """(M, P) whether each of (M, 2) points lies in each of (P, K, 2) counter-clockwise polygons."""
    start, end = _polygon_edges(polygons)
    rel = points[:, None, None, :] - start[None]
    return np.all(_cross2(end - start, rel) >= 0.0, axis=-1)


def point_obstacle_distance(points: Array, obstacles: ObstacleSet) -> Array:
    """(M, n_obstacles) signed distance from each point to each obstacle (negative inside).

    Columns are circles first, then polygons, in ``ObstacleSet`` order.
    """
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    circles = obstacles.circles
    circle_d = np.linalg.norm(points[:, None, :] - circles[None, :, :2], axis=-1) - circles[None, :, 2]
    if len(obstacles.polygons) == 0:
        return circle_d
    start, end = _polygon_edges(obstacles.polygons)
    edge_d = point_segment_distance(points[:, None, None, :], start[None], end[None]).min(axis=-1)
    inside = points_in_convex_polygons(points, obstacles.polygons)
    return np.concatenate([circle_d, np.where(inside, -edge_d, edge_d)], axis=1)


def segment_obstacle_distance(a: Array, b: Array, obstacles: ObstacleSet) -> Array:
    """(M, n_obstacles) distance from each segment [a_m, b_m] to each obstacle; 0 on contact.

    Exact: a swept disk of radius r along [a, b] misses an obstacle iff this
    distance is at least r (segment against the obstacle grown by r).
    """
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    circles = obstacles.circles
    circle_d = point_segment_distance(circles[None, :, :2], a[:, None, :], b[:, None, :]) - circles[None, :, 2]
    circle_d = np.maximum(circle_d, 0.0)
    if len(obstacles.polygons) == 0:
        return circle_d
    start, end = _polygon_edges(obstacles.polygons)
    edge_d = segment_segment_distance(
        a[:, None, None, :], b[:, None, None, :], start[None], end[None]
    ).min(axis=-1)
    inside = points_in_convex_polygons(a, obstacles.polygons)
    return np.concatenate([circle_d, np.where(inside, 0.0, edge_d)], axis=1)


def pairwise_disk_gaps(centers: Array, radii: Array) -> Array:
    """(M, N*(N-1)/2) gaps |c_i - c_j| - (r_i + r_j) for i < j, for (M, N, 2) centres."""
    i, j = np.triu_indices(len(radii), k=1)
    return np.linalg.norm(centers[:, i] - centers[:, j], axis=-1) - (radii[i] + radii[j])


def pairwise_disk_motion_gaps(start: Array, end: Array, radii: Array) -> Array:
    """(M, pairs) minimum gap between disks i < j moving linearly from ``start`` to ``end``.

    Both disks move at constant velocity over the same unit time, so their
    offset is linear in t and its squared norm a quadratic whose minimum over
    t in [0, 1] is at the clamped vertex.
    """
    i, j = np.triu_indices(len(radii), k=1)
    d0 = start[:, i] - start[:, j]
    velocity = (end[:, i] - end[:, j]) - d0
    vv = np.einsum("...k,...k->...", velocity, velocity)
    t = -np.einsum("...k,...k->...", d0, velocity) / np.where(vv > 0.0, vv, 1.0)
    t = np.clip(np.where(vv > 0.0, t, 0.0), 0.0, 1.0)
    closest = d0 + t[..., None] * velocity
    return np.linalg.norm(closest, axis=-1) - (radii[i] + radii[j])
