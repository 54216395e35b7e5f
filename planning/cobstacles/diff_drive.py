"""Per-obstacle C-obstacles of a differential drive, sampled on an (x, y, theta) grid.

For every obstacle separately, the grid poses where the robot's footprint
touches or overlaps it (closed sets), computed by the vectorized SAT kernel
(``motionlab.geometry.footprint_kernels``) in one batch over all poses. The grid spans
the workspace (the range of the reference point) with its own resolution per
axis; theta covers [-pi, pi).

A picture of them needs no particular grid, so ``picture_resolution`` picks
one that fits ``PICTURE_WORK_S``: the asked-for steps where they fit,
otherwise square (x, y) cells just coarse enough (the heading step kept),
or none at all when fewer than ``MIN_PICTURE_CELLS`` (x, y) cells would fit
(many obstacles, a footprint of many vertices). A large room thus gets a
coarser picture instead of refusing the run that wanted it.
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
from motionlab.geometry.validation import integer, positive_float, require_type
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
        """(P, 3) poses (x, y, theta) of the occupied cells of C-obstacle ``index`` (``InputError`` outside 0..M-1)."""
        index = integer(index, "index", 0)
        if index >= len(self.names):
            raise InputError(f"index: expected a C-obstacle index from 0 to {len(self.names) - 1}, got {index}")
        k, j, i = np.nonzero(self.occupied[index])
        return np.column_stack([self.xs[i], self.ys[j], self.thetas[k]])

    @property
    def resolution(self) -> tuple[float, float, float]:
        """Grid steps (dx, dy, dtheta) in workspace units and rad (an axis of one sample has step 0)."""
        return tuple(float(axis[1] - axis[0]) if len(axis) > 1 else 0.0 for axis in (self.xs, self.ys, self.thetas))  # type: ignore[return-value]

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


PICTURE_WORK_S = 2.0
"""Budget of a picture's C-obstacle grid, estimated single-core seconds (``se2_cobstacles_cost``, which
overestimates about 2-6x): the built-in room's 0.1 x 0.1 x 15 deg grid is estimated at ~1 s, and its peak
memory stays under 100 MB."""

MIN_PICTURE_CELLS = 64
"""Fewest (x, y) grid cells (8 x 8) that make a picture worth drawing."""


def _square_step(width: float, height: float, cells: int) -> float:
    """The smallest step d with (width / d + 1) (height / d + 1) <= cells, for positive sides and ``cells`` >= 1
    (workspace units): the positive root in 1 / d of that quadratic."""
    area, perimeter = width * height, width + height
    inverse = (-perimeter + math.sqrt(perimeter * perimeter + 4.0 * area * (cells - 1))) / (2.0 * area)
    return 1.0 / inverse


def picture_resolution(
    workspace: Rectangle,
    obstacles: int,
    footprint_vertices: int,
    finest: tuple[float, float, float] = (0.1, 0.1, math.pi / 12),
    work_s: float = PICTURE_WORK_S,
) -> tuple[float, float, float] | None:
    """The grid steps (dx, dy, dtheta) of a C-obstacle picture over ``workspace`` that fit ``work_s`` (module notes).

    Parameters
    ----------
    workspace
        Range of the reference point.
    obstacles, footprint_vertices
        Number of obstacles, and of the footprint's vertices (both scale the cost).
    finest
        Steps wanted (workspace units, workspace units, rad), each > 0.
    work_s
        Estimated seconds the grid may take (``se2_cobstacles_cost``), > 0.

    Returns
    -------
    tuple or None
        ``finest`` if it fits; else square (x, y) steps, the coarsest needed and no finer than ``finest``,
        with ``finest``'s heading step; None if fewer than ``MIN_PICTURE_CELLS`` (x, y) cells fit.

    Raises
    ------
    InputError
        For a non-positive step or budget.
    """
    dx, dy, dt = (positive_float(r, f"finest[{i}]") for i, r in enumerate(finest))
    work_s = positive_float(work_s, "work_s")
    wanted = se2_cobstacles_cost(workspace, obstacles, (dx, dy, dt), "finest", footprint_vertices)
    if wanted.work_s <= work_s:
        return (dx, dy, dt)
    width, height = workspace.xmax - workspace.xmin, workspace.ymax - workspace.ymin
    xy_cells = (math.floor(width / dx) + 1) * (math.floor(height / dy) + 1)
    fitting = math.floor(work_s / (wanted.work_s / xy_cells))
    if fitting < MIN_PICTURE_CELLS:
        return None
    step = max(dx, dy, _square_step(width, height, fitting))
    return (step, step, dt)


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
        For a ``robot`` that is not a ``DiffDrive``, a ``workspace`` that is not a ``Rectangle``, a
        non-positive resolution or mismatched names.
    """
    require_type(robot, DiffDrive, "robot", "a DiffDrive")
    require_type(workspace, Rectangle, "workspace", "a Rectangle")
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
