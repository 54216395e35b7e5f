"""Random feasible starts and goals for N disks."""

from __future__ import annotations

import numpy as np
import pytest

from motionlab.geometry.shapes import Disk, Pose2
from motionlab.geometry.errors import InputError
from motionlab.planning.cspace.disk_fleet_fcl import FclDiskFleetCSpace
from motionlab.scenarios.disks.random_problems import random_disk_scenario


@pytest.mark.parametrize("n", [2, 5, 9])
def test_random_starts_and_goals_are_valid_by_fcl(n: int) -> None:
    rng = np.random.default_rng(n)
    obstacles = (Disk(0.2, Pose2(0.5, 0.5)),)
    for _ in range(5):
        scenario = random_disk_scenario(np.full(n, 0.05), rng, obstacles=obstacles)
        oracle = FclDiskFleetCSpace(scenario)
        assert oracle.is_valid(scenario.start) and oracle.is_valid(scenario.goal)
        assert not np.array_equal(scenario.start, scenario.goal)


def test_the_generator_is_reproducible_from_its_rng() -> None:
    a = random_disk_scenario([0.1, 0.1], np.random.default_rng(3))
    b = random_disk_scenario([0.1, 0.1], np.random.default_rng(3))
    np.testing.assert_array_equal(a.start, b.start)


def test_disks_that_cannot_fit_are_reported() -> None:
    with pytest.raises(InputError, match="found no collision-free placement of 30 disks"):
        random_disk_scenario(np.full(30, 0.15), np.random.default_rng(0), max_draws=20_000)
