"""Surfaces of sampled 3-D C-obstacles for drawing (marching cubes over the occupancy grid)."""

from __future__ import annotations

import numpy as np
import trimesh
from skimage.measure import marching_cubes

from motionlab.geometry.budget import Cost, cells_text
from motionlab.geometry.errors import InputError
from motionlab.planning.cobstacles.grid import CObstacleGrid

CELL_BYTES = 150
"""Peak memory per grid cell of a surface picture and page (marching cubes, mesh, figure), bytes
(measured ~80 with the grid at 120 x 100 x 72), rounded up."""
CELL_S = 3e-6
"""Time per grid cell of a surface picture and page, seconds (measured ~1.5 us), rounded up."""


def surface_cost(counts: tuple[int, ...], field: str) -> Cost:
    """Estimated cost of drawing the surface of a grid with ``counts`` cells per axis (the figure and the page)."""
    cells = float(np.prod(np.asarray(counts, dtype=float)))
    return Cost(field, f"the surface of {cells_text(counts)}", cells * CELL_BYTES, cells * CELL_S)


def grid_surface(grid: CObstacleGrid) -> trimesh.Trimesh:
    """The boundary surface of a (theta, y, x) occupancy grid as a mesh with vertices in (x, y, theta).

    The grid is padded with free cells so the surface is closed; vertices are
    in workspace units (x, y) and radians (theta).
    """
    if grid.occupied.ndim != 3 or not grid.occupied.any():
        raise InputError(f"grid: expected a 3-D grid with occupied cells, got shape {grid.occupied.shape}")
    padded = np.pad(grid.occupied.astype(np.float32), 1)
    verts, faces, _, _ = marching_cubes(padded, level=0.5)
    coordinates = []
    for axis, values in enumerate(grid.values):
        index = np.arange(-1, len(values) + 1)
        step = values[1] - values[0] if len(values) > 1 else 1.0
        coordinates.append(np.interp(verts[:, axis], index + 1, values[0] + index * step))
    theta, y, x = coordinates
    return trimesh.Trimesh(np.column_stack([x, y, theta]), faces, process=False)
