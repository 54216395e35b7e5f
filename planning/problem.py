"""The planning problem: a workspace, a robot, named obstacles, a start and a goal."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TypeVar, Union

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Rectangle, Shape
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
        _require_type(self.name, str, "name", "a string")
        _require_type(self.workspace, Rectangle, "workspace", "a Rectangle")
        _require_type(self.robot, (DiskFleet, DiffDrive), "robot", "a DiskFleet or a DiffDrive")
        for field in ("obstacles", "obstacle_names"):
            _require_type(getattr(self, field), (tuple, list), field, "a tuple")
            object.__setattr__(self, field, tuple(getattr(self, field)))
        for k, shape in enumerate(self.obstacles):
            _require_type(shape, (Disk, Rectangle, OrientedBox, ConvexPolygon), f"obstacles[{k}]", "a Disk, Rectangle, OrientedBox or ConvexPolygon")
        for k, label in enumerate(self.obstacle_names):
            _require_type(label, str, f"obstacle_names[{k}]", "a string")
        if len(self.obstacle_names) != len(self.obstacles):
            raise InputError("obstacle_names: expected one name per obstacle")
        if len(set(self.obstacle_names)) != len(self.obstacle_names):
            raise InputError("obstacle_names: names must be unique")
        for field in ("start", "goal"):
            q = self.robot.validate_configuration(getattr(self, field), field)
            q.setflags(write=False)
            object.__setattr__(self, field, q)


def _require_type(value: object, expected: type | tuple[type, ...], field: str, what: str) -> None:
    """Refuse ``value`` unless it is an ``expected`` instance, naming ``field`` and ``what`` was expected."""
    if not isinstance(value, expected):
        raise InputError(f"{field}: expected {what}, got {type(value).__name__}")


def robot_of(scenario: Scenario, model: type[RobotT]) -> RobotT:
    """``scenario.robot``, checked to be a ``model`` (for code that handles one robot kind).

    Raises
    ------
    InputError
        Naming the scenario and both models, if its robot is another model, or naming ``scenario`` if it is
        not a ``Scenario``.
    """
    _require_type(scenario, Scenario, "scenario", "a Scenario")
    robot = scenario.robot
    if not isinstance(robot, model):
        raise InputError(f"scenario {scenario.name!r}: expected a {model.__name__} robot, got a {type(robot).__name__}")
    return robot
