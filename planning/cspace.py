"""A robot's C-space for OMPL: its state space, its conversions, and its exact checks.

``CSpace`` is what the OMPL adapters delegate to; one implementation exists per
robot kind, found by ``cspace_for(scenario)``. Building a C-space validates the
scenario's start and goal and names what collides.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.validation import GeometryInputError
from motionlab.planning._ompl import ob
from motionlab.planning.disk_checker import DiskFleetChecker
from motionlab.planning.disk_space import DiskFleetStateSpace
from motionlab.planning.path_metrics import fleet_path_length, fleet_turning_angle
from motionlab.planning.problem import Scenario
from motionlab.planning.se2_space import SE2CSpace
from motionlab.robots.diff_drive import DiffDrive
from motionlab.robots.disk_fleet import DiskFleet

Array = NDArray[np.float64]


class CSpace(Protocol):
    """What planning needs from a robot's configuration space.

    Configurations are flat (d,) arrays (batches (M, d)); lengths and
    clearances are in workspace units. ``low``/``high`` are the sampling
    bounds of each coordinate.
    """

    space: ob.StateSpace
    low: Array
    high: Array

    @property
    def dimension(self) -> int:
        """C-space dimension d."""
        ...

    def to_array(self, state: ob.State) -> Array:
        """An OMPL state as a (d,) array."""
        ...

    def write_state(self, q: Array, state: ob.State) -> None:
        """Write the (d,) configuration ``q`` into an OMPL state."""
        ...

    def state_clearance(self, q: Array) -> Array:
        """(M,) clearance of configurations (M, d): negative in collision, 0 touching."""
        ...

    def is_valid(self, q: Array) -> bool:
        """Whether one configuration is collision-free (touching allowed)."""
        ...

    def is_motion_valid(self, q0: Array, q1: Array) -> bool:
        """Whether the robot's motion q0 -> q1 (as OMPL interpolates it) is collision-free throughout."""
        ...

    def path_clearance(self, path: Array) -> float:
        """Smallest clearance along a (k, d) path."""
        ...

    def explain_invalid(self, q: Array) -> str | None:
        """Why ``q`` is invalid, naming the robot parts and obstacles; None when valid."""
        ...

    def sample_free(self, rng: np.random.Generator, count: int) -> Array:
        """Up to ``count`` collision-free configurations drawn with ``rng``, (m, d) with m <= count."""
        ...

    def path_length(self, path: Array) -> float:
        """Length of a (k, d) path in the metric OMPL plans with."""
        ...

    def path_turning(self, path: Array) -> float:
        """Summed absolute turning along a (k, d) path (rad); 0 for a straight path."""
        ...

    def discrete_check_fraction(self, resolution: float) -> float:
        """OMPL's longest-valid-segment fraction that checks states every ``resolution``."""
        ...

    def goal_configurations(self, goal: Array) -> Array:
        """(k, d) concrete configurations that satisfy ``goal``; any of them ends a plan."""
        ...


class DiskFleetCSpace(DiskFleetStateSpace, DiskFleetChecker):
    """The C-space of a disk fleet: compound R^2 x N state space plus exact batch checks."""

    def __init__(self, scenario: Scenario) -> None:
        if not isinstance(scenario.robot, DiskFleet):
            raise TypeError("DiskFleetCSpace needs a DiskFleet robot")
        DiskFleetStateSpace.__init__(self, scenario.workspace, scenario.robot)
        DiskFleetChecker.__init__(self, scenario.workspace, scenario.robot, scenario.obstacles, scenario.obstacle_names)

    def path_length(self, path: Array) -> float:
        """Sum over disks of the distance each travels (OMPL's compound path length)."""
        return fleet_path_length(path)

    def path_turning(self, path: Array) -> float:
        """Sum over disks of the absolute turning angles along the path (rad)."""
        return fleet_turning_angle(path)

    def goal_configurations(self, goal: Array) -> Array:
        """The goal itself: a disk fleet's goal fixes every coordinate."""
        return np.asarray(goal, dtype=float).reshape(1, -1)

    def discrete_check_fraction(self, resolution: float) -> float:
        """OMPL's longest-valid-segment fraction that checks every disk at least every ``resolution``.

        OMPL counts the segments of a compound motion as the maximum over the
        subspaces of (distance / (fraction * subspace extent)), so the largest
        subspace extent sets the step.
        """
        extents = np.linalg.norm((self.high - self.low).reshape(-1, 2), axis=1)
        return min(1.0, resolution / float(extents.max()))


class ScenarioError(GeometryInputError):
    """The scenario is well-formed but unusable, e.g. its start is in collision."""


_CSPACE_BUILDERS: dict[type, type] = {DiskFleet: DiskFleetCSpace, DiffDrive: SE2CSpace}
"""Robot model type -> the CSpace class that plans for it."""


def cspace_for(scenario: Scenario) -> CSpace:
    """Build the C-space of ``scenario`` and check that its start and goal are valid.

    Raises
    ------
    ScenarioError
        If the start or goal is in collision or outside the workspace; the
        message names the disks and obstacles involved.
    """
    builder = _CSPACE_BUILDERS.get(type(scenario.robot))
    if builder is None:
        raise TypeError(f"no C-space for robot type {type(scenario.robot).__name__}")
    cspace = builder(scenario)
    for field in ("start", "goal"):
        reason = cspace.explain_invalid(getattr(scenario, field))
        if reason is not None:
            raise ScenarioError(f"scenario '{scenario.name}': {field} is invalid: {reason}")
    return cspace
