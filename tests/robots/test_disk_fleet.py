"""DiskFleet validation."""

from __future__ import annotations

import numpy as np
import pytest

from motionlab.geometry.errors import InputError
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
