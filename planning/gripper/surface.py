"""The boundary of the free C-space as a triangle mesh, periodic across the 2 pi seams.

The free grid is wrapped by one layer on the high side of every axis (cell
index ``n`` is cell 0 again, angle 2 pi is angle 0) and then contoured at
level ``LEVEL`` by marching cubes (Lorensen & Cline 1987, "Marching cubes: a high
resolution 3D surface construction algorithm", SIGGRAPH; scikit-image's
implementation follows Lewiner et al. 2003, "Efficient implementation of
marching cubes' cases with topological guarantees", J. Graphics Tools). The
mesh therefore lives in the cube [0, 2 pi]^3 and
its pieces on opposite faces match: glued along the seams, it is closed,
for every grid of at least 3 points per axis (along a 2-point axis both
neighbours of a cell are the same cell, and the glued surface folds).
"""

from __future__ import annotations

import logging
import math

import numpy as np
import trimesh
from numpy.typing import NDArray
from skimage import measure

from motionlab.geometry.errors import InputError

logger = logging.getLogger(__name__)

LEVEL = 0.51
"""Contour level on the 0/1 field. Exactly 1/2 would make every face with two
diagonal free corners a tie in the ambiguity test, and the ties give
non-manifold edges; just above 1/2 the free cells that share only an edge or a
corner stay apart (the same face-neighbour connectivity as
``motionlab.planning.gripper.components``) and every edge has exactly two triangles. The
vertices move by 1 % of a cell."""


def free_surface(free: NDArray[np.bool_]) -> trimesh.Trimesh:
    """Marching-cubes surface of the free cells, treating the grid as periodic.

    Parameters
    ----------
    free : ndarray of bool (n1, n2, n3)
        True on free cells; cell ``(i, j, k)`` sits at angles ``2 pi (i/n1, j/n2, k/n3)``.

    Returns
    -------
    trimesh.Trimesh
        Vertices in radians within [0, 2 pi]^3, faces oriented with normals out
        of free space. Empty when the grid is all free or all blocked.
    """
    array = np.asarray(free)
    if array.ndim != 3 or array.dtype != np.bool_ or min(array.shape) < 2:
        raise InputError(
            f"free: expected a 3-D bool grid with at least 2 cells per axis, got {array.dtype} of shape {array.shape}"
        )
    if array.all() or not array.any():
        return trimesh.Trimesh(np.empty((0, 3)), np.empty((0, 3), dtype=np.int64))
    field = np.pad(array, [(0, 1)] * 3, mode="wrap").astype(np.float32)
    spacing = tuple(2.0 * math.pi / n for n in array.shape)
    vertices, faces, _, _ = measure.marching_cubes(field, level=LEVEL, spacing=spacing, gradient_direction="ascent")
    mesh = trimesh.Trimesh(vertices, faces, process=True)
    logger.info("free surface: %d vertices, %d faces", len(mesh.vertices), len(mesh.faces))
    return mesh
