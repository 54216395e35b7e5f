"""The planning problem: a workspace, a robot, named obstacles, a start and a goal."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TypeVar, Union

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.shapes import Rectangle, Shape
from motionlab.geometry.errors import InputError
from motionlab.robots.diff_drive import DiffDrive
from motionlab.robots.disk_fleet import DiskFleet

Robot = Union[DiskFleet, DiffDrive]
"""Robot models ``plan`` accepts."""

RobotT = TypeVar("RobotT", DiskFleet, DiffDrive)


@dataclass(frozen=True, eq=False)
class Scenario:
    """A planning problem.

    Attributes
    ----------
    name
        Human-readable identifier.
    workspace
        The rectangle the robot must stay inside (workspace units).
    robot
        The robot model.
    obstacles
        Obstacle shapes.
    obstacle_names
        One unique name per obstacle, used in error messages and labels.
    start, goal
        Configurations as flat (d,) arrays in the robot's C-space coordinates.

    Robot models provide ``validate_configuration(q, field) -> (d,) array``.
    """

    name: str
    workspace: Rectangle
    robot: Robot
    obstacles: tuple[Shape, ...]
    obstacle_names: tuple[str, ...]
    start: NDArray[np.float64]
    goal: NDArray[np.float64]

    def __post_init__(self) -> None:
        if len(self.obstacle_names) != len(self.obstacles):
            raise InputError("obstacle_names: expected one name per obstacle")
        if len(set(self.obstacle_names)) != len(self.obstacle_names):
            raise InputError("obstacle_names: names must be unique")
        for field in ("start", "goal"):
            q = self.robot.validate_configuration(getattr(self, field), field)
            q.setflags(write=False)
            object.__setattr__(self, field, q)


def robot_of(scenario: Scenario, model: type[RobotT]) -> RobotT:
    """``scenario.robot``, checked to be a ``model`` (for code that handles one robot kind).

    Raises
    ------
    InputError
        Naming the scenario and both models, if its robot is another model.
    """
    robot = scenario.robot
    if not isinstance(robot, model):
        raise InputError(f"scenario {scenario.name!r}: expected a {model.__name__} robot, got a {type(robot).__name__}")
    return robot
