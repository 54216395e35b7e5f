"""A planar PR arm: a prismatic joint along x, then a revolute joint carrying a bar.

Configuration ``q = (x, theta)``: the carriage slides to ``(x, base_y)`` with
``x`` in ``[x_min, x_max]`` (workspace units), and the bar of ``bar_length``
points at angle ``theta`` (radians, counter-clockwise from +x, any value; it
is periodic). The bar is a segment from the joint to its tip.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from motionlab.geometry.errors import InputError

from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_array, finite_float, meaningful_length


@dataclass(frozen=True)
class PRArm:
    """Prismatic-revolute arm with joint limits; the default is x in [0, 25] and a bar of length 10."""

    x_min: float = 0.0
    x_max: float = 25.0
    bar_length: float = 10.0
    base_y: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "x_min", finite_float(self.x_min, "pr_arm.x_min"))
        object.__setattr__(self, "x_max", finite_float(self.x_max, "pr_arm.x_max"))
        object.__setattr__(self, "base_y", finite_float(self.base_y, "pr_arm.base_y"))
        if not self.x_min < self.x_max:
            raise InputError(
                f"pr_arm.x_max: expected x_max > x_min = {self.x_min}, got {self.x_max}"
            )
        rail = self.x_max - self.x_min
        object.__setattr__(self, "bar_length", meaningful_length(self.bar_length, "pr_arm.bar_length", rail, "the rail's length"))

    @property
    def low(self) -> Array:
        """Lower joint limits (x_min, -pi)."""
        return np.array([self.x_min, -math.pi])

    @property
    def high(self) -> Array:
        """Upper joint limits (x_max, pi)."""
        return np.array([self.x_max, math.pi])

    def configurations(self, q: Array, field: str = "q") -> Array:
        """Validate (k, 2) or (2,) configurations ``(x, theta)``: finite and x within its limits.

        Returns
        -------
        ndarray
            (k, 2) configurations.
        """
        array = np.atleast_2d(finite_array(q, field, (2,) if np.ndim(q) == 1 else (None, 2)))
        outside = np.flatnonzero((array[:, 0] < self.x_min) | (array[:, 0] > self.x_max))
        if len(outside):
            k = int(outside[0])
            raise InputError(
                f"{field}[{k}]: expected x in [{self.x_min}, {self.x_max}], got {array[k, 0]}"
            )
        return array

    def bar_segments(self, q: Array) -> tuple[Array, Array]:
        """Forward kinematics: the bar's (joint, tip) endpoints, each (k, 2), for (k, 2) configurations."""
        q = self.configurations(q)
        joint = np.column_stack([q[:, 0], np.full(len(q), self.base_y)])
        tip = joint + self.bar_length * np.column_stack([np.cos(q[:, 1]), np.sin(q[:, 1])])
        return joint, tip
