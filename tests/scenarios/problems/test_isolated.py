"""plan_isolated: what cannot reach the worker is named before any process starts, and params reach plan() as given."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from motionlab import plan_isolated
from motionlab.geometry.errors import InputError
from tests.planning.cspace.test_user_cspace import WallSquare

START, GOAL = np.array([0.1, 0.1]), np.array([0.9, 0.1])


def _local_cspace() -> WallSquare:
    class Local(WallSquare):
        pass

    return Local()


@pytest.mark.parametrize(
    ("problem", "extra", "message"),
    [
        (_local_cspace(), {}, r"^problem: cannot be sent to the worker process \(Can't pickle local object '_local_cspace.<locals>.Local'\); define it at the top level"),
        (WallSquare(), {"options": lambda: None}, r"^options: cannot be sent to the worker process \(Can't pickle <function <lambda>"),
        # dict() in the parent turned a list of pairs into parameters and raised its own ValueError for a string
        (WallSquare(), {"params": [("range", 0.1)]}, r"^params: expected a mapping of parameter names to values such as \{'range': 0.3\}, got \[\('range', 0.1\)\]$"),
        (WallSquare(), {"params": "range=0.1"}, r"^params: expected a mapping of parameter names to values such as \{'range': 0.3\}, got 'range=0.1'$"),
    ],
)
def test_bad_arguments_are_named_not_raised_by_pickle_or_dict(problem: object, extra: dict, message: str) -> None:
    with pytest.raises(InputError, match=message):
        plan_isolated(problem, "rrt", 0.5, seed=1, start=START, goal=GOAL, **extra)  # type: ignore[arg-type]


def test_a_module_level_cspace_with_mapped_params_plans_in_the_worker() -> None:
    result = plan_isolated(WallSquare(), "rrt", 2.0, seed=1, params={"range": 0.1}, start=START, goal=GOAL)
    assert result.solved and float(result.params["range"]) == pytest.approx(0.1)
    wall = shapely.box(0.45, -1.0, 0.55, 0.9 - 1e-9)  # WallSquare's wall: 0.45 <= x <= 0.55 and y < 0.9
    assert not any(shapely.LineString([a, b]).intersects(wall) for a, b in zip(result.path[:-1], result.path[1:]))
