"""Simple polygons (convex or not) as meshes for the viewer: a vertical wall along every edge.

The viewer's ``add_shape`` takes convex shapes only; a wall mesh shows any
simple polygon, holes included, without triangulating its interior.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import trimesh

from motionlab.geometry.errors import InputError

from motionlab.geometry.types import Array
from motionlab.geometry.validation import positive_float


def wall_mesh(rings: Sequence[Array], height: float) -> trimesh.Trimesh:
    """A mesh of vertical quads of ``height`` (workspace units) over every edge of every (k, 2) ring."""
    top = positive_float(height, "wall height")
    if len(rings) == 0:
        raise InputError("rings: expected at least one polygon ring")
    vertices, faces = [], []
    offset = 0
    for ring in rings:
        ring = np.asarray(ring, dtype=float)
        k = len(ring)
        vertices.append(np.vstack([np.column_stack([ring, np.zeros(k)]), np.column_stack([ring, np.full(k, top)])]))
        i = np.arange(k)
        j = (i + 1) % k
        quads = np.column_stack([i, j, k + j, k + i]) + offset
        faces.append(np.vstack([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]]))
        offset += 2 * k
    return trimesh.Trimesh(np.vstack(vertices), np.vstack(faces), process=False)


def ribbon_mesh(points: Array, width: float, z: float = 0.0) -> trimesh.Trimesh:
    """A flat strip of ``width`` (workspace units) at height ``z`` along a (k, 2) polyline: one quad per segment."""
    half = 0.5 * positive_float(width, "ribbon width")
    p = np.asarray(points, dtype=float)
    a, b = p[:-1], p[1:]
    direction = b - a
    length = np.linalg.norm(direction, axis=1)
    keep = length > 0.0
    if not np.any(keep):
        raise InputError("ribbon: expected a polyline with at least one segment of positive length")
    a, b, direction, length = a[keep], b[keep], direction[keep], length[keep]
    normal = half * np.column_stack([-direction[:, 1], direction[:, 0]]) / length[:, None]
    corners = np.stack([a - normal, b - normal, b + normal, a + normal], axis=1).reshape(-1, 2)
    vertices = np.column_stack([corners, np.full(len(corners), z)])
    base = 4 * np.arange(len(a))[:, None]
    faces = np.vstack([base + [0, 1, 2], base + [0, 2, 3]])
    return trimesh.Trimesh(vertices, faces, process=False)
