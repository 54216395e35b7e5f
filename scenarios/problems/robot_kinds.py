"""Differential-drive scenarios: the ``[robot] kind = "diff_drive"`` TOML table and the built-in room.

The table extends the scenario format of ``motionlab.scenarios.problems.toml_format``::

    [robot]
    kind = "diff_drive"
    wheel_base = 0.4                 # distance between the wheels (> 0)
    wheel_radius = 0.2               # (> 0)
    max_wheel_speed = 3.0            # optional, rad/s
    footprint = [[-0.25, -0.25], [0.3, -0.25], [0.35, 0.0], [0.3, 0.25], [-0.25, 0.25]]
    start = [0.0, 0.0, 0.0]          # x, y, theta
    goal = [3.2, 1.3]                # x, y (heading free) or x, y, theta

The footprint is a convex polygon in the robot frame (x forward, y left)
containing the origin, the axle midpoint the robot turns about. The
workspace bounds that reference point (see ``motionlab.planning.se2_space``).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from motionlab.geometry.validation import GeometryInputError
from motionlab.robots.diff_drive import DiffDrive

_KEYS = {"kind", "wheel_base", "wheel_radius", "max_wheel_speed", "footprint", "start", "goal"}


def diff_drive_robot(table: Mapping[str, Any]) -> tuple[DiffDrive, Any, Any]:
    """Parse a ``[robot]`` table of kind ``diff_drive`` into (robot, start, goal).

    Raises
    ------
    GeometryInputError
        Naming ``robot.<key>`` for a missing, unknown or malformed entry.
    """
    unknown = set(table) - _KEYS
    if unknown:
        raise GeometryInputError(f"robot: unknown keys for kind 'diff_drive': {', '.join(sorted(unknown))}")
    for key in ("wheel_base", "wheel_radius", "footprint", "start", "goal"):
        if key not in table:
            raise GeometryInputError(f"robot.{key}: missing")
    robot = DiffDrive(table["wheel_base"], table["wheel_radius"], table["footprint"], table.get("max_wheel_speed"))
    return robot, table["start"], table["goal"]
