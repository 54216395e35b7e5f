"""The default metric of a topology is OMPL's own: distances and interpolated states of the matching OMPL space.

Oracle: OMPL's ``StateSpace.distance`` and ``StateSpace.interpolate`` on the
space ``OmplSpace`` builds, for mixed R^k and SE(2) topologies.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from motionlab import plan
from motionlab.geometry.errors import InputError
from motionlab.planning.cspace.metric import topology_distance, topology_interpolate, topology_path_length
from motionlab.planning.cspace.protocol import full_cspace
from motionlab.planning.cspace.topology import RealVectorBlock, SE2Block
from motionlab.planning.ompl import ob
from motionlab.planning.ompl.spaces import OmplSpace

TOPOLOGIES = [
    (SE2Block((0.0, 0.0), (4.0, 3.0)),),
    (RealVectorBlock((0.0, -1.0), (2.0, 1.0)), SE2Block((-1.0, -1.0), (1.0, 1.0)), RealVectorBlock((0.0,), (5.0,))),
    (RealVectorBlock((0.0, 0.0, 0.0), (1.0, 1.0, 1.0)),),
]


def _draw(topology: tuple, rng: np.random.Generator) -> np.ndarray:
    parts = []
    for factor in topology:
        if isinstance(factor, SE2Block):
            parts.append([*rng.uniform(factor.low, factor.high), rng.uniform(-math.pi, math.pi)])
        else:
            parts.append(rng.uniform(factor.low, factor.high))
    return np.concatenate(parts)


@pytest.mark.parametrize("topology", TOPOLOGIES)
def test_distance_and_interpolation_are_those_of_the_ompl_space(topology: tuple) -> None:
    space = OmplSpace(topology)
    rng = np.random.default_rng(3)
    a, b, between = ob.State(space.space), ob.State(space.space), ob.State(space.space)
    for _ in range(200):
        qa, qb, t = _draw(topology, rng), _draw(topology, rng), float(rng.uniform())
        space.write_state(qa, a())
        space.write_state(qb, b())
        assert topology_distance(topology, qa, qb) == pytest.approx(space.space.distance(a(), b()), abs=1e-12)
        space.space.interpolate(a(), b(), t, between())
        np.testing.assert_allclose(topology_interpolate(topology, qa, qb, t), space.to_array(between()), atol=1e-12)


class PointWithHeading:
    """A user's SE(2) C-space without ``distance``: everything free in [0, 4] x [0, 3]."""

    low, high = np.array([0.0, 0.0, -math.pi]), np.array([4.0, 3.0, math.pi])
    topology = (SE2Block((0.0, 0.0), (4.0, 3.0)),)

    def is_valid(self, q: np.ndarray) -> bool:
        return True

    def is_motion_valid(self, a: np.ndarray, b: np.ndarray) -> bool:
        return True

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        return rng.uniform(self.low, self.high)


def test_a_user_se2_cspace_without_a_metric_measures_its_path_as_ompl_prices_it() -> None:
    # across the heading wrap: from 3 rad to -3 rad is a turn of 2 pi - 6 rad, not 6 rad
    start, goal = np.array([0.5, 0.5, 3.0]), np.array([3.5, 2.5, -3.0])
    result = plan(PointWithHeading(), "rrtconnect", 1.0, start=start, goal=goal)
    assert result.solved and result.verified
    ompl_length = sum(topology_distance(PointWithHeading.topology, a, b) for a, b in zip(result.path[:-1], result.path[1:]))
    assert result.length == pytest.approx(ompl_length) == pytest.approx(result.final_cost)
    straight = math.hypot(3.0, 2.0) + 0.5 * (2.0 * math.pi - 6.0)
    assert full_cspace(PointWithHeading()).distance(start, goal) == pytest.approx(straight)


class ThreeTimesFarther(PointWithHeading):
    """A user's own ``distance`` that OMPL does not plan with: three times the topology's metric."""

    def distance(self, a: np.ndarray, b: np.ndarray) -> float:
        return 3.0 * topology_distance(self.topology, a, b)


def test_costs_are_in_the_metric_the_planner_prices_paths_in_and_length_in_the_users() -> None:
    start, goal = np.array([0.5, 0.5, 0.0]), np.array([3.5, 2.5, 1.0])
    result = plan(ThreeTimesFarther(), "RRTstar", 0.3, start=start, goal=goal)
    assert result.solved and result.optimizing
    ompl_cost = sum(topology_distance(ThreeTimesFarther.topology, a, b) for a, b in zip(result.raw_path[:-1], result.raw_path[1:]))
    assert result.final_cost == pytest.approx(ompl_cost) and result.final_cost <= result.first_solution_cost + 1e-9
    assert result.progress[-1][1] == pytest.approx(result.final_cost)  # OMPL's own report of the same path
    assert result.raw_length == pytest.approx(3.0 * ompl_cost)  # the user's metric


@pytest.mark.parametrize("bad", [float("nan"), -1.0, float("inf"), "far"])
def test_a_distance_that_is_not_a_finite_nonnegative_number_is_refused_naming_it(bad: object) -> None:
    broken = type("Broken", (PointWithHeading,), {"distance": lambda self, a, b: bad})()
    with pytest.raises(InputError, match="^distance: expected a finite length >= 0, got"):
        plan(broken, "rrtconnect", 1.0, start=np.array([0.5, 0.5, 0.0]), goal=np.array([3.5, 2.5, 1.0]))


PLANE = (SE2Block((0.0, 0.0), (4.0, 3.0)),)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: topology_distance("se2", [0, 0, 0], [1, 1, 1]), r"^topology: expected a tuple of RealVectorBlock and SE2Block factors, got 'se2'$"),
        (lambda: topology_distance((), [0, 0, 0], [1, 1, 1]), r"^topology: expected at least one factor \(a RealVectorBlock or SE2Block\), got none$"),
        (lambda: topology_distance((SE2Block((0.0, 0.0), (1.0, 1.0)), "r2"), [0] * 5, [1] * 5), r"^topology\[1\]: expected a RealVectorBlock or SE2Block, got str$"),
        (lambda: topology_distance(PLANE, [0, 0], [1, 1, 1]), r"^a: expected an array of shape \(3\), got"),
        (lambda: topology_distance(PLANE, [0, 0, 0], ["1", 1, 1]), r"^b: expected numbers, got"),
        (lambda: topology_interpolate(PLANE, [0, 0, 0], [1, 1, float("nan")], 0.5), r"^b: expected finite numbers"),
        (lambda: topology_interpolate(PLANE, [0, 0, 0], [1, 1, 1], 1.5), r"^t: expected a fraction in \[0, 1\], got 1.5$"),
        (lambda: topology_interpolate(PLANE, [0, 0, 0], [1, 1, 1], "half"), r"^t: expected a number, got the string 'half'$"),
        (lambda: topology_path_length(PLANE, [[0, 0], [1, 1]]), r"^path: expected an array of shape \(Nx3\), got"),
    ],
)
def test_the_metric_names_the_wrong_argument(call, message: str) -> None:
    """A string topology raised AttributeError ('str' object has no attribute 'dimension'), and a short b an IndexError."""
    with pytest.raises(InputError, match=message):
        call()


def test_the_path_length_is_the_sum_of_its_edges_distances() -> None:
    path = np.array([[0.0, 0.0, 0.0], [3.0, 4.0, 0.0], [3.0, 4.0, math.pi / 2]])
    assert topology_path_length(PLANE, path) == pytest.approx(5.0 + 0.5 * math.pi / 2)
