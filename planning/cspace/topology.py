"""The topology of a C-space as plain data: which factors its configuration vector is made of.

A configuration is a flat (d,) array: the coordinates of each factor in turn.
``motionlab.planning.ompl.spaces`` turns a topology into the matching OMPL
state space (one subspace per factor), so a C-space never touches OMPL.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Union

import numpy as np

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import bounded_array, require_type, short_repr

MAX_BOUND = 1e150
"""Largest magnitude of a bound (of a C-space or a block): squared in every distance, it stays finite."""


def _checked_bounds(low: object, high: object, length: int | None) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """A block's ``low`` and ``high`` as float tuples of one length (``length`` if given, else at least 1).

    Raises
    ------
    InputError
        Naming ``low`` or ``high`` unless both are finite numbers within
        ``MAX_BOUND`` (no booleans or text), of that length, with every low below its high.
    """
    lows = bounded_array(low, "low", (length,), MAX_BOUND)
    if len(lows) == 0:
        raise InputError("low: expected at least one bound, got none")
    highs = bounded_array(high, "high", (len(lows),), MAX_BOUND)
    crossed = np.flatnonzero(lows >= highs)
    if len(crossed):
        axis = int(crossed[0])
        raise InputError(f"high: expected every high bound above its low bound, got {float(highs[axis])!r} <= {float(lows[axis])!r} on axis {axis}")
    return tuple(lows.tolist()), tuple(highs.tolist())


@dataclass(frozen=True)
class RealVectorBlock:
    """R^k with box bounds (workspace units): ``k = len(low)`` coordinates, straight-line interpolation.

    Attributes
    ----------
    low, high
        Bounds of each coordinate, low < high, finite and within ``MAX_BOUND``
        (``InputError`` otherwise, at construction).
    name
        Label of the block, e.g. ``"disk0"``.
    """

    low: tuple[float, ...]
    high: tuple[float, ...]
    name: str = ""

    def __post_init__(self) -> None:
        """Check the bounds (``_checked_bounds``) and the name; stores the bounds as float tuples."""
        low, high = _checked_bounds(self.low, self.high, None)
        object.__setattr__(self, "low", low)
        object.__setattr__(self, "high", high)
        require_type(self.name, str, "name", "a string")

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
        Bounds of (x, y): two each, low < high, finite and within ``MAX_BOUND``
        (``InputError`` otherwise, at construction).
    name
        Label of the block.
    """

    low: tuple[float, float]
    high: tuple[float, float]
    name: str = ""

    def __post_init__(self) -> None:
        """Check the (x, y) bounds (``_checked_bounds``, two each) and the name; stores the bounds as float tuples."""
        low, high = _checked_bounds(self.low, self.high, 2)
        object.__setattr__(self, "low", low)
        object.__setattr__(self, "high", high)
        require_type(self.name, str, "name", "a string")

    @property
    def dimension(self) -> int:
        """Three coordinates: x, y, theta."""
        return 3


Factor = Union[RealVectorBlock, SE2Block]
Topology = tuple[Factor, ...]
"""The factors of a C-space, in the order their coordinates appear in a configuration."""


def require_factors(topology: object) -> Topology:
    """``topology`` as a ``Topology``: a non-empty tuple (or list) of ``RealVectorBlock`` and ``SE2Block`` factors.

    Raises
    ------
    InputError
        Naming ``topology`` if it is no tuple or list or is empty, or ``topology[k]`` for a factor of another kind.
    """
    if not isinstance(topology, (tuple, list)):
        raise InputError(f"topology: expected a tuple of RealVectorBlock and SE2Block factors, got {short_repr(topology)}")
    if not topology:
        raise InputError("topology: expected at least one factor (a RealVectorBlock or SE2Block), got none")
    for k, factor in enumerate(topology):
        require_type(factor, (RealVectorBlock, SE2Block), f"topology[{k}]", "a RealVectorBlock or SE2Block")
    return tuple(topology)
