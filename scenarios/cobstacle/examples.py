"""The example robots and obstacles of ``motionlab cobstacle`` (its defaults) and of the README pictures.

Polygons are ``"x,y x,y ..."`` strings, the form the command line takes
(``parse_polygon`` reads them).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import bounded_array, decimal_number, short_repr
from motionlab.geometry.minkowski import DiskMinkowskiSum
from motionlab.geometry.shapes import meaningful_polygon
from motionlab.geometry.types import Array, ProgressCallback
from motionlab.planning.cobstacles.grid import CObstacleGrid
from motionlab.planning.cobstacles.rotating_disk import rotating_disk_cobstacle
from motionlab.planning.cobstacles.sampled import sampled_cobstacle

DISK_OBSTACLE = "0,0 4,0 4,3 2,1.2 0,3"
"""A non-convex polygon (a notch in the top) for the disk and rotating-disk C-obstacles."""

DISK_RADIUS = 0.6
"""Radius of the example disk robot."""

CONVEX_OBSTACLE = "3,3 6,3.5 5,6 2.5,5"
"""Convex obstacle O of the O ⊕ (−A) example."""

CONVEX_ROBOT = "0,0 1.5,0 0,1"
"""Convex robot A of the O ⊕ (−A) example, around its reference point."""

PR_OBSTACLES = ("5,3 9,3 9,7 5,7", "14,-7 21,-7 21,-2 17.5,-4.5 14,-2", "20,4 23,6 20,8")
"""Obstacles of the PR-arm example."""

SAMPLED_OBSTACLES = ("2,2 5,2 5,4 2,4", "7,6 10,5 9,9 8,7")
"""Obstacles of the sampled (x, y, theta) example."""

SAMPLED_ROBOT = "-1,-0.4 1,-0.4 1,0.4 0.1,0.4 0.1,1.2 -1,1.2"
"""An L-shaped robot for the sampled (x, y, theta) example."""

ROTATING_DISK_COUNTS = (60, 50, 24)
"""Grid points (x, y, theta) of the rotating-disk example."""

PR_COUNTS = (251, 360)
"""Grid points (x, theta) of the PR-arm example."""

SAMPLED_COUNTS = (60, 50, 36)
"""Grid points (x, y, theta) of the sampled example."""


def parse_polygon(text: str, field: str) -> Array:
    """Parse ``"x,y x,y ..."`` into a (k, 2) array of decimals within +-1e6, of a bounding-box diagonal of at least
    ``MIN_SIZE`` (``meaningful_polygon``: the command has no world to measure against); InputError naming ``field`` otherwise."""
    pairs = [pair.split(",") for pair in text.split()]
    if not pairs or any(len(p) != 2 for p in pairs):
        raise InputError(f"{field}: expected 'x,y' pairs separated by spaces, got {short_repr(text)}")
    vertices = bounded_array([[decimal_number(v, field) for v in pair] for pair in pairs], field, (None, 2))
    meaningful_polygon(vertices, field)
    return vertices


def bounds_around(polygons: Sequence[Array], margin: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """The x and y ranges of the polygons' bounding box grown by ``margin`` (workspace units)."""
    points = np.vstack(polygons)
    lo, hi = points.min(axis=0) - margin, points.max(axis=0) + margin
    return (float(lo[0]), float(hi[0])), (float(lo[1]), float(hi[1]))


def rotating_disk_grid(grown: DiskMinkowskiSum, counts: tuple[int, int, int], progress: ProgressCallback | None = None) -> CObstacleGrid:
    """The rotating disk's (x, y, theta) C-obstacle grid over the obstacle's box grown by twice the radius."""
    x_range, y_range = bounds_around([grown.vertices], 2.0 * grown.radius)
    return rotating_disk_cobstacle(grown, x_range, y_range, counts, progress=progress)


def sampled_grid(
    robot: Array, obstacles: Sequence[Array], counts: tuple[int, int, int], *, prefilter: bool = True, progress: ProgressCallback | None = None
) -> CObstacleGrid:
    """A polygon robot's sampled (x, y, theta) C-obstacle grid over the obstacles' box grown by the robot's reach + 0.5.

    The reach is the robot's circumradius about its reference point (its
    farthest vertex from the origin of its frame): turned to any theta, the
    robot stays within it, so the C-obstacle stays inside the window and no
    border cell is occupied. ``prefilter`` and ``progress`` are ``sampled_cobstacle``'s.
    """
    reach = float(np.linalg.norm(robot, axis=1).max())
    x_range, y_range = bounds_around(obstacles, reach + 0.5)
    return sampled_cobstacle(robot, obstacles, x_range, y_range, counts, prefilter=prefilter, progress=progress)
