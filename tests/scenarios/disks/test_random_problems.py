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


@pytest.mark.parametrize(
    ("max_draws", "message"),
    [
        (-1, r"^max_draws: expected a positive integer, got -1$"),  # drew nothing and reported 'no placement in -1 draws'
        (0, r"^max_draws: expected a positive integer, got 0$"),
        (1.5, r"^max_draws: expected a positive integer, got the number 1.5$"),
        (True, r"^max_draws: expected a positive integer, got the boolean true$"),
    ],
)
def test_a_draw_count_that_is_not_a_positive_integer_is_refused(max_draws: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        random_disk_scenario([0.1], np.random.default_rng(0), max_draws=max_draws)  # type: ignore[arg-type]


def test_draws_beyond_the_work_limit_are_refused_up_front() -> None:
    # Four disks of radius 0.3 never fit in the unit square: a trillion draws ran for hours.
    with pytest.raises(InputError, match=r"^max_draws: 2,000,000,000,000 draws of 4 disks is ~.* of computation, over the limit"):
        random_disk_scenario([0.3] * 4, np.random.default_rng(0), max_draws=10**12)


def test_max_draws_is_the_number_of_draws() -> None:
    # Fewer than a whole batch of 1,000 were rounded down: 2,500 drew two batches, 1 drew a whole one.
    rng = np.random.default_rng(0)
    with pytest.raises(InputError, match=r"in 2,500 draws"):
        random_disk_scenario([0.3] * 4, rng, max_draws=2500)
    reference = np.random.default_rng(0)
    for rows in (1000, 1000, 500):
        reference.uniform(size=(rows, 8))
    assert rng.random() == reference.random()


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"obstacles": "ab"}, r"^obstacles: expected a tuple, got str$"),  # AttributeError in geometry/shapes.py
        ({"obstacles": 5}, r"^obstacles: expected a tuple, got int$"),  # TypeError: len() of an int
        ({"obstacles": ["ab"]}, r"^obstacles\[0\]: expected a Disk, Rectangle, OrientedBox or ConvexPolygon, got str$"),
        ({"workspace": (0, 0, 1, 1)}, r"^workspace: expected a Rectangle, got tuple$"),  # AttributeError: no .xmin
        ({"obstacles": (Disk(0.1, Pose2(0.5, 0.5)),), "obstacle_names": "a"}, r"^obstacle_names: expected a tuple, got str$"),  # read as the name 'a'
    ],
)
def test_workspace_and_obstacles_of_the_wrong_kind_are_named(kwargs: dict, message: str) -> None:
    with pytest.raises(InputError, match=message):
        random_disk_scenario([0.1], np.random.default_rng(0), **kwargs)
