"""A C-space's topology as an OMPL space: the disk fleet's compound R^2 x N space has per-disk bounds and lossless conversions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import Rectangle
from motionlab.planning.cspace.disk_fleet import DiskFleetCSpace
from motionlab.planning.cspace.topology import SE2Block
from motionlab.planning.ompl import ob
from motionlab.planning.ompl.spaces import OmplSpace
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet


def _fleet_cspace(workspace: Rectangle, radii: list[float]) -> DiskFleetCSpace:
    fleet = DiskFleet(np.array(radii))
    low, high = fleet.center_bounds(workspace)
    return DiskFleetCSpace(Scenario("s", workspace, fleet, (), (), low, low))


def test_each_subspace_is_the_workspace_shrunk_by_its_radius() -> None:
    cspace = _fleet_cspace(Rectangle(0.0, 0.0, 2.0, 1.0), [0.1, 0.25])
    space = OmplSpace(cspace.topology)
    assert space.space.getSubspaceCount() == 2
    np.testing.assert_allclose(cspace.low, [0.1, 0.1, 0.25, 0.25])
    np.testing.assert_allclose(cspace.high, [1.9, 0.9, 1.75, 0.75])
    for k in range(2):
        bounds = space.space.getSubspace(k).getBounds()
        assert (bounds.low[0], bounds.high[1]) == pytest.approx((cspace.low[2 * k], cspace.high[2 * k + 1]))


def test_state_array_round_trip_and_ompl_distance() -> None:
    space = OmplSpace(_fleet_cspace(Rectangle(0.0, 0.0, 1.0, 1.0), [0.1, 0.1, 0.1]).topology)
    a, b = ob.State(space.space), ob.State(space.space)
    qa, qb = np.array([0.2, 0.3, 0.4, 0.5, 0.6, 0.7]), np.array([0.8, 0.3, 0.4, 0.9, 0.6, 0.7])
    space.write_state(qa, a())
    space.write_state(qb, b())
    np.testing.assert_array_equal(space.to_array(a()), qa)
    # OMPL's compound distance is the sum of the per-disk distances
    assert space.space.distance(a(), b()) == pytest.approx(0.6 + 0.4)


def test_a_lone_se2_factor_is_ompls_se2_space_and_headings_wrap() -> None:
    space = OmplSpace((SE2Block((0.0, 0.0), (5.0, 3.0), "pose"),))
    state = ob.State(space.space)
    space.write_state(np.array([1.0, 2.0, 3.0 * math.pi / 2.0]), state())
    np.testing.assert_allclose(space.to_array(state()), [1.0, 2.0, -math.pi / 2.0])


def test_a_disk_larger_than_the_workspace_is_refused() -> None:
    with pytest.raises(InputError, match=r"^robot.radii\[0\]: a disk of radius 0.6 has no room to move in the 1 x 1 workspace"):
        _fleet_cspace(Rectangle(0.0, 0.0, 1.0, 1.0), [0.6])
