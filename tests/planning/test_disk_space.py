"""The compound R^2 x N state space: per-disk bounds and lossless conversions."""

from __future__ import annotations

import numpy as np
import pytest

from motionlab.geometry.shapes import Rectangle
from motionlab.geometry.validation import GeometryInputError
from motionlab.planning._ompl import ob
from motionlab.planning.disk_space import DiskFleetStateSpace
from motionlab.robots.disk_fleet import DiskFleet


def test_each_subspace_is_the_workspace_shrunk_by_its_radius() -> None:
    space = DiskFleetStateSpace(Rectangle(0.0, 0.0, 2.0, 1.0), DiskFleet(np.array([0.1, 0.25])))
    assert space.space.getSubspaceCount() == 2
    np.testing.assert_allclose(space.low, [0.1, 0.1, 0.25, 0.25])
    np.testing.assert_allclose(space.high, [1.9, 0.9, 1.75, 0.75])
    for k in range(2):
        bounds = space.space.getSubspace(k).getBounds()
        assert (bounds.low[0], bounds.high[1]) == pytest.approx((space.low[2 * k], space.high[2 * k + 1]))


def test_state_array_round_trip_and_ompl_distance() -> None:
    space = DiskFleetStateSpace(Rectangle(0.0, 0.0, 1.0, 1.0), DiskFleet(np.array([0.1, 0.1, 0.1])))
    a, b = ob.State(space.space), ob.State(space.space)
    qa, qb = np.array([0.2, 0.3, 0.4, 0.5, 0.6, 0.7]), np.array([0.8, 0.3, 0.4, 0.9, 0.6, 0.7])
    space.write_state(qa, a())
    space.write_state(qb, b())
    np.testing.assert_array_equal(space.to_array(a()), qa)
    # OMPL's compound distance is the sum of the per-disk distances
    assert space.space.distance(a(), b()) == pytest.approx(0.6 + 0.4)


def test_a_disk_larger_than_the_workspace_is_refused() -> None:
    with pytest.raises(GeometryInputError, match=r"robot.radii\[0\]: a disk of radius 0.6 does not fit"):
        DiskFleetStateSpace(Rectangle(0.0, 0.0, 1.0, 1.0), DiskFleet(np.array([0.6])))
