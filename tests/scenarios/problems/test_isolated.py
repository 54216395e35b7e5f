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


GUARDED_SCRIPT = '''
import os
import numpy as np
from motionlab import plan_isolated
from motionlab.geometry.errors import InputError

if __name__ == "__main__":
    class Guarded:  # exists only when the script runs as __main__, not in the worker that imports it
        low, high = np.zeros(2), np.ones(2)
        def is_valid(self, q): return True
        def is_motion_valid(self, a, b): return True
        def sample(self, rng): return rng.uniform(self.low, self.high)

    try:
        plan_isolated(Guarded(), "rrt", 0.5, seed=1, start=np.array([0.1, 0.1]), goal=np.array([0.9, 0.9]))
    except InputError as error:
        print(f"refused: {error}", flush=True)
    os._exit(0)
'''


def test_a_class_defined_under_the_main_guard_is_named_not_a_dead_worker(tmp_path) -> None:
    # It pickles in the script, but the worker imports the script without running the guarded block: that
    # killed the worker with a traceback on stderr and blamed the script for a guard it already had.
    import subprocess
    import sys

    script = tmp_path / "guarded.py"
    script.write_text(GUARDED_SCRIPT)
    run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert run.stdout.startswith("refused: problem: cannot be rebuilt in the worker process"), (run.stdout, run.stderr)
    assert "not under `if __name__ == '__main__':`" in run.stdout
    assert "Traceback" not in run.stderr
