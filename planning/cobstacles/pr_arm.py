"""The (x, theta) C-obstacle of the PR arm among polygon obstacles, on a grid.

The bar at configuration (x, theta) is the segment from its joint to its tip.
It meets a closed simple polygon iff the segment meets one of its edges or
lies wholly inside it, i.e. its joint is inside (Lozano-Pérez 1983; the
course's PR-robot exercise). Both tests run vectorized, one theta row batch at
a time, on the bars whose bounding box reaches the polygon's (widened by
``PREFILTER_TOLERANCE``): a bar whose box misses it cannot touch it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.budget import Cost, cells_text, require_memory
from motionlab.geometry.polygons import points_in_padded_polygons
from motionlab.geometry.segments import segments_collide_kernel
from motionlab.geometry.types import Array, ProgressCallback
from motionlab.geometry.validation import integer, progress_callback, require_type
from motionlab.planning.cobstacles.grid import CObstacleGrid, periodic_axis, validated_obstacles
from motionlab.robots.pr_arm import PRArm

BYTES_PER_CELL_EDGE = 128
"""Peak memory per grid cell and edge of the largest obstacle, bytes (every cell is tested
against one polygon's edges at once; tracemalloc: ~126 with 5-edge polygons at 1000 x 1000)."""
CELL_EDGE_S = 1e-6
"""Time per cell and obstacle edge, seconds (measured ~0.55 us)."""


def pr_cost(x_count: int, theta_count: int, obstacle_edges: Sequence[int], field: str = "counts") -> Cost:
    """Estimated cost of ``pr_cobstacle`` on an ``x_count`` x ``theta_count`` grid against obstacles of ``obstacle_edges`` edges."""
    cells = float(x_count) * theta_count
    return Cost(
        field,
        cells_text((x_count, theta_count)),
        cells * BYTES_PER_CELL_EDGE * max(obstacle_edges, default=0),
        cells * sum(obstacle_edges) * CELL_EDGE_S,
    )

PREFILTER_TOLERANCE = 1e-9
"""Widening of the polygon boxes in the prefilter, relative to the largest coordinate (at least 1)."""

_BATCH_CELLS = 1 << 16
"""Grid cells per batch (whole theta rows): bounds temporary memory and paces the progress reports."""


def bar_hits_polygons(joint: Array, tip: Array, obstacles: Sequence[Array]) -> NDArray[np.bool_]:
    """(k,) whether each bar segment [joint_k, tip_k] touches any of the (validated) polygons."""
    hit = np.zeros(len(joint), dtype=bool)
    scale = max(1.0, float(np.abs(joint).max(initial=0.0)), float(np.abs(tip).max(initial=0.0)), *(float(np.abs(p).max()) for p in obstacles))
    tolerance = PREFILTER_TOLERANCE * scale
    low_ends, high_ends = np.minimum(joint, tip), np.maximum(joint, tip)
    for polygon in obstacles:
        near = np.flatnonzero(np.all((low_ends <= polygon.max(axis=0) + tolerance) & (high_ends >= polygon.min(axis=0) - tolerance), axis=1))
        start, end = joint[near], tip[near]
        edges_hit = segments_collide_kernel(start[:, None], end[:, None], polygon[None], np.roll(polygon, -1, axis=0)[None]).any(axis=1)
        hit[near] |= edges_hit | points_in_padded_polygons(start, polygon, np.asarray(len(polygon)))
    return hit


def pr_cobstacle(
    arm: PRArm,
    obstacles: Sequence[Array],
    x_count: int = 251,
    theta_count: int = 360,
    progress: ProgressCallback | None = None,
) -> CObstacleGrid:
    """Sample the PR arm's C-obstacle on an (theta, x) grid.

    Parameters
    ----------
    arm
        The robot (x limits, bar length, base height).
    obstacles
        Simple polygons (k, 2), workspace frame.
    x_count
        Samples of x over [x_min, x_max] inclusive.
    theta_count
        Samples of theta over [-pi, pi).
    progress
        Called as ``progress(done, theta_count)`` with the theta rows done after each batch.

    Returns
    -------
    CObstacleGrid
        Axes ``("theta", "x")``; ``occupied[i, j]`` for ``theta_i``, ``x_j``.

    Raises
    ------
    InputError
        If ``arm`` is not a ``PRArm``, an obstacle is not a simple polygon within +-``MAX_COORDINATE``, a count
        is not an integer of at least 2 (x) or 1 (theta), ``progress`` is not callable, or the grid would not
        fit in memory (checked before anything is allocated).
    """
    require_type(arm, PRArm, "arm", "a PRArm")
    polygons = validated_obstacles(obstacles)
    nx, nt = integer(x_count, "x_count", 2), integer(theta_count, "theta_count", 1)
    progress_callback(progress)
    require_memory(pr_cost(nx, nt, [len(p) for p in polygons], "x_count, theta_count"))
    xs, thetas = np.linspace(arm.x_min, arm.x_max, nx), periodic_axis(nt)
    occupied = np.zeros((len(thetas), len(xs)), dtype=bool)
    rows = max(1, _BATCH_CELLS // len(xs))
    for first in range(0, len(thetas), rows):
        theta_grid, x_grid = np.meshgrid(thetas[first : first + rows], xs, indexing="ij")
        joint, tip = arm.bar_segments(np.column_stack([x_grid.ravel(), theta_grid.ravel()]))
        occupied[first : first + rows] = bar_hits_polygons(joint, tip, polygons).reshape(theta_grid.shape)
        if progress is not None:
            progress(min(first + rows, len(thetas)), len(thetas))
    return CObstacleGrid(("theta", "x"), (thetas, xs), occupied)
