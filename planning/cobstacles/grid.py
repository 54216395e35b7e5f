"""C-obstacles sampled on a regular grid of configurations: the result type and axis checks."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.polygons import validate_simple_polygon
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_float, integer


@dataclass(frozen=True, eq=False)
class CObstacleGrid:
    """Which grid configurations collide.

    Attributes
    ----------
    axes
        Axis names in array order, e.g. ``("theta", "x")`` or ``("theta", "y", "x")``.
    values
        Sample coordinates along each axis (workspace units or radians).
    occupied
        Boolean array of shape ``tuple(len(v) for v in values)``: True where
        the robot at that configuration touches or overlaps an obstacle.
    """

    axes: tuple[str, ...]
    values: tuple[Array, ...]
    occupied: NDArray[np.bool_]

    @property
    def fraction(self) -> float:
        """Fraction of grid configurations in collision."""
        return float(np.mean(self.occupied))

    def configurations(self) -> Array:
        """All grid configurations, (cells, len(axes)), in ``occupied.ravel()`` order."""
        mesh = np.meshgrid(*self.values, indexing="ij")
        return np.column_stack([m.ravel() for m in mesh])


def grid_axis(low: float, high: float, count: int, field: str) -> Array:
    """``count`` evenly spaced samples from ``low`` to ``high`` (inclusive), validated.

    Raises
    ------
    InputError
        Naming ``field`` if the bounds are not finite with low < high or count < 2.
    """
    lo, hi = finite_float(low, f"{field}.low"), finite_float(high, f"{field}.high")
    if not lo < hi:
        raise InputError(f"{field}: expected low < high, got {lo} and {hi}")
    integer(count, f"{field}.count", 2)
    return np.linspace(lo, hi, int(count))


def periodic_axis(count: int, field: str = "theta") -> Array:
    """``count`` angles covering [-pi, pi) evenly (the endpoint pi is the same angle as -pi)."""
    integer(count, f"{field}.count", 1)
    return np.linspace(-np.pi, np.pi, int(count), endpoint=False)


def validated_obstacles(obstacles: Sequence[Array], field: str = "obstacles") -> tuple[Array, ...]:
    """Each obstacle checked as a simple polygon (k, 2), returned counter-clockwise.

    Raises
    ------
    InputError
        Naming ``field[i]`` for a degenerate, self-intersecting or non-finite polygon, or no obstacles.
    """
    checked = tuple(validate_simple_polygon(o, f"{field}[{i}]") for i, o in enumerate(obstacles))
    if not checked:
        raise InputError(f"{field}: expected at least one polygon")
    return checked
