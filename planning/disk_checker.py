"""Exact validity and clearance for a disk fleet among obstacles, in batches.

A configuration is valid when every disk lies inside the workspace, overlaps
no obstacle, and overlaps no other disk. Touching (zero clearance) is valid.
Straight-line motions are checked exactly: the workspace is convex, so a
motion stays inside when its endpoints do; each disk sweeps a segment, which
misses an obstacle when its distance to it is at least the disk's radius; and
the offset between two disks is linear in time, so their closest approach is
the minimum of a clamped quadratic.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from geometry.disk_kernels import (
    pairwise_disk_gaps,
    pairwise_disk_motion_gaps,
    point_obstacle_distance,
    segment_obstacle_distance,
)
from geometry.obstacle_set import ObstacleSet
from geometry.shapes import Rectangle, Shape
from robots.disk_fleet import DiskFleet

Array = NDArray[np.float64]


class DiskFleetChecker:
    """Batch validity and clearance for ``fleet`` in ``workspace`` among named ``obstacles``."""

    def __init__(self, workspace: Rectangle, fleet: DiskFleet, obstacles: Sequence[Shape], obstacle_names: Sequence[str]) -> None:
        self.workspace = workspace
        self.fleet = fleet
        self.obstacle_set = ObstacleSet.from_shapes(list(obstacles))
        order = self.obstacle_set.circle_index + self.obstacle_set.polygon_index
        self._column_names = [obstacle_names[i] for i in order]
        self._pairs = np.triu_indices(fleet.count, k=1)

    def _centers(self, q: Array) -> Array:
        return np.asarray(q, dtype=float).reshape(-1, self.fleet.count, 2)

    def _workspace_margin(self, centers: Array) -> Array:
        ws, r = self.workspace, self.fleet.radii
        margins = np.stack(
            [
                centers[..., 0] - ws.xmin - r,
                ws.xmax - centers[..., 0] - r,
                centers[..., 1] - ws.ymin - r,
                ws.ymax - centers[..., 1] - r,
            ],
            axis=-1,
        )
        return margins.min(axis=(-1, -2))

    def _obstacle_gaps(self, centers: Array) -> Array:
        """(M, N, n_obstacles) gap between each disk and each obstacle."""
        flat = centers.reshape(-1, 2)
        d = point_obstacle_distance(flat, self.obstacle_set)
        return d.reshape(centers.shape[0], self.fleet.count, -1) - self.fleet.radii[None, :, None]

    def state_clearance(self, q: Array) -> Array:
        """(M,) clearance of configurations (M, 2N) or (2N,): negative means a collision."""
        centers = self._centers(q)
        terms = [self._workspace_margin(centers)]
        if len(self.obstacle_set):
            terms.append(self._obstacle_gaps(centers).min(axis=(1, 2)))
        if self.fleet.count > 1:
            terms.append(pairwise_disk_gaps(centers, self.fleet.radii).min(axis=1))
        return np.min(np.stack(terms), axis=0)

    def motion_clearance(self, q0: Array, q1: Array) -> Array:
        """(M,) exact minimum clearance along straight-line motions q0 -> q1, each (M, 2N)."""
        a, b = self._centers(q0), self._centers(q1)
        terms = [np.minimum(self._workspace_margin(a), self._workspace_margin(b))]
        if len(self.obstacle_set):
            d = segment_obstacle_distance(a.reshape(-1, 2), b.reshape(-1, 2), self.obstacle_set)
            gaps = d.reshape(a.shape[0], self.fleet.count, -1) - self.fleet.radii[None, :, None]
            terms.append(gaps.min(axis=(1, 2)))
        if self.fleet.count > 1:
            terms.append(pairwise_disk_motion_gaps(a, b, self.fleet.radii).min(axis=1))
        return np.min(np.stack(terms), axis=0)

    def is_valid(self, q: Array) -> bool:
        """Whether one configuration (2N,) is collision-free and inside the workspace."""
        return bool(self.state_clearance(q)[0] >= 0.0)

    def is_motion_valid(self, q0: Array, q1: Array) -> bool:
        """Whether the straight-line motion q0 -> q1 is collision-free throughout (exact)."""
        return bool(self.motion_clearance(q0, q1)[0] >= 0.0)

    def path_clearance(self, path: Array) -> float:
        """Exact minimum clearance along a piecewise-linear path (k, 2N)."""
        path = np.asarray(path, dtype=float)
        if len(path) == 1:
            return float(self.state_clearance(path)[0])
        return float(self.motion_clearance(path[:-1], path[1:]).min())

    def explain_invalid(self, q: Array) -> str | None:
        """Why a configuration is invalid, naming disks and obstacles; None if it is valid."""
        centers = self._centers(q)
        ws, r = self.workspace, self.fleet.radii
        c = centers[0]
        for k in range(self.fleet.count):
            if not ws.contains(c[k : k + 1], margin=float(r[k]))[0]:
                return (
                    f"disk {k} at ({c[k, 0]:g}, {c[k, 1]:g}) with radius {r[k]:g} leaves the workspace "
                    f"[{ws.xmin:g}, {ws.ymin:g}, {ws.xmax:g}, {ws.ymax:g}]"
                )
        if len(self.obstacle_set):
            gaps = self._obstacle_gaps(centers)[0]
            hit = np.argwhere(gaps < 0.0)
            if len(hit):
                k, o = hit[0]
                return f"disk {k} at ({c[k, 0]:g}, {c[k, 1]:g}) collides with obstacle '{self._column_names[o]}'"
        if self.fleet.count > 1:
            gaps = pairwise_disk_gaps(centers, r)[0]
            bad = np.flatnonzero(gaps < 0.0)
            if len(bad):
                i, j = self._pairs[0][bad[0]], self._pairs[1][bad[0]]
                return f"disks {i} and {j} collide (centres {np.linalg.norm(c[i] - c[j]):g} apart, radii {r[i]:g} + {r[j]:g})"
        return None
