"""A number (or string, table, boolean) where a scenario or room file expects a list or table is named for what
it is, by the same helper (``motionlab.geometry.validation.described``) on every path: the list checks of the
TOML reader and the array-shape checks of ``finite_array`` (``got shape ()`` said nothing)."""

from __future__ import annotations

import math

import pytest
import shapely

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import finite_array, finite_points
from motionlab.scenarios.problems.toml_format import load_scenario
from tests.scenarios.problems.test_value_kinds_and_sizes import DISKS, ROOM, _load

WORKSPACE = "workspace = [0.0, 0.0, 2.0, 1.0]"
HEAD = DISKS.split("[[obstacles]]")[0]
"""``DISKS`` without its obstacles: the workspace and the [robot] table."""


@pytest.mark.parametrize(
    ("text", "old", "new", "expected"),
    [
        (DISKS, "radii = [0.1]", "radii = 0.1", "robot.radii: expected a list of numbers, got the number 0.1"),
        (DISKS, "radii = [0.1]", 'radii = "0.1"', "robot.radii: expected a list of numbers, got the string '0.1'"),
        (ROOM, "footprint = [[-0.25, -0.25], [0.3, -0.25], [0.35, 0.0], [0.3, 0.25], [-0.25, 0.25]]", "footprint = 7", "robot.footprint: expected an array of shape (Nx2), got the number 7"),
        (DISKS, "polygon = [[1.4, 0.4], [1.6, 0.4], [1.5, 0.6]]", "polygon = 2.5",
         "obstacles[3].polygon: expected an array of shape (Nx2), got the number 2.5"),
        (HEAD, WORKSPACE, f"{WORKSPACE}\nobstacles = 3", "obstacles: expected an array of tables ([[obstacles]]), got the number 3"),
        (HEAD, WORKSPACE, f"{WORKSPACE}\nobstacles = [5]", "obstacles[0]: expected a table, got the number 5"),
        (WORKSPACE, WORKSPACE, f'{WORKSPACE}\nrobot = "disks"', "robot: expected a [robot] table, got the string 'disks'"),
    ],
)
def test_a_scalar_where_a_list_or_table_is_expected_is_named(tmp_path, text: str, old: str, new: str, expected: str) -> None:
    assert _load(tmp_path, text, old, new) == expected


@pytest.mark.parametrize(
    ("check", "value", "expected"),
    [
        (lambda v: finite_array(v, "f", (None, 2)), 7, "f: expected an array of shape (Nx2), got the number 7"),
        (lambda v: finite_array(v, "f", (3,)), 0.5, "f: expected an array of shape (3), got the number 0.5"),
        (lambda v: finite_points(v, "p", 2), 1.5, "p: expected an array of shape (..., 2), got the number 1.5"),
        (lambda v: finite_array(v, "f", (None, 2)), [1.0, 2.0, 3.0], "f: expected an array of shape (Nx2), got shape (3,)"),
    ],
)
def test_finite_array_names_a_number_given_for_an_array(check, value, expected: str) -> None:
    with pytest.raises(InputError) as error:
        check(value)
    assert str(error.value) == expected


def test_an_obstacle_polygon_wider_than_the_coordinate_limit_loads(tmp_path) -> None:
    """Coordinates are within +-1e6; the workspace's width and a polygon's bounding-box diagonal may be longer: only the size floor applies."""
    text = (
        "workspace = [-1000000.0, -1000000.0, 1000000.0, 1000000.0]\n"
        '[robot]\nkind = "disks"\nradii = [1000.0]\nstart = [[-900000.0, 900000.0]]\ngoal = [[900000.0, 900000.0]]\n'
        "[[obstacles]]\npolygon = [[-900000.0, -900000.0], [900000.0, -900000.0], [0.0, 500000.0]]\n"
    )
    path = tmp_path / "wide.toml"
    path.write_text(text, encoding="utf-8")
    (wide,) = load_scenario(path).obstacles
    xmin, ymin, xmax, ymax = shapely.Polygon(wide.vertices()).bounds
    assert math.hypot(xmax - xmin, ymax - ymin) > 1e6
