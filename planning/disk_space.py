"""The compound R^2 x ... x R^2 state space of a disk fleet, and state <-> array conversion.

Subspace k is a ``RealVectorStateSpace(2)`` whose bounds are the workspace
shrunk by disk k's radius, so every sampled centre keeps its disk inside.

A state space constructed from Python is a Boost.Python wrapper subclass:
every virtual call on it (``distance``, ``interpolate``, ``copyState``),
made hundreds of times per nearest-neighbour query, first looks up a Python
override. The R^2 component of an ``SE2StateSpace`` is built in C++ and has
no wrapper, so the subspaces are taken from there. Measured with
``python -m scenarios.bench_ompl_wrappers``: the same seeded RRT search
(identical edge checks) finishes 1.5-2x sooner.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from geometry.shapes import Rectangle
from geometry.validation import GeometryInputError
from planning._ompl import ob
from robots.disk_fleet import DiskFleet


def _cpp_owned_plane() -> ob.RealVectorStateSpace:
    """A ``RealVectorStateSpace(2)`` allocated by OMPL's C++ code (no Python override lookups)."""
    return ob.SE2StateSpace().getSubspace(0)


class DiskFleetStateSpace:
    """OMPL compound state space for ``fleet`` in ``workspace`` with array conversions."""

    def __init__(self, workspace: Rectangle, fleet: DiskFleet) -> None:
        self.fleet = fleet
        self.space = ob.CompoundStateSpace()
        low, high = [], []
        for k, radius in enumerate(fleet.radii):
            lo = (workspace.xmin + radius, workspace.ymin + radius)
            hi = (workspace.xmax - radius, workspace.ymax - radius)
            if lo[0] > hi[0] or lo[1] > hi[1]:
                raise GeometryInputError(f"robot.radii[{k}]: a disk of radius {radius:g} does not fit in the workspace")
            subspace = _cpp_owned_plane()
            bounds = ob.RealVectorBounds(2)
            for axis in range(2):
                bounds.setLow(axis, lo[axis])
                bounds.setHigh(axis, hi[axis])
            subspace.setBounds(bounds)
            subspace.setName(f"disk{k}")
            self.space.addSubspace(subspace, 1.0)
            low.extend(lo)
            high.extend(hi)
        self.low = np.array(low)
        self.high = np.array(high)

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
