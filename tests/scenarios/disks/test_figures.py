"""The families picture of README comes from ``docs_pictures``: every obstacle grey, every start filled in its disk's colour.

Oracle: the scenarios' own coordinates, mapped to pixels through each
panel's data transform, read back from the saved PNG.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from PIL import Image

from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import Disk, Rectangle
from motionlab.scenarios import docs_pictures
from motionlab.scenarios.ddrive.room import load_ddrive_scenario
from motionlab.scenarios.disks.families import FAMILIES
from motionlab.scenarios.disks.figures import FAMILY_PICTURE_SEED, draw_disk_scenario, families_figure
from motionlab.scenarios.figure_shapes import OBSTACLE_GREY
from motionlab.scenarios.viewer.palette import rgb01, robot_color

GREY = 255.0 * np.array(to_rgb(OBSTACLE_GREY))


def _near(pixel: np.ndarray, rgb: np.ndarray) -> bool:
    return bool(np.abs(pixel.astype(int) - rgb).sum() <= 6)


def test_every_obstacle_is_grey_and_every_start_is_filled_in_its_colour(tmp_path: Path) -> None:
    families = [name for name, spec in FAMILIES.items() if not spec.infeasible]
    fig, scenarios = families_figure(families, FAMILY_PICTURE_SEED)
    path = tmp_path / "families.png"
    fig.savefig(path)
    image = np.asarray(Image.open(path).convert("RGB"))
    assert len(fig.axes) == len(scenarios) == len(families)
    for ax, scenario in zip(fig.axes, scenarios):
        def pixel(point: np.ndarray) -> np.ndarray:
            x, y = ax.transData.transform(point)
            return image[int(round(image.shape[0] - y)), int(round(x))]

        for shape in scenario.obstacles:
            centre = shape.center if isinstance(shape, Disk) else np.array([shape.pose.x, shape.pose.y])
            assert isinstance(shape, (Disk, Rectangle)) and _near(pixel(centre), GREY), (scenario.name, shape)
        for k, start in enumerate(scenario.start.reshape(-1, 2)):
            assert _near(pixel(start), 255.0 * rgb01(robot_color(k))), (scenario.name, k)


def test_docs_pictures_writes_the_families_picture(tmp_path: Path, capsys) -> None:
    assert docs_pictures.main([str(tmp_path), "--only", "disks"]) == 0
    path = tmp_path / "disk_families.png"
    assert capsys.readouterr().out.split() == [str(path)]
    pixels = np.asarray(Image.open(path).convert("RGB")).reshape(-1, 3)
    assert sum(_near(p, GREY) for p in pixels[::7]) > 100


@pytest.mark.parametrize(
    ("families", "message"),
    [([], "families: expected a non-empty list"), ("crossing-open", "families: expected a non-empty list"),
     (["nope"], "family: unknown family 'nope'")],
)
def test_bad_family_lists_are_refused_by_name(families, message: str) -> None:
    with pytest.raises(InputError, match=message):
        families_figure(families, 0)


def test_a_scenario_of_another_robot_is_refused_naming_the_robot() -> None:
    with pytest.raises(InputError, match="robot: scenario .* needs a DiskFleet, got DiffDrive"):
        draw_disk_scenario(Figure().subplots(), load_ddrive_scenario())
