"""Random feasible start and goal configurations for N disks."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.budget import Cost, require_affordable
from motionlab.geometry.shapes import Disk, Rectangle, Shape
from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import finite_array, integer, require_type
from motionlab.planning.cspace.disk_fleet import DiskFleetChecker
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet

DRAW_BATCH = 1000
"""Configurations drawn and checked at once."""

DISK_DRAW_S = 1e-7
"""Time per disk of one drawn configuration, seconds: its draw and its test against the walls (measured ~55 ns, cpu time)."""

PAIR_TEST_S = 3e-8
"""Time per test of one disk against another disk or one edge of an obstacle (a circle counts as one), seconds
(measured ~20 ns per pair of 100 disks, ~10 ns per disk and rectangle edge or circle, rounded up)."""


def draws_cost(max_draws: int, disks: int, obstacle_edges: int) -> Cost:
    """Estimated cost of drawing a start and a goal by rejection, up to ``max_draws`` draws each, for ``disks``
    disks among obstacles of ``obstacle_edges`` edges in all (a circle counts as one): every draw tests each
    disk against the walls, the other disks and every obstacle edge. Memory is one batch, nothing."""
    draws = 2.0 * max_draws
    tests = disks * (disks - 1) / 2.0 + disks * obstacle_edges
    return Cost("max_draws", f"{2 * max_draws:,} draws of {disks:,} disks", 0.0, draws * (disks * DISK_DRAW_S + tests * PAIR_TEST_S))


def random_disk_scenario(
    radii: NDArray[np.float64] | Sequence[float],
    rng: np.random.Generator,
    workspace: Rectangle = Rectangle(0.0, 0.0, 1.0, 1.0),
    obstacles: Sequence[Shape] = (),
    obstacle_names: Sequence[str] | None = None,
    name: str = "random",
    max_draws: int = 100_000,
    force: bool = False,
) -> Scenario:
    """A scenario with collision-free start and goal drawn uniformly for disks of ``radii``.

    Each configuration is drawn by rejection in batches of ``DRAW_BATCH``, at most ``max_draws`` of them
    (an integer >= 1); disk k is drawn in the workspace shrunk by its radius (workspace units).

    Parameters
    ----------
    force
        Draw even when ``max_draws`` draws (twice: start and goal) are estimated to exceed the work limit
        (``draws_cost``, ``motionlab.geometry.budget``).

    Raises
    ------
    InputError
        If no valid configuration turns up in ``max_draws`` draws (the disks probably do not fit), if
        ``max_draws`` is not a positive integer or its draws would exceed the work limit, or naming the
        argument (``workspace``, ``obstacles``, ``obstacle_names``, ``radii``, ``rng``) when it is malformed.
    """
    if not isinstance(rng, np.random.Generator):
        raise InputError(f"rng: expected a numpy.random.Generator, got {type(rng).__name__}")
    max_draws = integer(max_draws, "max_draws")
    require_type(obstacles, (tuple, list), "obstacles", "a tuple")  # before its length names them
    fleet = DiskFleet(finite_array(radii, "radii", (None,)))
    names = obstacle_names if obstacle_names is not None else tuple(f"obstacle{i}" for i in range(len(obstacles)))
    checker = DiskFleetChecker(workspace, fleet, obstacles, names)  # checks workspace, obstacles and names (named_obstacles)
    edges = sum(1 if isinstance(shape, Disk) else len(shape.vertices()) for shape in obstacles)
    require_affordable([draws_cost(max_draws, fleet.count, edges)], force)
    low, high = fleet.center_bounds(workspace)

    def draw() -> NDArray[np.float64]:
        for first in range(0, max_draws, DRAW_BATCH):
            batch = rng.uniform(low, high, size=(min(DRAW_BATCH, max_draws - first), fleet.dimension))
            valid = np.flatnonzero(checker.state_clearance(batch) >= 0.0)
            if len(valid):
                return batch[valid[0]]
        raise InputError(
            f"radii: found no collision-free placement of {fleet.count} disks in {max_draws:,} draws; the disks probably do not fit"
        )

    return Scenario(name, workspace, fleet, tuple(obstacles), tuple(names), draw(), draw())
