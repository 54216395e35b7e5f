"""The example grids' windows: the C-obstacle of a rotating robot never reaches the border (checked with shapely)."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from shapely import affinity

from motionlab.scenarios.cobstacle.examples import SAMPLED_OBSTACLES, SAMPLED_ROBOT, parse_polygon, sampled_grid

SQUARE_ROBOT = np.array([[-3.0, -3.0], [3.0, -3.0], [3.0, 3.0], [-3.0, 3.0]])
"""The reported case: max |coordinate| is 3, but the corners are 3 sqrt(2) from the reference point."""

OFF_CENTRE_ROBOT = np.array([[3.0, 3.0], [6.0, 4.0], [4.0, 6.0]])
"""A robot away from its reference point: it sweeps a disk of radius |(6, 4)| = 7.2 as it turns, past 6 + 0.5."""


def _border(values: tuple[np.ndarray, ...]) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) of the window's border cells."""
    xs, ys = values[2], values[1]
    x = np.concatenate([xs, xs, np.full(len(ys), xs[0]), np.full(len(ys), xs[-1])])
    y = np.concatenate([np.full(len(xs), ys[0]), np.full(len(xs), ys[-1]), ys, ys])
    return x, y


@pytest.mark.parametrize(
    ("robot", "obstacles"),
    [
        (SQUARE_ROBOT, [np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])]),
        (parse_polygon(SAMPLED_ROBOT, "robot"), [parse_polygon(o, "obstacle") for o in SAMPLED_OBSTACLES]),
        (OFF_CENTRE_ROBOT, [np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 3.0]])]),
    ],
    ids=["square", "default-L", "off-centre"],
)
def test_no_border_cell_of_the_default_window_is_occupied(robot: np.ndarray, obstacles: list[np.ndarray]) -> None:
    grid = sampled_grid(robot, obstacles, (41, 41, 16))  # 16 headings include +-45 and +-135 degrees
    assert not grid.occupied[:, [0, -1], :].any() and not grid.occupied[:, :, [0, -1]].any()
    x, y = _border(grid.values)
    shapes = [shapely.Polygon(o) for o in obstacles]
    for theta in grid.values[0]:
        turned = affinity.rotate(shapely.Polygon(robot), float(theta), origin=(0.0, 0.0), use_radians=True)
        placed = [affinity.translate(turned, a, b) for a, b in zip(x, y)]
        assert not any(shapely.intersects(placed, s).any() for s in shapes)
    assert grid.occupied.any()
