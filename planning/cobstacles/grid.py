"""C-obstacles sampled on a regular grid of configurations: the result type and axis checks."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.polygons import bounded_polygon
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import described, finite_array, integer, is_sequence, progress_callback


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


def grid_range(value: Any, field: str) -> tuple[float, float]:
    """``value`` as an inclusive range ``(low, high)`` of a grid axis: two finite numbers with low < high (workspace units).

    Raises
    ------
    InputError
        Naming ``field`` if ``value`` is not two finite numbers, or low >= high.
    """
    low, high = (float(v) for v in finite_array(value, field, (2,)))
    if not low < high:
        raise InputError(f"{field}: expected low < high, got {low} and {high}")
    return low, high


def xyt_counts(counts: Any, field: str = "counts") -> tuple[int, int, int]:
    """``counts`` as the samples ``(n_x, n_y, n_theta)`` of an (x, y, theta) grid: n_x, n_y >= 2 and n_theta >= 1.

    Checked before anything is allocated, so that the grid's cost can be refused first.

    Raises
    ------
    InputError
        Naming ``field`` (or ``field[i]``) for anything but three such integers.
    """
    if not is_sequence(counts, 1) or len(counts) != 3:
        raise InputError(f"{field}: expected (n_x, n_y, n_theta), got {described(counts)}")
    nx, ny, nt = (integer(c, f"{field}[{i}]", minimum) for i, (c, minimum) in enumerate(zip(counts, (2, 2, 1))))
    return nx, ny, nt


@dataclass(frozen=True)
class XytGrid:
    """The samples of an (x, y, theta) grid, checked (``xyt_grid``) but not yet allocated.

    Attributes
    ----------
    counts
        ``(n_x, n_y, n_theta)``.
    x_range, y_range
        Inclusive ``(low, high)`` of x and y (workspace units).
    """

    counts: tuple[int, int, int]
    x_range: tuple[float, float]
    y_range: tuple[float, float]

    def axes(self) -> tuple[Array, Array, Array]:
        """``(xs, ys, thetas)``: n_x and n_y samples spanning their ranges, and n_theta periodic angles (rad)."""
        nx, ny, nt = self.counts
        return np.linspace(*self.x_range, nx), np.linspace(*self.y_range, ny), periodic_axis(nt)


def xyt_grid(counts: Any, x_range: Any, y_range: Any, progress: Any) -> XytGrid:
    """The (x, y, theta) grid that ``counts``, ``x_range`` and ``y_range`` ask for, once ``progress`` is None or callable.

    Every check is made before anything is allocated, so the grid's cost can be refused next.

    Raises
    ------
    InputError
        Naming the field (``xyt_counts``, ``grid_range``, ``progress_callback``).
    """
    counts = xyt_counts(counts)
    x_range, y_range = grid_range(x_range, "x_range"), grid_range(y_range, "y_range")
    progress_callback(progress)
    return XytGrid(counts, x_range, y_range)


def periodic_axis(count: int, field: str = "theta") -> Array:
    """``count`` angles covering [-pi, pi) evenly (the endpoint pi is the same angle as -pi)."""
    integer(count, f"{field}.count", 1)
    return np.linspace(-np.pi, np.pi, int(count), endpoint=False)


def validated_obstacles(obstacles: Sequence[Array], field: str = "obstacles") -> tuple[Array, ...]:
    """Each obstacle checked as a simple polygon (k, 2) within +-``MAX_COORDINATE``, returned counter-clockwise.

    Raises
    ------
    InputError
        Naming ``field`` if ``obstacles`` is no sequence or empty, or ``field[i]`` for a degenerate,
        self-intersecting, non-finite or out-of-range polygon.
    """
    if not is_sequence(obstacles, 3):
        raise InputError(f"{field}: expected a sequence of polygons, got {described(obstacles)}")
    checked = tuple(bounded_polygon(o, f"{field}[{i}]") for i, o in enumerate(obstacles))
    if not checked:
        raise InputError(f"{field}: expected at least one polygon")
    return checked
