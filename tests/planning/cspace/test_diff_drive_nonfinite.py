"""``SE2CSpace``'s checkers on non-finite poses, and the free heading kept to goals; held against shapely."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import shapely
from shapely import affinity

from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import Rectangle
from motionlab.planning.cspace.diff_drive import GOAL_HEADING_CANDIDATES, SE2CSpace
from motionlab.planning.problem import Scenario
from motionlab.robots.diff_drive import DiffDrive

FOOTPRINT = np.array([[-0.2, -0.2], [0.3, -0.2], [0.3, 0.2], [-0.2, 0.2]])
"""0.4 wide across the heading, 0.5 long along it."""
WALLS = (Rectangle(6.0, 0.0, 10.0, 4.75), Rectangle(6.0, 5.25, 10.0, 10.0))
"""A corridor 0.5 wide along x at y = 5, x in [6, 10]: the robot fits through it facing along x only."""
START, GOAL = np.array([2.0, 1.0, 0.0]), np.array([2.0, 8.0, math.nan])
"""The goal's bearing from the start is pi / 2, free there, so ``goal_heading`` is pi / 2."""
IN_CORRIDOR = np.array([8.0, 5.0])


@pytest.fixture(scope="module")
def space() -> SE2CSpace:
    robot = DiffDrive(0.4, 0.1, FOOTPRINT)
    return SE2CSpace(Scenario("corridor", Rectangle(0.0, 0.0, 10.0, 10.0), robot, WALLS, ("low", "high"), START, GOAL))


def _shapely_free(pose: np.ndarray) -> bool:
    """The oracle: the reference point in the workspace and the placed footprint at a positive distance from every wall."""
    x, y, theta = (float(v) for v in pose)
    if not (0.0 <= x <= 10.0 and 0.0 <= y <= 10.0):
        return False
    body = affinity.translate(affinity.rotate(shapely.Polygon(FOOTPRINT), theta, origin=(0, 0), use_radians=True), x, y)
    return all(body.distance(shapely.box(w.xmin, w.ymin, w.xmax, w.ymax)) > 1e-9 for w in WALLS)


BASE = np.array([3.0, 5.0, 0.3])


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf], ids=["nan", "+inf", "-inf"])
@pytest.mark.parametrize("axis", [0, 1, 2], ids=["x", "y", "theta"])
def test_a_non_finite_coordinate_is_invalid_for_every_checker(space: SE2CSpace, axis: int, value: float) -> None:
    assert _shapely_free(BASE) and space.is_valid(BASE)  # the finite pose beside it is free, by the oracle and the space
    q = BASE.copy()
    q[axis] = value
    assert not space.is_valid(q)  # a NaN heading was read as the goal's heading (valid), an infinite one raised ValueError
    assert not space.is_motion_valid(BASE, q) and not space.is_motion_valid(q, BASE)
    assert not space.are_valid(np.vstack([BASE, q])).tolist()[1]
    assert space.state_clearance(q)[0] == -math.inf  # a NaN y had clearance 1.0 (and a NaN x NaN)
    assert space.path_clearance(np.vstack([BASE, q])) == -math.inf


@pytest.mark.parametrize("value", [math.inf, -math.inf], ids=["+inf", "-inf"])
def test_an_infinite_heading_is_explained_not_raised(space: SE2CSpace, value: float) -> None:
    assert space.explain_invalid(np.array([*BASE[:2], value])) == f"heading {value:g} is not finite"


@pytest.mark.parametrize("axis", [0, 1])
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf], ids=["nan", "+inf", "-inf"])
def test_a_non_finite_position_is_explained(space: SE2CSpace, axis: int, value: float) -> None:
    q = BASE.copy()
    q[axis] = value
    assert "is not finite" in (space.explain_invalid(q) or "")


def test_the_free_heading_stays_where_it_is_documented(space: SE2CSpace) -> None:
    """The scenario's goal with its NaN heading: the checkers refuse it, the goal functions complete it."""
    assert space.goal_heading == pytest.approx(math.pi / 2) and _shapely_free(space.resolve(GOAL))
    assert not space.is_valid(GOAL)  # it was True: the NaN read as "use the goal heading"
    assert space.explain_invalid(GOAL) is None
    completed = space.goal_configurations(GOAL)
    assert len(completed) > 0 and all(_shapely_free(q) and space.is_valid(q) for q in completed)


def test_a_free_heading_is_judged_at_its_own_position(space: SE2CSpace) -> None:
    """In the corridor only headings along x are free; the goal's stand-in heading, pi / 2, is not."""
    thetas = np.linspace(-math.pi, math.pi, GOAL_HEADING_CANDIDATES, endpoint=False)
    oracle = [theta for theta in thetas if _shapely_free(np.array([*IN_CORRIDOR, theta]))]
    assert oracle and not _shapely_free(np.array([*IN_CORRIDOR, space.goal_heading]))
    q = np.array([*IN_CORRIDOR, math.nan])
    assert space.explain_invalid(q) is None  # it said "collides at every heading", trying pi / 2 only
    np.testing.assert_allclose(np.sort(space.goal_configurations(q)[:, 2]), np.sort(np.angle(np.exp(1j * np.array(oracle)))), atol=1e-12)


@pytest.mark.parametrize(("q", "expected"), [([1.0, 2.0], "shape (2,)"), ("pose", "expected numbers"), ([[1.0, 2.0, 0.0]] * 2, "shape (2, 3)")])
def test_a_pose_that_is_not_three_numbers_is_refused(space: SE2CSpace, q: object, expected: str) -> None:
    with pytest.raises(InputError, match=r"^q: .*" + expected.replace("(", r"\(").replace(")", r"\)")):
        space.is_valid(q)  # type: ignore[arg-type]
    with pytest.raises(InputError, match=r"^q1: "):
        space.is_motion_valid(BASE, q)  # type: ignore[arg-type]


TWO = [1.0, 2.0]
CALLS = {
    "distance": (lambda s: s.distance(TWO, BASE), "a"),
    "interpolate": (lambda s: s.interpolate(BASE, TWO, 0.5), "b"),
    "interpolate t": (lambda s: s.interpolate(BASE, BASE, math.nan), "t"),
    "are_valid": (lambda s: s.are_valid(np.zeros((4, 2))), "q"),
    "are_motions_valid": (lambda s: s.are_motions_valid(np.zeros((2, 3)), np.zeros((3, 3))), "q0, q1"),
    "state_clearance": (lambda s: s.state_clearance(TWO), "q"),
    "path_clearance": (lambda s: s.path_clearance(np.zeros((0, 3))), "path"),
    "path_length": (lambda s: s.path_length("path"), "path"),
    "path_turning": (lambda s: s.path_turning(np.zeros((3, 2))), "path"),
    "swept_pieces": (lambda s: s.swept_pieces(BASE, TWO), "q1"),
    "goal_configurations": (lambda s: s.goal_configurations(TWO), "goal"),
    "explain_invalid": (lambda s: s.explain_invalid(None), "q"),
    "sample": (lambda s: s.sample(7), "rng"),
}


@pytest.mark.parametrize("call", CALLS)
def test_every_public_method_names_the_bad_argument(space: SE2CSpace, call: str) -> None:
    method, field = CALLS[call]
    with pytest.raises(InputError, match=rf"^{re.escape(field)}: expected "):
        method(space)


def test_a_scenario_of_another_robot_is_refused() -> None:
    from motionlab.robots.disk_fleet import DiskFleet

    scenario = Scenario("disks", Rectangle(0.0, 0.0, 4.0, 4.0), DiskFleet((0.2,)), (), (), np.array([1.0, 1.0]), np.array([3.0, 3.0]))
    with pytest.raises(InputError, match="expected a DiffDrive robot, got a DiskFleet"):
        SE2CSpace(scenario)


@pytest.mark.parametrize("measure", ["path_length", "path_turning", "swept_pieces"])
def test_measures_refuse_a_non_finite_pose_by_row(space: SE2CSpace, measure: str) -> None:
    """A measure has no "invalid" answer; an infinite heading raised ValueError('math domain error') from steer."""
    path = np.array([BASE, [3.5, 5.0, math.inf]])
    with pytest.raises(InputError, match=r"expected finite poses, got \[3.5, 5.0, inf\]"):
        getattr(space, measure)(*(path if measure == "swept_pieces" else (path,)))
