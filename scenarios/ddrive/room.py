"""The differential drive's scenarios: the built-in kitchen room, and loading room files.

A room file is a scenario TOML file (``motionlab.scenarios.problems.toml_format``)
whose ``[robot]`` table has ``kind = "diff_drive"``; that table's keys are
documented with every other robot kind in ``motionlab.scenarios.problems.robot_kinds``.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from motionlab.geometry.errors import InputError
from motionlab.planning.problem import Scenario
from motionlab.robots.diff_drive import DiffDrive
from motionlab.scenarios.problems.robot_kinds import cspace_for
from motionlab.scenarios.problems.toml_format import load_scenario

if TYPE_CHECKING:
    from motionlab.planning.cspace.diff_drive import SE2CSpace

ROOM_FILE = Path(__file__).parent / "data" / "room.toml"
"""The built-in kitchen: room [0, 5] x [0, 3], start (0, 0, 0), goal position (3.2, 1.3), heading free."""


def load_ddrive_scenario(path: str | Path = ROOM_FILE) -> Scenario:
    """Load a differential-drive scenario file (default: the built-in room).

    Raises
    ------
    InputError
        If the file is malformed (the message names the file and field) or its
        robot is not a differential drive.
    FileNotFoundError
        If there is no such file.
    """
    scenario = load_scenario(path)
    if not isinstance(scenario.robot, DiffDrive):
        raise InputError(f"{path}: robot.kind: expected 'diff_drive', got another robot kind")
    return scenario


def room_cspace(scenario: Scenario) -> SE2CSpace:
    """The SE(2) C-space of a differential-drive scenario (``cspace_for``: start and goal checked).

    Raises
    ------
    InputError
        If the scenario's robot is not a differential drive.
    ScenarioError
        If its start or goal is invalid.
    """
    from motionlab.planning.cspace.diff_drive import SE2CSpace  # loads fcl; on use, so reading a room file does not

    cspace = cspace_for(scenario)
    if not isinstance(cspace, SE2CSpace):
        raise InputError(f"scenario {scenario.name!r}: robot.kind: expected 'diff_drive', got another robot kind")
    return cspace
