"""Built-in scenarios: four disks of different radii swap corners of the unit square.

Disk k starts in corner k (bottom-left, bottom-right, top-right, top-left) and
must reach the diagonally opposite corner, so every disk crosses the middle of
the square and the disks must get past each other.

==================  =========  ===================================================
name                feasible   obstacles
==================  =========  ===================================================
``empty``           yes        none
``narrow_passage``  yes        two blocks leaving a corridor 0.30 wide and 0.16 long in
                               the middle; no two disks fit side by side in it
``big_circle``      yes        one disk of radius 0.25 in the centre
``barrier``         no         a thin wall across y = 0.5 with gaps of 0.10, narrower
                               than the smallest disk (diameter 0.12)
``too_big_circle``  no         a central disk of radius 0.42: the corridors it leaves
                               along the walls are 0.08 wide
==================  =========  ===================================================
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import described
from motionlab.geometry.shapes import Disk, Pose2, Rectangle, Shape
from motionlab.scenarios.problems.robot_kinds import cspace_for
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet

UNIT_SQUARE = Rectangle(0.0, 0.0, 1.0, 1.0)
RADII = np.array([0.10, 0.085, 0.07, 0.06])
CORNER_MARGIN = 0.02
"""Gap between a disk and the two walls of its corner (workspace units)."""


def _corner_configuration(corner_of_disk: list[int]) -> np.ndarray:
    corners = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    inward = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
    offsets = (RADII + CORNER_MARGIN)[:, None]
    picked = np.array(corner_of_disk)
    return (corners[picked] + inward[picked] * offsets).reshape(-1)


def _swap_corners(name: str, obstacles: dict[str, Shape]) -> Scenario:
    scenario = Scenario(
        name=name,
        workspace=UNIT_SQUARE,
        robot=DiskFleet(RADII),
        obstacles=tuple(obstacles.values()),
        obstacle_names=tuple(obstacles),
        start=_corner_configuration([0, 1, 2, 3]),
        goal=_corner_configuration([2, 3, 0, 1]),
    )
    cspace_for(scenario)
    return scenario


def _barrier_walls() -> dict[str, Shape]:
    gap, thickness = 0.10, 0.02
    edges = np.linspace(0.0, 1.0, 5)  # wall pieces centred on 0, .25, .5, .75, 1 with gaps between
    walls: dict[str, Shape] = {}
    for k, centre in enumerate(edges):
        lo, hi = max(0.0, centre - (0.25 - gap) / 2), min(1.0, centre + (0.25 - gap) / 2)
        walls[f"wall{k}"] = Rectangle(lo, 0.5 - thickness / 2, hi, 0.5 + thickness / 2)
    return walls


BUILDERS: dict[str, Callable[[], Scenario]] = {
    "empty": lambda: _swap_corners("empty", {}),
    "narrow_passage": lambda: _swap_corners(
        "narrow_passage",
        {"left_block": Rectangle(0.0, 0.42, 0.35, 0.58), "right_block": Rectangle(0.65, 0.42, 1.0, 0.58)},
    ),
    "big_circle": lambda: _swap_corners("big_circle", {"big_circle": Disk(0.25, Pose2(0.5, 0.5))}),
    "barrier": lambda: _swap_corners("barrier", _barrier_walls()),
    "too_big_circle": lambda: _swap_corners("too_big_circle", {"too_big_circle": Disk(0.42, Pose2(0.5, 0.5))}),
}
"""Built-in scenario name -> constructor."""

INFEASIBLE = frozenset({"barrier", "too_big_circle"})
"""Built-in scenarios that have no solution by construction."""


def builtin_scenario(name: str) -> Scenario:
    """The built-in scenario called ``name``; raises listing the valid names otherwise (naming ``name`` for a non-string)."""
    if not isinstance(name, str):
        raise InputError(f"name: expected the name of a built-in scenario ({', '.join(BUILDERS)}), got {described(name)}")
    try:
        return BUILDERS[name]()
    except KeyError:
        raise InputError(f"scenario: unknown built-in scenario {name!r}; expected one of: {', '.join(BUILDERS)}") from None
