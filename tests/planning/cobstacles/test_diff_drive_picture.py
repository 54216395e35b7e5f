"""The C-obstacle picture's grid adapts to the room: bounded estimated work, the finest step that fits, or none."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import Disk, Pose2, Rectangle
from motionlab.planning.cobstacles.diff_drive import (
    MIN_PICTURE_CELLS,
    PICTURE_WORK_S,
    picture_resolution,
    se2_cobstacles,
    se2_cobstacles_cost,
)
from motionlab.scenarios.ddrive.room import load_ddrive_scenario

FINEST = (0.1, 0.1, math.pi / 12)


def _work(workspace: Rectangle, obstacles: int, vertices: int, step: float) -> float:
    return se2_cobstacles_cost(workspace, obstacles, (step, step, FINEST[2]), footprint_vertices=vertices).work_s


def test_the_built_in_room_keeps_the_finest_grid() -> None:
    room = load_ddrive_scenario()
    assert picture_resolution(room.workspace, len(room.obstacles), len(room.robot.footprint), FINEST) == FINEST


@pytest.mark.parametrize(
    ("size", "obstacles", "vertices", "used"),
    [((2000.0, 1000.0), 5, 5, 0.95), ((300.0, 200.0), 5, 5, 0.95), ((40.0, 30.0), 40, 24, 0.8), ((1000.0, 0.5), 5, 5, 0.5)],
)
def test_a_large_room_gets_square_cells_that_fit(size: tuple[float, float], obstacles: int, vertices: int, used: float) -> None:
    """Within the budget, and using most of it: at least ``used`` of it (a room 0.5 wide has one row of cells, not 1.9)."""
    workspace = Rectangle(0.0, 0.0, *size)
    assert _work(workspace, obstacles, vertices, FINEST[0]) > PICTURE_WORK_S  # the fixed grid did not fit (it was refused)
    resolution = picture_resolution(workspace, obstacles, vertices, FINEST)
    assert resolution is not None
    dx, dy, dtheta = resolution
    assert dx == dy > FINEST[0] and dtheta == FINEST[2]
    assert used * PICTURE_WORK_S <= _work(workspace, obstacles, vertices, dx) <= PICTURE_WORK_S


def test_the_grid_built_is_the_one_estimated() -> None:
    """The sample counts of the actual grid, counted, match the cost the step was chosen by."""
    room = load_ddrive_scenario()
    workspace = Rectangle(0.0, 0.0, 300.0, 200.0)
    obstacles = [Disk(3.0, Pose2(150.0, 100.0))]
    resolution = picture_resolution(workspace, 1, len(room.robot.footprint), FINEST)
    assert resolution is not None
    grid = se2_cobstacles(room.robot, workspace, obstacles, ["pillar"], resolution)
    np.testing.assert_allclose(grid.resolution, resolution)
    cells = len(grid.xs) * len(grid.ys) * len(grid.thetas)
    counts = (math.floor(300.0 / resolution[0]) + 1, math.floor(200.0 / resolution[1]) + 1, 24)
    assert cells == math.prod(counts)
    assert grid.occupied[0].any()  # a pillar of 30 cells' area shows


def test_too_many_obstacles_skip_the_picture() -> None:
    workspace = Rectangle(0.0, 0.0, 40.0, 30.0)
    assert picture_resolution(workspace, 2000, 5, FINEST) is None
    per_xy_cell = _work(workspace, 2000, 5, 0.1) / (401 * 301)  # the 0.1 grid has 401 x 301 (x, y) cells
    assert MIN_PICTURE_CELLS * per_xy_cell > PICTURE_WORK_S  # even an 8 x 8 grid is over the budget
    assert picture_resolution(workspace, 200, 5, FINEST) is not None  # a tenth of them still gets a picture


@pytest.mark.parametrize(("kwargs", "field"), [({"finest": (0.0, 0.1, 0.1)}, "finest[0]"), ({"work_s": -1.0}, "work_s")])
def test_bad_steps_and_budgets_are_refused(kwargs: dict, field: str) -> None:
    with pytest.raises(InputError, match=rf"^{re.escape(field)}: "):
        picture_resolution(Rectangle(0.0, 0.0, 5.0, 3.0), 5, 5, **kwargs)
