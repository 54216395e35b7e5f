"""The C-obstacle of a disk robot that translates *and rotates*, (x, y, theta), on a grid.

A pose (x, y, theta) puts the disk's centre at (x, y) + R(theta) c, where c
is the centre in the robot frame. For the usual disk centred on its reference
point (c = 0) the disk occupies the same set whatever theta is, so every
theta-slice of the C-obstacle is the 2-D one, the polygon grown by the radius
(``motionlab.geometry.minkowski.DiskMinkowskiSum``): the 3-D C-obstacle is that set
extruded along theta. With c != 0 the slices are the same set shifted by
R(theta) c (a twisted tube), which ``extrusion_mismatch`` detects.

Only the disk centres within the radius of the polygon's bounding box (widened
by ``PREFILTER_TOLERANCE``) get the exact distance test; the others are farther
than the radius from the polygon, so they are free.
"""

from __future__ import annotations

import numpy as np

from motionlab.geometry.budget import Cost, cells_text, require_memory
from motionlab.geometry.minkowski import DiskMinkowskiSum, polygon_distance
from motionlab.geometry.types import ProgressCallback
from motionlab.geometry.validation import finite_array, require_type
from motionlab.planning.cobstacles.grid import CObstacleGrid, xyt_grid

PREFILTER_TOLERANCE = 1e-9
"""Widening of the prefilter box, relative to the largest coordinate (at least 1)."""

SLICE_BYTES_PER_CELL = 480
"""Peak temporary memory per (x, y) cell of one theta slice, bytes (tracemalloc: ~460 at 200 x 200)."""
CELL_EDGE_S = 1e-6
"""Time per cell and edge of the grown polygon, seconds (measured ~0.4 us)."""


def rotating_disk_cost(counts: tuple[int, int, int], edges: int, field: str = "counts") -> Cost:
    """Estimated cost of ``rotating_disk_cobstacle`` with ``counts`` samples and a grown polygon of ``edges`` edges."""
    nx, ny, nt = (int(c) for c in counts)
    cells = float(nx) * ny * nt
    return Cost(field, cells_text(counts), cells + float(nx) * ny * SLICE_BYTES_PER_CELL, cells * edges * CELL_EDGE_S)


def rotating_disk_cobstacle(
    grown: DiskMinkowskiSum,
    x_range: tuple[float, float],
    y_range: tuple[float, float],
    counts: tuple[int, int, int] = (80, 80, 36),
    center: tuple[float, float] = (0.0, 0.0),
    progress: ProgressCallback | None = None,
) -> CObstacleGrid:
    """Sample the (theta, y, x) C-obstacle of a rotating disk by placing the disk at every pose.

    Parameters
    ----------
    grown
        The obstacle grown by the disk radius (its 2-D C-obstacle).
    x_range, y_range
        Inclusive ranges (low, high) of the reference point, workspace units.
    counts
        Samples (n_x, n_y, n_theta), n_x, n_y >= 2; theta covers [-pi, pi).
    center
        Disk centre in the robot frame, workspace units.
    progress
        Called as ``progress(done, n_theta)`` after each theta slice.

    Returns
    -------
    CObstacleGrid
        Axes ``("theta", "y", "x")``.

    Raises
    ------
    InputError
        Naming the argument: a ``grown`` that is not a ``DiskMinkowskiSum``, a bad range, count or
        centre, a ``progress`` that is not callable, or a grid that does not fit in memory.
    """
    require_type(grown, DiskMinkowskiSum, "grown", "a DiskMinkowskiSum")
    grid = xyt_grid(counts, x_range, y_range, progress)
    offset = finite_array(center, "center", (2,))
    require_memory(rotating_disk_cost(grid.counts, len(grown.vertices)))
    xs, ys, thetas = grid.axes()
    y_grid, x_grid = np.meshgrid(ys, xs, indexing="ij")
    positions = np.column_stack([x_grid.ravel(), y_grid.ravel()])
    scale = max(1.0, *(float(np.abs(a).max()) for a in (xs, ys, offset, grown.vertices)))
    reach = grown.radius + PREFILTER_TOLERANCE * scale
    low, high = grown.vertices.min(axis=0) - reach, grown.vertices.max(axis=0) + reach
    occupied = np.zeros((len(thetas), len(ys), len(xs)), dtype=bool)
    for i, theta in enumerate(thetas):
        c, s = np.cos(theta), np.sin(theta)
        centres = positions + np.array([c * offset[0] - s * offset[1], s * offset[0] + c * offset[1]])
        near = np.flatnonzero(np.all((centres >= low) & (centres <= high), axis=1))
        # grown.contains without its +-MAX_COORDINATE check on points: a centre near the box may lie up to a radius beyond it
        occupied[i].ravel()[near] = polygon_distance(centres[near], grown.vertices) <= grown.radius
        if progress is not None:
            progress(i + 1, len(thetas))
    return CObstacleGrid(("theta", "y", "x"), (thetas, ys, xs), occupied)


def extrusion_mismatch(grid: CObstacleGrid) -> int:
    """Number of cells whose value differs from the theta = first slice (0 iff the grid is an extrusion)."""
    return int(np.count_nonzero(grid.occupied != grid.occupied[:1]))
