"""Gripper figures: the resampled grid behind the surface view, and cspace.png's content."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from PIL import Image

from motionlab.planning.gripper.grid import cspace_grid
from motionlab.scenarios.gripper.env import resolve_gripper_env
from motionlab.scenarios.gripper.figures import resampled_free, save_cspace_figure


def test_resampled_grid_takes_the_nearest_grid_point_of_each_angle() -> None:
    grid = cspace_grid(resolve_gripper_env("disconnected"), (50, 20, 7))
    coarse = resampled_free(grid, points=16)
    assert coarse.shape == (16, 16, 7)
    for j, i in np.ndindex(16, 16):
        angles = 2 * math.pi * np.array([j, i]) / 16
        nearest = np.round(angles / (2 * math.pi) * np.array([50, 20])).astype(int) % [50, 20]
        np.testing.assert_array_equal(coarse[j, i], grid.free[nearest[0], nearest[1]])
    np.testing.assert_array_equal(resampled_free(grid, points=64), grid.free)  # fine enough already


def _pixels(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB")).reshape(-1, 3).astype(int)


def test_cspace_png_shows_slices_and_the_surface(tmp_path: Path) -> None:
    grid = cspace_grid(resolve_gripper_env("disconnected"), 40)
    pixels = _pixels(save_cspace_figure(tmp_path / "cspace.png", resolve_gripper_env("disconnected"), grid))
    red = np.all(np.abs(pixels - [214, 39, 40]) <= 8, axis=1).sum()  # tab:red, self-collision band
    grey = np.all(np.abs(pixels - [115, 115, 115]) <= 8, axis=1).sum()  # 0.45 grey, obstacles
    cyan = ((np.abs(pixels[:, 1] - pixels[:, 2]) < 40) & (pixels[:, 1] > pixels[:, 0] + 60)).sum()  # tab:cyan, shaded
    assert red > 2000 and grey > 2000 and cyan > 2000
    assert len(np.unique(pixels, axis=0)) > 100
