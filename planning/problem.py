"""The planning problem: a workspace, a robot, named obstacles, a start and a goal."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TypeVar, Union

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.shapes import Rectangle, Shape, require_shape
from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import require_type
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
        require_type(self.name, str, "name", "a string")
        require_type(self.robot, (DiskFleet, DiffDrive), "robot", "a DiskFleet or a DiffDrive")
        obstacles, names = named_obstacles(self.workspace, self.obstacles, self.obstacle_names)
        object.__setattr__(self, "obstacles", obstacles)
        object.__setattr__(self, "obstacle_names", names)
        for field in ("start", "goal"):
            q = self.robot.validate_configuration(getattr(self, field), field)
            q.setflags(write=False)
            object.__setattr__(self, field, q)


def named_obstacles(workspace: object, obstacles: Sequence[Shape], obstacle_names: Sequence[str]) -> tuple[tuple[Shape, ...], tuple[str, ...]]:
    """The obstacles and their names as tuples, checked as a ``Scenario`` (or a checker built without one) needs them.

    Raises
    ------
    InputError
        Naming the argument: ``workspace`` not a ``Rectangle``, ``obstacles`` or
        ``obstacle_names`` not a tuple or list, an obstacle not a ``Disk``,
        ``Rectangle``, ``OrientedBox`` or ``ConvexPolygon``, a name not a
        string, not one name per obstacle, or a name used twice.
    """
    require_type(workspace, Rectangle, "workspace", "a Rectangle")
    require_type(obstacles, (tuple, list), "obstacles", "a tuple")
    require_type(obstacle_names, (tuple, list), "obstacle_names", "a tuple")
    shapes, names = tuple(obstacles), tuple(obstacle_names)
    for k, shape in enumerate(shapes):
        require_shape(shape, f"obstacles[{k}]")
    for k, label in enumerate(names):
        require_type(label, str, f"obstacle_names[{k}]", "a string")
    if len(names) != len(shapes):
        raise InputError(f"obstacle_names: expected one name per obstacle ({len(shapes)}), got {len(names)}")
    if len(set(names)) != len(names):
        raise InputError("obstacle_names: names must be unique")
    return shapes, names


def robot_of(scenario: Scenario, model: type[RobotT]) -> RobotT:
    """``scenario.robot``, checked to be a ``model`` (for code that handles one robot kind).

    Raises
    ------
    InputError
        Naming the scenario and both models, if its robot is another model, or naming ``scenario`` if it is
        not a ``Scenario``.
    """
    require_type(scenario, Scenario, "scenario", "a Scenario")
    robot = scenario.robot
    if not isinstance(robot, model):
        raise InputError(f"scenario {scenario.name!r}: expected a {model.__name__} robot, got a {type(robot).__name__}")
    return robot
