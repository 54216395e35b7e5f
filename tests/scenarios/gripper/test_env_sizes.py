"""Gripper environment files: a link length or box extent below ``MIN_RELATIVE_SIZE`` of the palm is refused at its line."""

from __future__ import annotations

import pytest

from motionlab.geometry.errors import GripperEnvError
from motionlab.geometry.validation import MIN_RELATIVE_SIZE
from motionlab.robots.gripper import PALM_HALF_LENGTH
from motionlab.scenarios.gripper.env import parse_gripper_env

SMALLEST = MIN_RELATIVE_SIZE * 2.0 * PALM_HALF_LENGTH  # the palm is 2 x 0.5 wide, by the robot's definition


@pytest.mark.parametrize(
    ("text", "where"),
    [("0 0 {} 1.5 0\n", "e.env:1: column 'length_j12'"), ("0 0 2 1.5 0\n1 2 3 {} 0\n", "e.env:2: column 'extent_y'")],
)
def test_tiny_sizes_name_the_line_and_column_and_the_bound_loads(text: str, where: str) -> None:
    with pytest.raises(GripperEnvError, match=rf"^{where}: expected a length of at least 1e-07 \(1e-07 of the palm's width 1\), got 1e-300$"):
        parse_gripper_env(text.format("1e-300"), "e.env")
    env = parse_gripper_env(text.format(repr(SMALLEST)), "e.env")
    assert SMALLEST in (env.robot.length_12, *env.obstacles[:, 3])
