"""The families picture of README comes from ``docs_pictures`` and shows every family's obstacles and disks."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image

from motionlab.geometry.errors import InputError
from motionlab.scenarios import docs_pictures
from motionlab.scenarios.ddrive.room import load_ddrive_scenario
from motionlab.scenarios.disks.families import FAMILIES, family_scenario
from motionlab.scenarios.disks.figures import FAMILY_PICTURE_SEED, draw_disk_scenario, save_families_figure
from motionlab.scenarios.viewer.palette import robot_color


def _pixels(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB")).reshape(-1, 3).astype(int)


def _count(pixels: np.ndarray, color: int) -> int:
    rgb = np.array([(color >> 16) & 255, (color >> 8) & 255, color & 255])
    return int((np.abs(pixels - rgb).sum(axis=1) <= 6).sum())


def test_docs_pictures_writes_the_families_picture_with_obstacles_and_every_disk(tmp_path: Path, capsys) -> None:
    assert docs_pictures.main([str(tmp_path), "--only", "disks"]) == 0
    path = tmp_path / "disk_families.png"
    assert capsys.readouterr().out.split() == [str(path)]
    pixels = _pixels(path)
    assert _count(pixels, 0x8C8C8C) > 2000, "grey obstacles"
    disks = max(family_scenario(name, FAMILY_PICTURE_SEED).robot.count for name, spec in FAMILIES.items() if not spec.infeasible)
    for k in range(disks):
        assert _count(pixels, robot_color(k)) > 20, f"disk {k} at its start"


def test_a_panel_without_obstacles_has_no_grey_area(tmp_path: Path) -> None:
    pixels = _pixels(save_families_figure(["crossing-open"], FAMILY_PICTURE_SEED, tmp_path / "open.png"))
    assert _count(pixels, 0x8C8C8C) < 100, "only antialiased edges, no filled obstacle"
    assert _count(pixels, robot_color(0)) > 20


def test_bad_figure_input_is_refused_by_name(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="families: expected at least one family"):
        save_families_figure([], 0, tmp_path / "none.png")
    with pytest.raises(InputError, match="family: unknown family 'nope'"):
        save_families_figure(["nope"], 0, tmp_path / "nope.png")
    with pytest.raises(InputError, match="expected a disk fleet, got DiffDrive"):
        draw_disk_scenario(Figure().subplots(), load_ddrive_scenario())
