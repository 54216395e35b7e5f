"""The gripper viewer scene for grid paths with nothing to draw between cells (a student's ``--connect q q``)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motionlab.planning.gripper.connect import connect_configurations
from motionlab.planning.gripper.grid import cspace_grid
from motionlab.planning.gripper.surface import free_surface
from motionlab.scenarios.gripper.env import resolve_gripper_env
from motionlab.scenarios.gripper.scene import SWEEP_FRAMES, gripper_scene


def _seam_free_steps(cells: np.ndarray, resolution: tuple[int, int, int]) -> int:
    """Oracle: consecutive cells whose angles differ by less than pi on every axis (no jump across a 2 pi seam)."""
    angles = 2.0 * math.pi * cells / np.asarray(resolution, dtype=float)
    return int(sum(np.all(np.abs(b - a) < math.pi) for a, b in zip(angles[:-1], angles[1:])))


@pytest.mark.parametrize(
    ("env_name", "resolution", "start", "goal"),
    [
        ("disconnected", (64, 64, 64), (0.0, 1.0, 0.5), (0.0, 1.0, 0.5)),  # the notebook's start to itself: one cell
        ("empty", (2, 3, 4), (0.0, 1.0, 0.5), (0.0, -1.0, 0.5)),  # q2 = 1 and q2 = -1 snap to the same coarse cell
        ("disconnected", (24, 24, 24), (0.0, 1.0, 0.5), (0.0, -1.0, 0.5)),  # an ordinary path: its segments are drawn
    ],
)
def test_scene_draws_what_the_path_has(env_name: str, resolution: tuple[int, int, int], start: tuple, goal: tuple) -> None:
    env = resolve_gripper_env(env_name)
    grid = cspace_grid(env, resolution)
    path = connect_configurations(env, grid, start, goal)
    assert path.connected
    viewer = gripper_scene(env, grid, free_surface(grid.free), path.configurations(grid.resolution)[0], path)
    assert viewer.animation_frames == SWEEP_FRAMES + len(path.cells)
    assert ("cspace/path" in viewer.nodes) == (_seam_free_steps(path.cells, grid.resolution) > 0)
