"""The disk fleet's checkers called directly from a user's own loop: shapes, NaN and generators checked by name."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import Disk, Rectangle
from motionlab.planning.cspace.disk_fleet import DiskFleetChecker, DiskFleetCSpace
from motionlab.robots.disk_fleet import DiskFleet
from motionlab.scenarios.disks.builtin import builtin_scenario

SCENARIO = builtin_scenario("narrow_passage")
SPACE = DiskFleetCSpace(SCENARIO)
START = np.asarray(SPACE.sample_free(np.random.default_rng(0), 1)[0])


def _inside_by_shapely(q: np.ndarray) -> bool:
    """Every disk of configuration ``q`` lies in the workspace, by shapely (a NaN centre lies nowhere)."""
    ws = SCENARIO.workspace
    room = shapely.box(ws.xmin, ws.ymin, ws.xmax, ws.ymax)
    centres = q.reshape(-1, 2)
    return all(np.isfinite(c).all() and room.covers(shapely.Point(*c).buffer(r, 64)) for c, r in zip(centres, SCENARIO.robot.radii))


@pytest.mark.parametrize("coordinate", range(SPACE.dimension))
@pytest.mark.parametrize("end", ["start", "end"])
def test_a_motion_to_or_from_a_nan_configuration_is_not_valid(coordinate: int, end: str) -> None:
    """The exact kernel ignored a NaN in the end configuration and passed ``q -> NaN`` (and its path clearance) as free."""
    broken = START.copy()
    broken[coordinate] = np.nan
    q0, q1 = (broken, START) if end == "start" else (START, broken)
    assert not _inside_by_shapely(broken)
    assert SPACE.is_motion_valid(q0, q1) is False
    assert not SPACE.are_motions_valid(q0[None], q1[None])[0]
    assert SPACE.motion_clearance(q0, q1)[0] == -np.inf
    assert SPACE.path_clearance(np.array([q0, q1])) == -np.inf
    assert SPACE.is_motion_valid(START, START) is _inside_by_shapely(START) is True  # the positive control


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: SPACE.is_valid(np.concatenate([START, START])), r"^q: expected an array of shape \(8,\) or \(M, 8\), got shape \(16,\)$"),
        (lambda: SPACE.is_valid(np.array([START, START])), r"^q: expected one configuration of shape \(8,\), got 2 rows$"),
        (lambda: SPACE.is_valid("abc"), r"^q: expected an array of shape \(8,\) or \(M, 8\) of numbers, got 'abc'$"),
        (lambda: SPACE.are_valid(np.zeros((4, 4))), r"^q: expected .* got shape \(4, 4\)$"),
        (lambda: SPACE.are_valid(np.zeros((2, 8, 1))), r"^q: expected .* got shape \(2, 8, 1\)$"),
        (lambda: SPACE.is_motion_valid(START, np.zeros(16)), r"^q1: expected .* got shape \(16,\)$"),
        (lambda: SPACE.are_motions_valid(np.zeros((2, 8)), np.zeros((3, 8))), r"^q0, q1: expected as many start as end configurations, got 2 and 3$"),
        (lambda: SPACE.path_clearance(np.zeros((0, 8))), r"^path: expected at least one configuration, got none$"),
        (lambda: SPACE.explain_invalid(np.zeros(3)), r"^q: expected .* got shape \(3,\)$"),
        (lambda: SPACE.sample(None), r"^rng: expected a numpy.random.Generator .*got NoneType$"),
        (lambda: SPACE.sample_free(3, 2), r"^rng: expected a numpy.random.Generator .*got int$"),
        (lambda: SPACE.sample_free(np.random.default_rng(0), 10**13), r"^count: 10,000,000,000,000 configurations of 8 numbers needs ~.* of memory"),
        (lambda: SPACE.interpolate(START, START, np.nan), r"^t: expected a finite number, got nan$"),
        (lambda: SPACE.interpolate(START, START, 2.0), r"^t: expected a fraction in \[0, 1\], got 2.0$"),
        (lambda: SPACE.interpolate(START, START, -0.5), r"^t: expected a fraction in \[0, 1\], got -0.5$"),
        (lambda: SPACE.interpolate(START, START, True), r"^t: expected a number, got the boolean true$"),
        (lambda: SPACE.interpolate(START, START[:4], 0.5), r"^b: expected .* got shape \(4,\)$"),
        (lambda: SPACE.distance(START, START[:4]), r"^b: expected .* got shape \(4,\)$"),
        (lambda: SPACE.distance(np.array([START, START]), START), r"^a: expected one configuration of shape \(8,\), got 2 rows$"),
        (lambda: SPACE.path_length(np.zeros((3, 7))), r"^path: expected .* got shape \(3, 7\)$"),
        (lambda: SPACE.path_turning(np.zeros((3, 7))), r"^path: expected .* got shape \(3, 7\)$"),
        (lambda: SPACE.goal_configurations(np.zeros(7)), r"^goal: expected .* got shape \(7,\)$"),
    ],
)
def test_misshapen_input_is_refused_by_name_not_read_as_other_rows(call, message: str) -> None:
    """16 numbers were read as two configurations (answering for the first), (4, 4) as (2, 8), and a huge count ran out of memory."""
    with pytest.raises(InputError, match=message):
        call()


def test_batches_answer_row_by_row_as_the_single_checks_do() -> None:
    rows = SPACE.sample_free(np.random.default_rng(1), 5)
    others = np.array([SPACE.sample(np.random.default_rng(k)) for k in range(5)])
    assert SPACE.are_valid(others).tolist() == [SPACE.is_valid(q) for q in others]
    assert SPACE.are_motions_valid(rows, others).tolist() == [SPACE.is_motion_valid(a, b) for a, b in zip(rows, others)]


def test_the_metric_hooks_answer_for_well_shaped_input() -> None:
    goal = np.asarray(SCENARIO.goal, dtype=float)
    np.testing.assert_array_equal(SPACE.interpolate(START, goal, 0.0), START)
    np.testing.assert_allclose(SPACE.interpolate(list(START), goal, 1), goal, atol=1e-15)
    assert SPACE.distance(START, goal) == pytest.approx(SPACE.path_length(np.array([START, goal])))
    assert SPACE.goal_configurations(goal).shape == (1, SPACE.dimension)


ROOM = Rectangle(0.0, 0.0, 1.0, 1.0)


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ((ROOM, DiskFleet([0.1]), [Disk(0.1)], []), r"^obstacle_names: expected one name per obstacle \(1\), got 0$"),
        (((0.0, 0.0, 1.0, 1.0), DiskFleet([0.1]), [], []), r"^workspace: expected a Rectangle, got tuple$"),
        ((ROOM, [0.1], [], []), r"^fleet: expected a DiskFleet, got list$"),
        ((ROOM, DiskFleet([0.1]), "ab", ["a", "b"]), r"^obstacles: expected a tuple, got str$"),
        ((ROOM, DiskFleet([0.1]), [Disk(0.1), Disk(0.1)], ["a", "a"]), r"^obstacle_names: names must be unique$"),
        ((ROOM, DiskFleet([0.1]), [Disk(0.1)], [3]), r"^obstacle_names\[0\]: expected a string, got int$"),
    ],
)
def test_a_checker_of_misfitting_parts_is_refused_naming_the_argument(arguments: tuple, message: str) -> None:
    """Without a ``Scenario`` to check them, a missing name was an IndexError and a tuple workspace an AttributeError."""
    with pytest.raises(InputError, match=message):
        DiskFleetChecker(*arguments)
