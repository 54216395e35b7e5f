"""The gripper viewer scene: what it holds and what it animates."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motionlab.geometry.errors import InputError
from motionlab.planning.gripper.grid import cspace_grid
from motionlab.planning.gripper.surface import free_surface
from motionlab.planning.gripper.components import grid_path
from motionlab.robots.gripper import BOX_NAMES
from motionlab.scenarios.gripper.env import DATA_DIR, load_gripper_env
from motionlab.scenarios.gripper.scene import SWEEP_FRAMES, gripper_scene, sweep_configurations


def test_sweep_turns_one_joint_once() -> None:
    q = np.array([0.5, 1.0, 6.0])
    sweep = sweep_configurations(q, 1, frames=8)
    np.testing.assert_allclose(sweep[:, [0, 2]], np.tile(q[[0, 2]], (8, 1)))
    steps = np.mod(np.diff(sweep[:, 1]), 2 * math.pi)
    np.testing.assert_allclose(steps, 2 * math.pi / 8)
    with pytest.raises(InputError, match="sweep joint"):
        sweep_configurations(q, 3)


def test_scene_animates_sweep_then_path() -> None:
    env = load_gripper_env(DATA_DIR / "gripper_disconnected.env")
    grid = cspace_grid(env, 24)
    path = grid_path(grid.free, [0.0, 1.0, 0.5], [0.0, -1.0, 0.5])
    assert path.connected
    viewer = gripper_scene(env, grid, free_surface(grid.free), [0.0, 1.0, 0.5], path)
    assert viewer.animation_frames == SWEEP_FRAMES + len(path.cells)
    expected = {f"workspace/robot/{n}" for n in BOX_NAMES} | {f"workspace/moving/{n}" for n in BOX_NAMES}
    expected |= {f"workspace/obstacles/{k}" for k in range(len(env.obstacles))}
    expected |= {"cspace/free", "cspace/path", "cspace/marker"}
    assert expected <= viewer.nodes


def test_the_page_shows_the_connect_start_even_when_not_connected() -> None:
    from motionlab.planning.gripper.connect import connect_configurations
    from motionlab.scenarios.gripper.scene import default_configuration

    env = load_gripper_env(DATA_DIR / "gripper_disconnected.env")
    grid = cspace_grid(env, 24)
    apart = connect_configurations(env, grid, (0.0, 1.0, 0.5), (math.pi, 1.0, 0.5))
    assert not apart.connected
    np.testing.assert_allclose(default_configuration(grid, apart), 2 * math.pi * np.array(apart.start_cell) / 24)
    together = connect_configurations(env, grid, (0.0, 1.0, 0.5), (0.0, -1.0, 0.5))
    np.testing.assert_allclose(default_configuration(grid, together), together.configurations(grid.resolution)[0])
