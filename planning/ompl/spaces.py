"""A C-space's topology as an OMPL state space, and conversion between OMPL states and arrays.

``OmplSpace(topology)`` builds one OMPL subspace per factor of the topology
(``motionlab.planning.cspace.topology``):

- a lone ``SE2Block`` is OMPL's ``SE2StateSpace`` with its (x, y) bounds;
- otherwise the space is a ``CompoundStateSpace`` with one subspace per factor,
  weight 1 each, so its distance is the sum of the factors' distances. A
  2-D ``RealVectorBlock`` becomes the R^2 component of an ``SE2StateSpace``.

Why the R^2 subspaces come from an ``SE2StateSpace``: a state space
constructed from Python is a Boost.Python wrapper subclass, and every
virtual call on it (``distance``, ``interpolate``, ``copyState``), made
hundreds of times per nearest-neighbour query, first looks up a Python
override. The R^2 component of an ``SE2StateSpace`` is built in C++ and has
no wrapper. Measured with ``python -m motionlab.scenarios.disks.bench_ompl_wrappers``:
the same seeded RRT search (identical edge checks) finishes 1.5-2x sooner.
"""

from __future__ import annotations

import math

import numpy as np

from motionlab.geometry.types import Array
from motionlab.planning.cspace.topology import RealVectorBlock, SE2Block, Topology
from motionlab.planning.ompl import ob


def _cpp_owned_plane() -> ob.RealVectorStateSpace:
    """A ``RealVectorStateSpace(2)`` allocated by OMPL's C++ code (no Python override lookups)."""
    return ob.SE2StateSpace().getSubspace(0)


def _bounds(low: tuple[float, ...], high: tuple[float, ...]) -> ob.RealVectorBounds:
    bounds = ob.RealVectorBounds(len(low))
    for axis, (lo, hi) in enumerate(zip(low, high)):
        bounds.setLow(axis, float(lo))
        bounds.setHigh(axis, float(hi))
    return bounds


def _wrap(theta: float) -> float:
    """``theta`` wrapped into [-pi, pi) (rad)."""
    return float(np.mod(theta + math.pi, 2.0 * math.pi) - math.pi)


def _subspace(factor: RealVectorBlock | SE2Block) -> ob.StateSpace:
    if isinstance(factor, SE2Block):
        space = ob.SE2StateSpace()
    else:
        space = _cpp_owned_plane() if factor.dimension == 2 else ob.RealVectorStateSpace(factor.dimension)
    space.setBounds(_bounds(factor.low, factor.high))
    if factor.name:
        space.setName(factor.name)
    return space


class OmplSpace:
    """The OMPL state space of a topology, with lossless state <-> (d,) array conversion.

    Attributes
    ----------
    space
        The OMPL state space.
    topology
        The factors it was built from.
    dimension
        Length d of a configuration.
    """

    def __init__(self, topology: Topology) -> None:
        if not topology:
            raise ValueError("topology: expected at least one factor")
        self.topology = tuple(topology)
        self.dimension = sum(f.dimension for f in self.topology)
        self._single_se2 = len(self.topology) == 1 and isinstance(self.topology[0], SE2Block)
        self._planes = len(self.topology) if all(isinstance(f, RealVectorBlock) and f.dimension == 2 for f in self.topology) else 0
        """Number of R^2 factors when every factor is one (the disk-fleet fast path), else 0."""
        if self._single_se2:
            self.space = _subspace(self.topology[0])
        else:
            self.space = ob.CompoundStateSpace()
            for factor in self.topology:
                self.space.addSubspace(_subspace(factor), 1.0)

    def to_array(self, state: ob.State) -> Array:
        """An OMPL state (or ``State()`` handle) as a flat (d,) array."""
        if self._planes:
            return np.array([state[k][axis] for k in range(self._planes) for axis in (0, 1)])
        if self._single_se2:
            return np.array([state.getX(), state.getY(), state.getYaw()])
        values: list[float] = []
        for k, factor in enumerate(self.topology):
            sub = state[k]
            if isinstance(factor, SE2Block):
                values += [sub.getX(), sub.getY(), sub.getYaw()]
            else:
                values += [sub[axis] for axis in range(factor.dimension)]
        return np.array(values)

    def write_state(self, q: Array, state: ob.State) -> None:
        """Write the flat (d,) configuration ``q`` into an OMPL state; SE(2) headings are wrapped into [-pi, pi)."""
        if self._single_se2:
            state.setX(float(q[0]))
            state.setY(float(q[1]))
            state.setYaw(_wrap(float(q[2])))
            return
        offset = 0
        for k, factor in enumerate(self.topology):
            sub = state[k]
            if isinstance(factor, SE2Block):
                sub.setX(float(q[offset]))
                sub.setY(float(q[offset + 1]))
                sub.setYaw(_wrap(float(q[offset + 2])))
            else:
                for axis in range(factor.dimension):
                    sub[axis] = float(q[offset + axis])
            offset += factor.dimension

    def discrete_check_fraction(self, resolution: float) -> float:
        """OMPL's longest-valid-segment fraction that checks every factor at least every ``resolution``.

        OMPL counts the segments of a compound motion as the maximum over the
        subspaces of (distance / (fraction * subspace extent)), so the largest
        subspace extent sets the step.
        """
        extents = [f.extent for f in self.topology if isinstance(f, RealVectorBlock)]
        return min(1.0, resolution / max(extents)) if extents else 1.0
