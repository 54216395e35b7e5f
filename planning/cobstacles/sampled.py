"""The C-obstacle of any planar polygonal robot, sampled on a grid of poses (x, y, theta).

The exact test of one placement against one obstacle is the polygon-polygon
test of ``motionlab.geometry.polygons``: every robot edge against every obstacle
edge, plus "robot vertex 0 in the obstacle" and "obstacle vertex 0 in the
robot". For each angle the robot polygon is rotated once, then two
bounding-box prefilters decide where that test can be true:

- per obstacle, only the reference points (x, y) where the rotated robot's
  axis-aligned box reaches the obstacle's box get the test at all;
- within those, each robot-edge / obstacle-edge pair is tested only where the
  two edges' boxes meet.

Boxes are widened by ``PREFILTER_TOLERANCE``. Two segments whose boxes are
apart do not meet, so every test left out would have said "no": the cells are
the same as with the exact test everywhere (``prefilter=False``), which the
tests check. The saving grows with the grid's extent around the obstacles.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.budget import Cost, cells_text, require_memory
from motionlab.geometry.polygons import bounded_polygon, padded_polygons_collide, points_in_padded_polygons
from motionlab.geometry.segments import segments_collide_kernel
from motionlab.geometry.types import Array, ProgressCallback
from motionlab.planning.cobstacles.grid import CObstacleGrid, validated_obstacles, xyt_grid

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

PREFILTER_TOLERANCE = 1e-9
"""Widening of the obstacle boxes in the prefilter, relative to the largest coordinate (at least 1):
far above the rounding of the placed coordinates, so the exact test decides every cell near a box edge."""


def rotate_polygon(local: Array, theta: float) -> Array:
    """The (k, 2) polygon rotated by ``theta`` (rad) about the origin."""
    c, s = np.cos(theta), np.sin(theta)
    return local @ np.array([[c, -s], [s, c]]).T


def translate_polygon(rotated: Array, x: Array, y: Array) -> Array:
    """(N, k, 2) copies of the (k, 2) polygon translated to each (x, y)."""
    return rotated[None] + np.column_stack([x, y])[:, None]


def place_polygon(local: Array, x: Array, y: Array, theta: float) -> Array:
    """(N, k, 2) copies of the (k, 2) polygon rotated by ``theta`` and translated to each (x, y)."""
    return translate_polygon(rotate_polygon(local, theta), x, y)


def _within(axis: Array, low: float, high: float) -> slice:
    """The indices of the sorted ``axis`` samples in [low, high]."""
    return slice(int(np.searchsorted(axis, low, side="left")), int(np.searchsorted(axis, high, side="right")))


def _reaching(xs: Array, ys: Array, moving: Array, fixed: Array, tolerance: float) -> tuple[slice, slice]:
    """Index ranges of the translations (xs[i], ys[j]) that bring the box of the ``moving`` points within ``tolerance`` of ``fixed``'s box."""
    low, high = fixed.min(axis=0) - tolerance, fixed.max(axis=0) + tolerance
    reach_low, reach_high = moving.min(axis=0), moving.max(axis=0)
    return _within(xs, low[0] - reach_high[0], high[0] - reach_low[0]), _within(ys, low[1] - reach_high[1], high[1] - reach_low[1])


def _exact_hits(rotated: Array, polygon: Array, xs: Array, ys: Array) -> NDArray[np.bool_]:
    """(len(ys), len(xs)): the exact test of the robot, already rotated, at every (x, y) against one obstacle."""
    y_grid, x_grid = np.meshgrid(ys, xs, indexing="ij")
    placed = translate_polygon(rotated, x_grid.ravel(), y_grid.ravel())
    batch = np.broadcast_to(polygon, (len(placed), *polygon.shape))
    hits = padded_polygons_collide(placed, np.full(len(placed), len(rotated)), batch, np.full(len(placed), len(polygon)))
    return hits.reshape(y_grid.shape)


def _filtered_hits(rotated: Array, polygon: Array, xs: Array, ys: Array, tolerance: float) -> tuple[slice, slice, NDArray[np.bool_]]:
    """The exact test of the robot, already rotated, against one obstacle, run only where the boxes allow (module notes).

    Returns the (y, x) index ranges of the block of reference points whose robot box reaches
    the obstacle's, and the hits in that block; every placement outside it misses.
    """
    x_block, y_block = _reaching(xs, ys, rotated, polygon, tolerance)
    bx, by = xs[x_block], ys[y_block]
    hits = np.zeros((len(by), len(bx)), dtype=bool)
    if hits.size == 0:
        return y_block, x_block, hits
    y_grid, x_grid = np.meshgrid(by, bx, indexing="ij")
    placed = translate_polygon(rotated, x_grid.ravel(), y_grid.ravel())
    m, n = len(rotated), len(polygon)
    contained = points_in_padded_polygons(placed[:, 0], polygon, np.asarray(n))
    contained |= points_in_padded_polygons(polygon[0], placed, np.full(len(placed), m))
    hits[:] = contained.reshape(hits.shape)
    block = placed.reshape(len(by), len(bx), m, 2)
    for j in range(m):
        for k in range(n):
            side = polygon[[k, (k + 1) % n]]
            x_pair, y_pair = _reaching(bx, by, rotated[[j, (j + 1) % m]], side, tolerance)
            near = block[y_pair, x_pair]
            hits[y_pair, x_pair] |= segments_collide_kernel(near[..., j, :], near[..., (j + 1) % m, :], side[0], side[1])
    return y_block, x_block, hits


def sampled_cobstacle(
    robot: Array,
    obstacles: Sequence[Array],
    x_range: tuple[float, float],
    y_range: tuple[float, float],
    counts: tuple[int, int, int] = (60, 60, 36),
    *,
    prefilter: bool = True,
    progress: ProgressCallback | None = None,
) -> CObstacleGrid:
    """Sample the C-obstacle of a rigid polygonal robot on a (theta, y, x) grid.

    Parameters
    ----------
    robot
        (k, 2) simple polygon in the robot frame (reference point at the origin), coordinates
        within +-``MAX_COORDINATE``.
    obstacles
        Simple polygons (n, 2), workspace frame, coordinates within +-``MAX_COORDINATE``.
    x_range, y_range
        Inclusive ranges (low, high) of the reference point, workspace units.
    counts
        Samples (n_x, n_y, n_theta), n_x, n_y >= 2; theta covers [-pi, pi).
    prefilter
        Run the exact test only where bounding boxes allow (module notes). False
        runs it at every cell: the same cells, slower; the reference the tests
        and ``motionlab.scenarios.cobstacle.bench`` compare with.
    progress
        Called as ``progress(done, n_theta)`` after each theta slice.

    Returns
    -------
    CObstacleGrid
        Axes ``("theta", "y", "x")``.

    Raises
    ------
    InputError
        Naming the argument: a robot or obstacle that is not a simple polygon within the bound, a
        bad range or count, a ``progress`` that is not callable, or a grid that does not fit in memory.
    """
    local = bounded_polygon(robot, "robot")
    polygons = validated_obstacles(obstacles)
    grid = xyt_grid(counts, x_range, y_range, progress)
    require_memory(sampled_cost(grid.counts, len(local), [len(p) for p in polygons]))
    xs, ys, thetas = grid.axes()
    tolerance = PREFILTER_TOLERANCE * max(1.0, *(float(np.abs(a).max()) for a in (xs, ys, local, *polygons)))
    occupied = np.zeros((len(thetas), len(ys), len(xs)), dtype=bool)
    for i, theta in enumerate(thetas):
        rotated = rotate_polygon(local, float(theta))
        for polygon in polygons:
            if prefilter:
                y_block, x_block, hits = _filtered_hits(rotated, polygon, xs, ys, tolerance)
                occupied[i, y_block, x_block] |= hits
            else:
                occupied[i] |= _exact_hits(rotated, polygon, xs, ys)
        if progress is not None:
            progress(i + 1, len(thetas))
    return CObstacleGrid(("theta", "y", "x"), (thetas, ys, xs), occupied)
