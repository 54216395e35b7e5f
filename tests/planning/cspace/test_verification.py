"""The exact path check and its first-collision report, against closed-form contact times.

A single disk of radius r moving along x toward a wall face at x = w first
touches it when its centre reaches x = w - r: the report's edge fraction must
match that, and the depth must be the deepest overlap along the edge.
"""

from __future__ import annotations

import numpy as np
import pytest

from motionlab.geometry.shapes import Disk, Pose2, Rectangle
from motionlab.planning.cspace.disk_fleet import DiskFleetCSpace
from motionlab.planning.cspace.verification import first_collision
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet

R = 0.05


def _wall_world() -> DiskFleetCSpace:
    scenario = Scenario(
        "wall", Rectangle(0.0, 0.0, 1.0, 1.0), DiskFleet(np.array([R])),
        (Rectangle(0.6, 0.0, 0.62, 0.8),), ("wall",), np.array([0.2, 0.3]), np.array([0.9, 0.3]),
    )
    return DiskFleetCSpace(scenario)


def test_a_free_path_has_no_collision() -> None:
    cspace = _wall_world()
    path = np.array([[0.2, 0.3], [0.3, 0.9], [0.9, 0.9], [0.9, 0.3]])
    assert first_collision(cspace, path) is None


@pytest.mark.parametrize("start_x", [0.1, 0.3, 0.5])
def test_the_first_contact_is_located_where_the_disk_touches_the_wall(start_x: float) -> None:
    cspace = _wall_world()
    path = np.array([[0.2, 0.9], [start_x, 0.3], [0.9, 0.3]])
    hit = first_collision(cspace, path)
    assert hit is not None and hit.segment == 1 and "wall" in hit.what
    expected = (0.6 - R - start_x) / (0.9 - start_x)
    assert hit.fraction == pytest.approx(expected, abs=1e-9)
    assert hit.time == pytest.approx(1 + expected, abs=1e-9)
    assert hit.depth == pytest.approx(R + 0.01, abs=1e-3)  # deepest when the centre is inside the 0.02-thick wall


def test_a_path_starting_in_collision_is_reported_at_time_zero() -> None:
    cspace = _wall_world()
    hit = first_collision(cspace, np.array([[0.61, 0.3], [0.9, 0.3]]))
    assert hit is not None and hit.segment == 0 and hit.fraction == 0.0


def test_disks_colliding_with_each_other_are_named() -> None:
    scenario = Scenario(
        "pair", Rectangle(0.0, 0.0, 1.0, 1.0), DiskFleet(np.array([R, R])),
        (Disk(0.05, Pose2(0.5, 0.9)),), ("pebble",), np.array([0.2, 0.5, 0.8, 0.5]), np.array([0.8, 0.5, 0.2, 0.5]),
    )
    cspace = DiskFleetCSpace(scenario)
    hit = first_collision(cspace, np.array([scenario.start, scenario.goal]))  # a head-on swap
    assert hit is not None and "disks 0 and 1 collide" in hit.what
    assert hit.fraction == pytest.approx((0.6 - 2 * R) / 1.2, abs=1e-9)  # the gap 0.6 closes at 1.2 per unit time


@pytest.mark.parametrize(
    ("cspace", "path", "message"),
    [
        ("wall", [[0.2, 0.3]], r"^cspace: str lacks low, high"),
        (None, np.zeros((3, 3)), r"^path: expected an array of shape \(k, 2\), got shape \(3, 3\)$"),  # was reshaped into other waypoints
        (None, [0.2, 0.3], r"^path: expected an array of shape \(k, 2\), got shape \(2,\)$"),
        (None, "a path", r"^path: expected numbers, got 'a path'$"),
    ],
)
def test_a_path_or_cspace_of_the_wrong_kind_is_named(cspace: object, path: object, message: str) -> None:
    from motionlab.geometry.errors import InputError

    with pytest.raises(InputError, match=message):
        first_collision(_wall_world() if cspace is None else cspace, path)  # type: ignore[arg-type]


def test_a_configuration_with_nan_is_explained_as_such_not_blamed_on_an_obstacle() -> None:
    space = _wall_world()
    assert space.explain_invalid(np.array([0.2, np.nan])) == "coordinate 1 of disk 0 is nan, not a finite number"
    hit = first_collision(space, np.array([[0.2, 0.3], [np.nan, 0.3]]))
    assert hit is not None and "outside the C-space bounds on axis 0" in hit.what
