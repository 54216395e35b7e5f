"""Per-obstacle C-obstacles of a differential drive, sampled on an (x, y, theta) grid.

For every obstacle separately, the grid poses where the robot's footprint
touches or overlaps it (closed sets), computed by the vectorized SAT kernel
(``motionlab.geometry.footprint_kernels``) in one batch over all poses. The grid spans
the workspace (the range of the reference point) with its own resolution per
axis; theta covers [-pi, pi).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.budget import Cost, cells_text, require_memory
from motionlab.geometry.footprint_kernels import FootprintKernel
from motionlab.geometry.shapes import Rectangle, Shape
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import positive_float
from motionlab.planning.cobstacles.grid import CObstacleGrid, periodic_axis
from motionlab.robots.diff_drive import DiffDrive


@dataclass(frozen=True, eq=False)
class SE2CObstacles:
    """C-obstacles of several obstacles on one grid.

    Attributes
    ----------
    names
        Obstacle names, one per C-obstacle.
    xs, ys, thetas
        Grid samples (workspace units, workspace units, rad).
    occupied
        (M, n_theta, n_y, n_x) bool: obstacle m is hit at pose (xs[i], ys[j], thetas[k])
        where ``occupied[m, k, j, i]``.
    """

    names: tuple[str, ...]
    xs: Array
    ys: Array
    thetas: Array
    occupied: NDArray[np.bool_]

    def grid(self, name: str) -> CObstacleGrid:
        """The C-obstacle of obstacle ``name`` as a ``CObstacleGrid`` with axes (theta, y, x)."""
        if name not in self.names:
            raise InputError(f"name: unknown obstacle {name!r}; expected one of {', '.join(self.names)}")
        return CObstacleGrid(("theta", "y", "x"), (self.thetas, self.ys, self.xs), self.occupied[self.names.index(name)])

    def points(self, index: int) -> Array:
        """(P, 3) poses (x, y, theta) of the occupied cells of C-obstacle ``index``."""
        k, j, i = np.nonzero(self.occupied[index])
        return np.column_stack([self.xs[i], self.ys[j], self.thetas[k]])

    @property
    def union(self) -> NDArray[np.bool_]:
        """(n_theta, n_y, n_x) poses that hit any obstacle."""
        return np.any(self.occupied, axis=0)


def _samples(low: float, high: float, step: float) -> Array:
    count = int(math.floor((high - low) / step + 1e-9)) + 1
    return low + step * np.arange(count, dtype=np.float64)


CELL_OBSTACLE_BYTES = 120
"""Peak memory per grid cell and obstacle of ``se2_cobstacles``, bytes (tracemalloc ~60), rounded up."""
CELL_OBSTACLE_S = 3e-6
"""Least time per grid cell and obstacle, seconds (measured ~1.3 us with a 4-vertex footprint)."""
CELL_OBSTACLE_VERTEX_S = 1e-6
"""Time per grid cell, obstacle and footprint vertex, seconds: ``FootprintKernel.pose_hits`` took 0.39 us per
vertex with 4 vertices and 0.79 us with 100 (80 us per pose and obstacle), rounded up."""


def se2_cobstacles_cost(
    workspace: Rectangle, obstacles: int, resolution: tuple[float, float, float], field: str = "resolution", footprint_vertices: int = 4
) -> Cost:
    """Estimated cost of ``se2_cobstacles`` over ``workspace`` with ``obstacles`` obstacles at ``resolution`` (dx, dy, dtheta)
    for a footprint of ``footprint_vertices`` vertices."""
    dx, dy, dt = (positive_float(r, f"{field}[{i}]") for i, r in enumerate(resolution))
    counts = (
        math.floor((workspace.xmax - workspace.xmin) / dx) + 1,
        math.floor((workspace.ymax - workspace.ymin) / dy) + 1,
        math.ceil(2.0 * math.pi / dt),
    )
    cells = float(math.prod(counts)) * max(obstacles, 1)
    what = f"the C-obstacles of {obstacles} obstacle{'s' * (obstacles != 1)} on {cells_text(counts)}"
    per_cell_s = max(CELL_OBSTACLE_S, CELL_OBSTACLE_VERTEX_S * footprint_vertices)
    return Cost(field, what, cells * CELL_OBSTACLE_BYTES, cells * per_cell_s)


def se2_cobstacles(
    robot: DiffDrive,
    workspace: Rectangle,
    obstacles: Sequence[Shape],
    names: Sequence[str],
    resolution: tuple[float, float, float] = (0.05, 0.05, math.pi / 18),
) -> SE2CObstacles:
    """Sample each obstacle's C-obstacle on a grid over ``workspace`` x [-pi, pi).

    Parameters
    ----------
    robot
        The differential drive (its footprint).
    workspace
        Range of the reference point.
    obstacles, names
        Obstacle shapes and their names.
    resolution
        Grid steps (dx, dy, dtheta) in workspace units and radians, each > 0;
        theta gets ``ceil(2 pi / dtheta)`` samples.

    Raises
    ------
    InputError
        For a non-positive resolution or mismatched names.
    """
    if len(resolution) != 3:
        raise InputError(f"resolution: expected (dx, dy, dtheta), got {resolution!r}")
    dx, dy, dt = (positive_float(r, f"resolution[{i}]") for i, r in enumerate(resolution))
    if len(names) != len(obstacles):
        raise InputError("names: expected one name per obstacle")
    require_memory(se2_cobstacles_cost(workspace, len(obstacles), (dx, dy, dt), footprint_vertices=len(robot.footprint)))
    xs, ys = _samples(workspace.xmin, workspace.xmax, dx), _samples(workspace.ymin, workspace.ymax, dy)
    thetas = periodic_axis(math.ceil(2.0 * math.pi / dt - 1e-9))
    t, y, x = np.meshgrid(thetas, ys, xs, indexing="ij")
    poses = np.column_stack([x.ravel(), y.ravel(), t.ravel()])
    hits = FootprintKernel(robot.footprint, obstacles).pose_hits(poses)
    occupied = np.ascontiguousarray(hits.T.reshape(len(obstacles), *t.shape))
    return SE2CObstacles(tuple(names), xs, ys, thetas, occupied)
