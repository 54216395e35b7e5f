"""The C-obstacle inputs: polygons written as ``"x,y x,y ..."``, the example geometry, the grid ranges around it.

The examples are ``motionlab cobstacle``'s defaults and what
``motionlab.scenarios.cobstacle.bench`` measures.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array

DEFAULT_OBSTACLE = "0,0 4,0 4,3 2,1.2 0,3"
"""Non-convex (a notch in the top): the disk and rotating-disk obstacle."""
DEFAULT_CONVEX = "3,3 6,3.5 5,6 2.5,5"
DEFAULT_ROBOT = "0,0 1.5,0 0,1"
DEFAULT_PR_OBSTACLES = ("5,3 9,3 9,7 5,7", "14,-7 21,-7 21,-2 17.5,-4.5 14,-2", "20,4 23,6 20,8")
DEFAULT_SAMPLED_OBSTACLES = ("2,2 5,2 5,4 2,4", "7,6 10,5 9,9 8,7")
DEFAULT_SAMPLED_ROBOT = "-1,-0.4 1,-0.4 1,0.4 0.1,0.4 0.1,1.2 -1,1.2"
"""An L-shaped robot around its reference point."""


def parse_polygon(text: str, option: str) -> Array:
    """Parse ``"x,y x,y ..."`` into a (k, 2) array.

    Raises
    ------
    InputError
        Naming ``option`` if the text is not finite ``x,y`` pairs separated by spaces.
    """
    try:
        points = [tuple(float(v) for v in pair.split(",")) for pair in text.split()]
    except ValueError:
        raise InputError(f"{option}: expected 'x,y x,y ...' numbers, got {text!r}") from None
    if not points or any(len(p) != 2 for p in points):
        raise InputError(f"{option}: expected 'x,y' pairs separated by spaces, got {text!r}")
    array = np.array(points)
    if not np.all(np.isfinite(array)):
        raise InputError(f"{option}: expected finite numbers, got {text!r}")
    return array


def grid_ranges(polygons: Sequence[Array], margin: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """The x and y ranges of the polygons' bounding box grown by ``margin`` (workspace units)."""
    points = np.vstack(polygons)
    low, high = points.min(axis=0) - margin, points.max(axis=0) + margin
    return (float(low[0]), float(high[0])), (float(low[1]), float(high[1]))


def sampled_margin(robot: Array) -> float:
    """How far the sampled grid reaches beyond the obstacles: the robot's reach about its reference point, plus 0.5."""
    return float(np.abs(robot).max()) + 0.5
