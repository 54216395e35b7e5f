"""Obstacles packed into arrays for the batch kernels.

Disks become rows ``(cx, cy, r)``; every polygonal shape (rectangle, oriented
box, convex polygon) becomes a row of a padded (P, K, 2) vertex array, the
short polygons padded by repeating their last vertex. A repeated vertex adds a
zero-length edge, which changes neither containment nor distances.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.shapes import Disk, Shape, polygon_vertices


@dataclass(frozen=True, eq=False)
class ObstacleSet:
    """Obstacles as arrays: ``circles`` (C, 3) and ``polygons`` (P, K, 2), counter-clockwise."""

    circles: NDArray[np.float64]
    polygons: NDArray[np.float64]
    circle_index: tuple[int, ...]
    polygon_index: tuple[int, ...]

    @staticmethod
    def from_shapes(shapes: Sequence[Shape]) -> ObstacleSet:
        """Pack shapes; ``circle_index``/``polygon_index`` map rows back to ``shapes`` positions."""
        circles = [(s.pose.x, s.pose.y, s.radius) for s in shapes if isinstance(s, Disk)]
        circle_index = tuple(i for i, s in enumerate(shapes) if isinstance(s, Disk))
        polygon_index = tuple(i for i, s in enumerate(shapes) if not isinstance(s, Disk))
        vertex_lists = [polygon_vertices(shapes[i]) for i in polygon_index]
        k = max((len(v) for v in vertex_lists), default=3)
        padded = np.zeros((len(vertex_lists), k, 2))
        for row, vertices in enumerate(vertex_lists):
            padded[row, : len(vertices)] = vertices
            padded[row, len(vertices) :] = vertices[-1]
        return ObstacleSet(np.array(circles, dtype=float).reshape(-1, 3), padded, circle_index, polygon_index)

    def __len__(self) -> int:
        return len(self.circles) + len(self.polygons)
