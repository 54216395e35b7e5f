"""Per-obstacle SE(2) C-obstacle grids against python-fcl."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motionlab.geometry.footprint_fcl import FclFootprint
from motionlab.geometry.footprint_kernels import FootprintKernel
from motionlab.geometry.errors import InputError
from motionlab.planning.cobstacles.diff_drive import se2_cobstacles
from motionlab.scenarios.ddrive.room import load_ddrive_scenario


@pytest.fixture(scope="module")
def room():
    return load_ddrive_scenario()


@pytest.fixture(scope="module")
def grids(room):
    return se2_cobstacles(room.robot, room.workspace, room.obstacles, room.obstacle_names, (0.1, 0.125, math.pi / 8))


def test_axes_follow_the_resolution_per_axis(grids, room):
    assert grids.xs[0] == 0.0 and grids.xs[-1] == pytest.approx(5.0) and len(grids.xs) == 51
    assert len(grids.ys) == 25 and grids.ys[-1] == pytest.approx(3.0)
    assert len(grids.thetas) == 16
    assert grids.occupied.shape == (len(room.obstacles), 16, 25, 51)


def test_every_obstacle_grid_agrees_with_fcl(grids, room):
    """Equal to fcl except at exact tangencies, which count as hits (closed sets) and fcl may miss."""
    oracle = FclFootprint(room.robot.footprint, room.obstacles, room.obstacle_names)
    configurations = grids.grid(room.obstacle_names[0]).configurations()  # (theta, y, x) rows
    poses = configurations[:, [2, 1, 0]]
    sample = np.random.default_rng(6).choice(len(poses), size=3000, replace=False)
    got = grids.occupied.reshape(len(room.obstacles), -1).T[sample]
    differ = got != oracle.collision_matrix(poses[sample])
    assert differ.sum() <= 0.002 * differ.size
    rows, columns = np.nonzero(differ)
    shrunk = FootprintKernel(room.robot.footprint * (1 - 1e-9), room.obstacles).pose_hits(poses[sample][rows])
    grown = FootprintKernel(room.robot.footprint * (1 + 1e-9), room.obstacles).pose_hits(poses[sample][rows])
    touching = ~shrunk[np.arange(len(rows)), columns] & grown[np.arange(len(rows)), columns]
    assert touching.all()
    assert all(0 < grids.occupied[m].sum() < grids.occupied[m].size for m in range(len(room.obstacles)))


def test_points_are_the_occupied_poses(grids, room):
    oracle = FclFootprint(room.robot.footprint, room.obstacles, room.obstacle_names)
    table = room.obstacle_names.index("table")
    points = grids.points(table)
    assert len(points) == grids.occupied[table].sum()
    assert all(oracle.collision_matrix(points[::97])[:, table])


@pytest.mark.parametrize("resolution", [(0.0, 0.1, 0.1), (0.1, -0.1, 0.1), (0.1, 0.1, float("nan")), (0.1, 0.1)])
def test_bad_resolution_is_rejected(room, resolution):
    with pytest.raises(InputError, match="resolution"):
        se2_cobstacles(room.robot, room.workspace, room.obstacles, room.obstacle_names, resolution)
