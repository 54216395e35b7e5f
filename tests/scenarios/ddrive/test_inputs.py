"""Bad arguments to the ddrive pictures, page and lattice are ``InputError``s that name the argument."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

from motionlab.geometry.errors import InputError
from motionlab.planning.cobstacles.diff_drive import se2_cobstacles
from motionlab.planning.lattice.search import LatticeOptions, lattice_search
from motionlab.scenarios.ddrive.figures import save_cobstacle_figure, save_path_figure
from motionlab.scenarios.ddrive.room import load_ddrive_scenario, room_cspace
from motionlab.scenarios.ddrive.scene import ddrive_scene

ROOM = load_ddrive_scenario()
CLOUDS = se2_cobstacles(ROOM.robot, ROOM.workspace, ROOM.obstacles, ROOM.obstacle_names, (0.5, 0.5, math.pi / 4))
PATH = np.array([[0.0, 0.0, 0.0], [0.5, 0.0, 0.0]])

CALLS: dict[str, tuple[Callable[[Path], Any], str]] = {
    "no headings": (lambda out: save_cobstacle_figure(CLOUDS, out / "c.png", headings=()), "headings: expected at least one"),
    "a NaN heading": (lambda out: save_cobstacle_figure(CLOUDS, out / "c.png", headings=(math.nan,)), "headings: expected finite"),
    "a 2-column path (figure)": (lambda out: save_path_figure(ROOM, PATH[:, :2], [], out / "p.png"), "path: expected an array of shape (Nx3)"),
    "an empty path (page)": (lambda out: ddrive_scene(ROOM, np.zeros((0, 3)), []), "path: expected at least one pose"),
    "a zero frame rate (page)": (lambda out: ddrive_scene(ROOM, PATH, [], fps=0.0), "fps: expected"),
    "a C-obstacle index": (lambda out: CLOUDS.points(len(ROOM.obstacles)), "index: expected a C-obstacle index from 0 to 4, got 5"),
    "a progress that is no callable": (lambda out: lattice_search(ROOM, LatticeOptions(resolution=0.5), progress=5), "progress: expected None or a callable"),  # type: ignore[arg-type]
    # these raised AttributeError (search.py, robot_kinds.py, cobstacles/diff_drive.py)
    "a scenario name for the lattice": (lambda out: lattice_search("room"), "scenario: expected a Scenario, got str"),  # type: ignore[arg-type]
    "a dict of lattice options": (lambda out: lattice_search(ROOM, {}), "options: expected a LatticeOptions, got dict"),  # type: ignore[arg-type]
    "a string for the room's C-space": (lambda out: room_cspace("x"), "scenario: expected a Scenario, got str"),  # type: ignore[arg-type]
    "a string robot for the C-obstacles": (lambda out: se2_cobstacles("x", ROOM.workspace, (), (), (0.5, 0.5, 1.0)), "robot: expected a DiffDrive, got str"),  # type: ignore[arg-type]
    "a tuple workspace for the C-obstacles": (lambda out: se2_cobstacles(ROOM.robot, (0, 0, 5, 3), (), (), (0.5, 0.5, 1.0)), "workspace: expected a Rectangle, got tuple"),  # type: ignore[arg-type]
}


@pytest.mark.parametrize("call", CALLS)
def test_bad_arguments_are_named(tmp_path: Path, call: str) -> None:
    function, message = CALLS[call]
    with pytest.raises(InputError, match="^" + re.escape(message)):
        function(tmp_path)


def test_a_path_given_as_lists_is_read_as_poses(tmp_path: Path) -> None:
    """It raised ``TypeError: list indices must be integers or slices``."""
    assert save_path_figure(ROOM, PATH.tolist(), [], tmp_path / "p.png").stat().st_size > 1000
    assert ddrive_scene(ROOM, PATH.tolist(), []).animation_frames == 2


def test_a_room_without_obstacles_gets_its_pictures(tmp_path: Path) -> None:
    """``--out`` in an empty room failed with matplotlib's ``ValueError: number sections must be larger than 0`` (a legend of 0 columns)."""
    empty = se2_cobstacles(ROOM.robot, ROOM.workspace, (), (), (0.5, 0.5, math.pi / 4))
    assert empty.occupied.shape == (0, 8, 7, 11)  # 11 x 7 positions of a 5 x 3 room at 0.5, 8 headings
    assert save_cobstacle_figure(empty, tmp_path / "c.png").stat().st_size > 1000
