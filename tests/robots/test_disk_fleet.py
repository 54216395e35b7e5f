"""DiskFleet validation."""

from __future__ import annotations

import numpy as np
import pytest

from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import Rectangle
from motionlab.planning.cspace.disk_fleet import DiskFleetCSpace
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import MAX_DISKS, DiskFleet


@pytest.mark.parametrize(
    ("radii", "message"),
    [
        ([], "at least one disk"),
        ([0.1, 0.0], r"robot.radii\[1\]"),
        ([0.1, np.inf], "finite"),
        ([[0.1]], "shape"),
        ([0.01] * (MAX_DISKS + 1), rf"^robot.radii: expected at most {MAX_DISKS} disks, got {MAX_DISKS + 1}$"),
    ],
)
def test_bad_radii(radii, message: str) -> None:
    with pytest.raises(InputError, match=message):
        DiskFleet(np.array(radii, dtype=float))


def test_configuration_shapes() -> None:
    fleet = DiskFleet(np.array([0.1, 0.2]))
    np.testing.assert_array_equal(fleet.validate_configuration([[1, 2], [3, 4]]), [1, 2, 3, 4])
    with pytest.raises(InputError, match="expected 2 points of 2 coordinates"):
        fleet.validate_configuration([1, 2, 3])
    with pytest.raises(InputError, match="finite"):
        fleet.validate_configuration([1, 2, 3, np.nan])
    assert [d.radius for d in fleet.shapes(np.array([0, 0, 1, 1]))] == [0.1, 0.2]


STRIP = Rectangle(0.0, 0.0, 1.0, 0.2)
"""A workspace 1 wide and 0.2 high."""


def test_centre_bounds_are_the_workspace_shrunk_by_each_radius() -> None:
    low, high = DiskFleet(np.array([0.05, 0.09])).center_bounds(STRIP)
    np.testing.assert_allclose(low, [0.05, 0.05, 0.09, 0.09])
    np.testing.assert_allclose(high, [0.95, 0.15, 0.91, 0.11])


@pytest.mark.parametrize(
    ("radii", "disk"),
    [
        ([0.05, 0.1], 1),  # exactly as high as the strip: its centre could only slide along y = 0.1
        ([0.3], 0),  # higher than the strip
        ([0.05, 0.6, 0.3], 1),  # wider than it too; the first disk without room is named
    ],
)
def test_a_disk_without_room_to_move_along_both_axes_is_refused_naming_it(radii: list[float], disk: int) -> None:
    message = (
        rf"^robot.radii\[{disk}\]: a disk of radius {radii[disk]:g} has no room to move in the 1 x 0.2 workspace; "
        r"expected a diameter less than its width and its height$"
    )
    fleet = DiskFleet(np.array(radii))
    with pytest.raises(InputError, match=message):
        fleet.center_bounds(STRIP)
    centres = np.tile([0.5, 0.1], len(radii))
    with pytest.raises(InputError, match=message):  # the C-space says so, not that its bounds are empty
        DiskFleetCSpace(Scenario("strip", STRIP, fleet, (), (), centres, centres))
