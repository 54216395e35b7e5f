"""Random feasible start and goal configurations for N disks."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.shapes import Rectangle, Shape
from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import finite_array
from motionlab.planning.cspace.disk_fleet import DiskFleetChecker
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet


def random_disk_scenario(
    radii: NDArray[np.float64] | Sequence[float],
    rng: np.random.Generator,
    workspace: Rectangle = Rectangle(0.0, 0.0, 1.0, 1.0),
    obstacles: Sequence[Shape] = (),
    obstacle_names: Sequence[str] | None = None,
    name: str = "random",
    max_draws: int = 100_000,
) -> Scenario:
    """A scenario with collision-free start and goal drawn uniformly for disks of ``radii``.

    Each configuration is drawn by rejection in batches of 1,000; disk k is
    drawn in the workspace shrunk by its radius.

    Raises
    ------
    InputError
        If no valid configuration turns up in ``max_draws`` draws (the disks
        probably do not fit), or the inputs are malformed.
    """
    if not isinstance(rng, np.random.Generator):
        raise InputError(f"rng: expected a numpy.random.Generator, got {type(rng).__name__}")
    fleet = DiskFleet(finite_array(radii, "radii", (None,)))
    names = tuple(obstacle_names) if obstacle_names is not None else tuple(f"obstacle{i}" for i in range(len(obstacles)))
    checker = DiskFleetChecker(workspace, fleet, obstacles, names)
    low, high = fleet.center_bounds(workspace)

    def draw() -> NDArray[np.float64]:
        for _ in range(max(1, max_draws // 1000)):
            batch = rng.uniform(low, high, size=(1000, fleet.dimension))
            valid = np.flatnonzero(checker.state_clearance(batch) >= 0.0)
            if len(valid):
                return batch[valid[0]]
        raise InputError(
            f"radii: found no collision-free placement of {fleet.count} disks in {max_draws} draws; the disks probably do not fit"
        )

    return Scenario(name, workspace, fleet, tuple(obstacles), names, draw(), draw())
