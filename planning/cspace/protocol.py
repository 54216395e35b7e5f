"""What planning needs from a C-space: the ``CSpace`` protocol, in plain Python and numpy.

One implementation exists per robot kind (``disk_fleet.DiskFleetCSpace``,
``diff_drive.SE2CSpace``); ``motionlab.planning.ompl`` wraps any of them in
OMPL through its ``topology``. ``require_valid_endpoints`` checks a start and
goal and names what collides.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from motionlab.geometry.errors import ScenarioError
from motionlab.geometry.types import Array
from motionlab.planning.cspace.topology import Topology


@dataclass(frozen=True)
class CompiledClearance:
    """A C-space's clearance kernels in compiled (numba) form, for callers that can skip Python.

    ``motionlab.planning.ompl`` calls them straight from OMPL's callbacks, so a
    C-space that offers them (as an optional attribute ``compiled_clearance``)
    is checked without any Python between OMPL and the kernel.

    Attributes
    ----------
    state
        ``state(q, *data, stop_below) -> (M,)`` clearance of configurations ``q`` (M, d).
    motion
        ``motion(q0, q1, *data, stop_below) -> (M,)`` minimum clearance along the edges q0 -> q1.
    data
        The arrays passed after the configurations.
    is_valid, is_motion_valid
        The Python methods the kernels stand for (unbound, e.g.
        ``DiskFleetChecker.is_valid``). A configuration is valid when its
        clearance is >= 0, exactly as ``is_valid`` decides; an edge likewise.
        A subclass that overrides either method is checked through its own
        Python method instead.

    Both kernels may stop scanning once the clearance is below ``stop_below``.
    """

    state: Callable[..., Array]
    motion: Callable[..., Array]
    data: tuple[Array, ...]
    is_valid: Callable[..., bool]
    is_motion_valid: Callable[..., bool]


class CSpace(Protocol):
    """A configuration space: bounds, exact checks, sampling and path metrics.

    Configurations are flat (d,) arrays (batches (M, d)); lengths and
    clearances are in workspace units. ``low``/``high`` are the sampling
    bounds of each coordinate, and ``topology`` says which factors the
    coordinates belong to (OMPL builds its state space from it).
    """

    low: Array
    high: Array
    topology: Topology
    discrete_motion_refusal: str | None
    """Why OMPL's discrete motion check (states along the space's own interpolation) would not check
    this C-space's edges; None when it would."""

    @property
    def dimension(self) -> int:
        """C-space dimension d."""
        ...

    def state_clearance(self, q: Array) -> Array:
        """(M,) clearance of configurations (M, d): negative in collision, 0 touching."""
        ...

    def is_valid(self, q: Array) -> bool:
        """Whether one configuration is collision-free (touching allowed)."""
        ...

    def is_motion_valid(self, q0: Array, q1: Array) -> bool:
        """Whether the robot's motion q0 -> q1 (its edge) is collision-free throughout."""
        ...

    def path_clearance(self, path: Array) -> float:
        """Smallest clearance along a (k, d) path."""
        ...

    def explain_invalid(self, q: Array) -> str | None:
        """Why ``q`` is invalid, naming the robot parts and obstacles; None when valid."""
        ...

    def sample_free(self, rng: np.random.Generator, count: int) -> Array:
        """Exactly ``count`` collision-free configurations drawn with ``rng``, (count, d); ``SamplingError`` (with ``found``) if fewer turn up."""
        ...

    def path_length(self, path: Array) -> float:
        """Length of a (k, d) path in the metric the planner plans with."""
        ...

    def path_turning(self, path: Array) -> float:
        """Summed absolute turning along a (k, d) path (rad); 0 for a straight path."""
        ...

    def goal_configurations(self, goal: Array) -> Array:
        """(k, d) concrete configurations that satisfy ``goal``; any of them ends a plan."""
        ...


def require_valid_endpoints(cspace: CSpace, name: str, start: Array, goal: Array) -> None:
    """Raise unless ``start`` and ``goal`` are valid configurations of ``cspace``.

    Raises
    ------
    ScenarioError
        ``"scenario '<name>': start is invalid: <why>"`` (or goal), naming the
        disks and obstacles involved.
    """
    for field, q in (("start", start), ("goal", goal)):
        reason = cspace.explain_invalid(q)
        if reason is not None:
            raise ScenarioError(f"scenario '{name}': {field} is invalid: {reason}")
