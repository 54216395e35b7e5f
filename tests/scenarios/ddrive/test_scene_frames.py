"""The ddrive viewer page's animation stays bounded for long runs (a large room)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motionlab.geometry.shapes import Rectangle
from motionlab.planning.lattice.wheel_commands import dd_path_follow
from motionlab.planning.problem import Scenario
from motionlab.robots.diff_drive import DiffDrive
from motionlab.scenarios.ddrive.scene import MAX_FRAMES, ddrive_scene

ROBOT = DiffDrive(0.4, 0.2, np.array([[-0.25, -0.25], [0.3, -0.25], [0.3, 0.25], [-0.25, 0.25]]), max_wheel_speed=3.0)


@pytest.mark.parametrize("length", [3.0, 2000.0])
def test_frames_follow_the_execution_time_up_to_the_cap(length: float) -> None:
    """A straight drive of ``length`` at the wheel limit takes length / (r * 3 rad/s) s (closed form)."""
    path = np.array([[0.0, 0.0, 0.0], [length, 0.0, 0.0]])
    scenario = Scenario("long", Rectangle(0.0, -1.0, length, 1.0), ROBOT, (), (), path[0], path[1])
    commands = dd_path_follow(path, ROBOT)
    duration = length / (0.2 * 3.0)
    assert sum(c[2] for c in commands) == pytest.approx(duration)
    viewer = ddrive_scene(scenario, path, commands)
    assert viewer.animation_frames == min(MAX_FRAMES, math.ceil(duration * 30.0) + 1)  # 100,001 frames for 2 km before
