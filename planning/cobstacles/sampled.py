"""The C-obstacle of any planar polygonal robot, sampled on a grid of poses (x, y, theta).

For each angle the robot polygon is rotated once, then translated to every
(x, y) of the grid, and all placements are tested against every obstacle in
one vectorized polygon-polygon pass (edge pairs plus containment, see
``motionlab.geometry.polygons``). Cost: O(n_theta * n_x * n_y * m * n) segment tests
for an m-gon robot and n-gon obstacles, done by numpy.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from motionlab.geometry.budget import Cost, cells_text, require_memory
from motionlab.geometry.polygons import padded_polygons_collide, validate_simple_polygon
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array
from motionlab.planning.cobstacles.grid import CObstacleGrid, grid_axis, periodic_axis, validated_obstacles

SLICE_BYTES_PER_EDGE_PAIR = 140
"""Peak temporary memory of one theta slice per (x, y) cell and robot-obstacle edge pair, bytes
(tracemalloc: ~133 for a 6-gon robot against 4-gons at 200 x 200)."""
CELL_EDGE_PAIR_S = 1e-6
"""Time per cell and robot-obstacle edge pair, seconds (measured ~0.45 us)."""


def sampled_cost(counts: tuple[int, int, int], robot_edges: int, obstacle_edges: Sequence[int], field: str = "counts") -> Cost:
    """Estimated cost of ``sampled_cobstacle`` with ``counts`` samples, a robot of ``robot_edges`` edges and
    obstacles of ``obstacle_edges`` edges."""
    nx, ny, nt = (int(c) for c in counts)
    cells = float(nx) * ny * nt
    slice_bytes = float(nx) * ny * SLICE_BYTES_PER_EDGE_PAIR * robot_edges * max(obstacle_edges, default=0)
    return Cost(field, cells_text(counts), cells + slice_bytes, cells * robot_edges * sum(obstacle_edges) * CELL_EDGE_PAIR_S)


def place_polygon(local: Array, x: Array, y: Array, theta: float) -> Array:
    """(N, k, 2) copies of the (k, 2) polygon rotated by ``theta`` and translated to each (x, y)."""
    c, s = np.cos(theta), np.sin(theta)
    rotated = local @ np.array([[c, -s], [s, c]]).T
    return rotated[None] + np.column_stack([x, y])[:, None]


def sampled_cobstacle(
    robot: Array,
    obstacles: Sequence[Array],
    x_range: tuple[float, float],
    y_range: tuple[float, float],
    counts: tuple[int, int, int] = (60, 60, 36),
) -> CObstacleGrid:
    """Sample the C-obstacle of a rigid polygonal robot on a (theta, y, x) grid.

    Parameters
    ----------
    robot
        (k, 2) simple polygon in the robot frame (reference point at the origin).
    obstacles
        Simple polygons (n, 2), workspace frame.
    x_range, y_range
        Inclusive ranges of the reference point, workspace units.
    counts
        Samples (n_x, n_y, n_theta); theta covers [-pi, pi).

    Returns
    -------
    CObstacleGrid
        Axes ``("theta", "y", "x")``.
    """
    local = validate_simple_polygon(robot, "robot")
    polygons = validated_obstacles(obstacles)
    if len(counts) != 3:
        raise InputError(f"counts: expected (n_x, n_y, n_theta), got {counts!r}")
    xs = grid_axis(*x_range, counts[0], "x")
    ys = grid_axis(*y_range, counts[1], "y")
    thetas = periodic_axis(counts[2])
    require_memory(sampled_cost((len(xs), len(ys), len(thetas)), len(local), [len(p) for p in polygons]))
    y_grid, x_grid = np.meshgrid(ys, xs, indexing="ij")
    occupied = np.zeros((len(thetas), len(ys), len(xs)), dtype=bool)
    k = np.full(x_grid.size, len(local))
    for i, theta in enumerate(thetas):
        placed = place_polygon(local, x_grid.ravel(), y_grid.ravel(), float(theta))
        hit = np.zeros(x_grid.size, dtype=bool)
        for polygon in polygons:
            batch = np.broadcast_to(polygon, (x_grid.size, *polygon.shape))
            hit |= padded_polygons_collide(placed, k, batch, np.full(x_grid.size, len(polygon)))
        occupied[i] = hit.reshape(y_grid.shape)
    return CObstacleGrid(("theta", "y", "x"), (thetas, ys, xs), occupied)
