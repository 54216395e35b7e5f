"""The planning problem: a workspace, a robot, named obstacles, a start and a goal."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Union

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.shapes import Rectangle, Shape
from motionlab.geometry.errors import InputError
from motionlab.robots.diff_drive import DiffDrive
from motionlab.robots.disk_fleet import DiskFleet

Robot = Union[DiskFleet, DiffDrive]
"""Robot models ``plan`` accepts."""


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
