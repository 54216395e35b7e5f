"""``Scenario`` and ``robot_of`` refuse what a planner author may pass by mistake, naming the field."""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest

from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import Disk, Pose2
from motionlab.planning.cspace.diff_drive import SE2CSpace
from motionlab.planning.cspace.disk_fleet import DiskFleetCSpace
from motionlab.scenarios.ddrive.room import load_ddrive_scenario
from motionlab.scenarios.disks.builtin import builtin_scenario

DISKS = builtin_scenario("narrow_passage")

FIELDS = {
    "name": (3, "name: expected a string, got int"),
    "workspace": ((0.0, 0.0, 1.0, 1.0), "workspace: expected a Rectangle, got tuple"),
    "robot": ("disks", "robot: expected a DiskFleet or a DiffDrive, got str"),
    "obstacles": (Disk(0.1, Pose2(0.5, 0.5)), "obstacles: expected a tuple, got Disk"),
    "obstacle_names": ("wall", "obstacle_names: expected a tuple, got str"),
}


@pytest.mark.parametrize("field", FIELDS)
def test_a_field_of_the_wrong_type_is_named(field: str) -> None:
    value, message = FIELDS[field]
    with pytest.raises(InputError, match="^" + re.escape(message) + "$"):
        dataclasses.replace(DISKS, **{field: value})


def test_an_obstacle_that_is_no_shape_is_named_by_its_index() -> None:
    with pytest.raises(InputError, match=r"^obstacles\[1\]: expected a Disk, Rectangle, OrientedBox or ConvexPolygon, got ndarray$"):
        dataclasses.replace(DISKS, obstacles=(DISKS.obstacles[0], np.zeros(3)), obstacle_names=("a", "b"))
    with pytest.raises(InputError, match=r"^obstacle_names\[0\]: expected a string, got int$"):
        dataclasses.replace(DISKS, obstacle_names=(7, *DISKS.obstacle_names[1:]))


def test_lists_of_obstacles_and_names_are_kept_as_tuples() -> None:
    scenario = dataclasses.replace(DISKS, obstacles=list(DISKS.obstacles), obstacle_names=list(DISKS.obstacle_names))
    assert scenario.obstacles == DISKS.obstacles and scenario.obstacle_names == DISKS.obstacle_names
    assert isinstance(scenario.obstacles, tuple) and isinstance(scenario.obstacle_names, tuple)


@pytest.mark.parametrize("build", [DiskFleetCSpace, SE2CSpace])
def test_a_cspace_of_the_other_robot_or_of_no_scenario_is_refused(build: type) -> None:
    other = load_ddrive_scenario() if build is DiskFleetCSpace else DISKS
    with pytest.raises(InputError, match=r"^scenario '.+': expected a (DiskFleet|DiffDrive) robot, got a (DiffDrive|DiskFleet)$"):
        build(other)
    with pytest.raises(InputError, match=r"^scenario: expected a Scenario, got str$"):
        build("narrow_passage")

