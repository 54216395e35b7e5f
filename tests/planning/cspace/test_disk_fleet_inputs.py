"""The disk fleet's checkers called directly from a user's own loop: shapes, NaN and generators checked by name."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from motionlab.geometry.errors import InputError
from motionlab.planning.cspace.disk_fleet import DiskFleetCSpace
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
