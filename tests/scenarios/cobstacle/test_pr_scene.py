"""The PR arm's viewer scene when the bar reaches no obstacle (an empty C-obstacle), and its input check."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from motionlab.geometry.errors import InputError
from motionlab.planning.cobstacles.pr_arm import pr_cobstacle
from motionlab.robots.pr_arm import PRArm
from motionlab.scenarios.cobstacle import examples
from motionlab.scenarios.cobstacle.scene import pr_scene

OUT_OF_REACH = "30,30 34,30 34,33"
IN_REACH = examples.PR_OBSTACLES[0]


@pytest.mark.parametrize("obstacle", [OUT_OF_REACH, IN_REACH])
def test_scene_shows_the_cloud_exactly_when_the_bar_reaches_an_obstacle(obstacle: str) -> None:
    arm = PRArm()
    polygons = [examples.parse_polygon(obstacle, "obstacle")]
    # Oracle: the bar sweeps the rail's points within bar_length of it, so it can touch the polygon iff
    # the rail comes within bar_length of it (shapely distance).
    rail = shapely.LineString([(arm.x_min, arm.base_y), (arm.x_max, arm.base_y)])
    reachable = rail.distance(shapely.Polygon(polygons[0])) <= arm.bar_length
    grid = pr_cobstacle(arm, polygons, 51, 72)
    assert grid.occupied.any() == reachable
    viewer = pr_scene(arm, polygons, grid)
    assert ("cspace/cobstacle" in viewer.nodes) == reachable
    assert {"cspace/axes/x", "cspace/axes/theta"} <= viewer.nodes


def test_pr_cobstacle_names_an_arm_that_is_not_one() -> None:
    with pytest.raises(InputError, match="arm: expected a PRArm, got str"):
        pr_cobstacle("arm", [np.array([[5.0, 3.0], [9.0, 3.0], [9.0, 7.0]])])  # type: ignore[arg-type]
