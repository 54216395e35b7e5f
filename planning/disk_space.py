"""The compound R^2 x ... x R^2 state space of a disk fleet, and state <-> array conversion.

Subspace k is a ``RealVectorStateSpace(2)`` whose bounds are the workspace
shrunk by disk k's radius, so every sampled centre keeps its disk inside.

A state space constructed from Python is a Boost.Python wrapper subclass:
every virtual call on it (``distance``, ``interpolate``, ``copyState``),
made hundreds of times per nearest-neighbour query, first looks up a Python
override. The R^2 component of an ``SE2StateSpace`` is built in C++ and has
no wrapper, so the subspaces are taken from there. Measured with
``python -m motionlab.scenarios.disks.bench_ompl_wrappers``: the same seeded RRT search
(identical edge checks) finishes 1.5-2x sooner.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.shapes import Rectangle
from motionlab.planning._ompl import ob
from motionlab.robots.disk_fleet import DiskFleet


def _cpp_owned_plane() -> ob.RealVectorStateSpace:
    """A ``RealVectorStateSpace(2)`` allocated by OMPL's C++ code (no Python override lookups)."""
    return ob.SE2StateSpace().getSubspace(0)


class DiskFleetStateSpace:
    """OMPL compound state space for ``fleet`` in ``workspace`` with array conversions."""

    def __init__(self, workspace: Rectangle, fleet: DiskFleet) -> None:
        self.fleet = fleet
        self.space = ob.CompoundStateSpace()
        self.low, self.high = fleet.center_bounds(workspace)
        for k in range(fleet.count):
            subspace = _cpp_owned_plane()
            bounds = ob.RealVectorBounds(2)
            for axis in range(2):
                bounds.setLow(axis, float(self.low[2 * k + axis]))
                bounds.setHigh(axis, float(self.high[2 * k + axis]))
            subspace.setBounds(bounds)
            subspace.setName(f"disk{k}")
            self.space.addSubspace(subspace, 1.0)

    @property
    def dimension(self) -> int:
        """C-space dimension 2N."""
        return self.fleet.dimension

    def to_array(self, state: ob.State) -> NDArray[np.float64]:
        """A compound state (or ``State()`` handle) as a flat (2N,) array."""
        return np.array([state[k][axis] for k in range(self.fleet.count) for axis in (0, 1)])

    def write_state(self, q: NDArray[np.float64], state: ob.State) -> None:
        """Write the flat (2N,) configuration ``q`` into an OMPL compound state."""
        for k in range(self.fleet.count):
            sub = state[k]
            sub[0] = float(q[2 * k])
            sub[1] = float(q[2 * k + 1])
