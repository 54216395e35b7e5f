"""A C-space's topology as an OMPL state space, and conversion between OMPL states and arrays.

``OmplSpace(topology)`` builds one OMPL subspace per factor of the topology
(``motionlab.planning.cspace.topology``):

- a lone factor is that factor's space: ``SE2StateSpace`` with its (x, y)
  bounds, or ``RealVectorStateSpace``;
- otherwise the space is a ``CompoundStateSpace`` with one subspace per factor,
  weight 1 each, so its distance is the sum of the factors' distances. A
  2-D ``RealVectorBlock`` becomes the R^2 component of an ``SE2StateSpace``.

Every space built from Python is then detached from Python overrides
(``python_overrides``), so OMPL's nearest-neighbour searches call its
``distance`` and ``interpolate`` at C++ speed.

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
from motionlab.planning.cspace.topology import RealVectorBlock, SE2Block, Topology, require_factors
from motionlab.planning.ompl import ob
from motionlab.planning.ompl.python_overrides import detach_python_overrides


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
    """The OMPL state space of a topology, with lossless state <-> (d,) array conversion through the bindings.

    ``motionlab.planning.ompl.state_memory.StateMemory`` does the same
    conversion from compiled code; these methods are its reference.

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
        self.topology = require_factors(topology)
        self.dimension = sum(f.dimension for f in self.topology)
        self._single = len(self.topology) == 1
        if self._single:
            self.space = _subspace(self.topology[0])
        else:
            self.space = ob.CompoundStateSpace()
            for factor in self.topology:
                self.space.addSubspace(_subspace(factor), 1.0)
        detach_python_overrides(self.space)

    def _factor_states(self, state: ob.State) -> list[ob.State]:
        return [state] if self._single else [state[k] for k in range(len(self.topology))]

    def to_array(self, state: ob.State) -> Array:
        """An OMPL state (or ``State()`` handle) as a flat (d,) array."""
        values: list[float] = []
        for factor, sub in zip(self.topology, self._factor_states(state)):
            if isinstance(factor, SE2Block):
                values += [sub.getX(), sub.getY(), sub.getYaw()]
            else:
                values += [sub[axis] for axis in range(factor.dimension)]
        return np.array(values)

    def write_state(self, q: Array, state: ob.State) -> None:
        """Write the flat (d,) configuration ``q`` into an OMPL state; SE(2) headings are wrapped into [-pi, pi)."""
        offset = 0
        for factor, sub in zip(self.topology, self._factor_states(state)):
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
