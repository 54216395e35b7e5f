"""The topology of a C-space as plain data: which factors its configuration vector is made of.

A configuration is a flat (d,) array: the coordinates of each factor in turn.
``motionlab.planning.ompl.spaces`` turns a topology into the matching OMPL
state space (one subspace per factor), so a C-space never touches OMPL.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Union

import numpy as np


@dataclass(frozen=True)
class RealVectorBlock:
    """R^k with box bounds (workspace units): ``k = len(low)`` coordinates, straight-line interpolation.

    Attributes
    ----------
    low, high
        Bounds of each coordinate, low < high.
    name
        Label of the block, e.g. ``"disk0"``.
    """

    low: tuple[float, ...]
    high: tuple[float, ...]
    name: str = ""

    @property
    def dimension(self) -> int:
        """Number of coordinates k."""
        return len(self.low)

    @property
    def extent(self) -> float:
        """Length of the block's bounding-box diagonal (workspace units)."""
        return float(np.linalg.norm(np.subtract(self.high, self.low)))


@dataclass(frozen=True)
class SE2Block:
    """A planar pose (x, y, theta): x and y bounded (workspace units), theta in [-pi, pi) wrapping around (rad).

    Attributes
    ----------
    low, high
        Bounds of (x, y).
    name
        Label of the block.
    """

    low: tuple[float, float]
    high: tuple[float, float]
    name: str = ""

    @property
    def dimension(self) -> int:
        """Three coordinates: x, y, theta."""
        return 3


Factor = Union[RealVectorBlock, SE2Block]
Topology = tuple[Factor, ...]
"""The factors of a C-space, in the order their coordinates appear in a configuration."""
