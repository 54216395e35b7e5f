"""OMPL boundary behaviour: callback errors reach the caller, seeds, clean process exit."""

from __future__ import annotations

import subprocess
import sys

import pytest

from motionlab import plan
from motionlab.planning.cspace.disk_fleet import DiskFleetCSpace
from motionlab.planning.problem import Scenario
from tests.conftest import REPO_ROOT


class SensorFailure(RuntimeError):
    """Stands for any error raised inside a user's validity code."""


def _failing_after(method: str, calls: int) -> type[DiskFleetCSpace]:
    class Failing(DiskFleetCSpace):
        count = 0

        def _maybe_fail(self) -> None:
            type(self).count += 1
            if type(self).count > calls:
                raise SensorFailure(f"{method} failed on call {type(self).count}")

    def wrapped(self, *args):
        self._maybe_fail()
        return getattr(DiskFleetCSpace, method)(self, *args)

    setattr(Failing, method, wrapped)
    return Failing


@pytest.mark.parametrize(
    ("planner", "method"),
    [
        ("prm", "is_valid"),
        ("rrtconnect", "is_motion_valid"),
        ("prmstar", "is_motion_valid"),
        ("lazyprmstar", "sample_free"),
        ("lazyprmstar", "is_motion_valid"),
    ],
)
def test_errors_inside_callbacks_reach_the_caller(monkeypatch, big_circle: Scenario, planner: str, method: str) -> None:
    failing = _failing_after(method, calls=5)
    monkeypatch.setattr(sys.modules["motionlab.scenarios.problems.plan"], "cspace_for", failing)
    with pytest.raises(SensorFailure, match=f"{method} failed on call 6"):
        plan(big_circle, planner, time_limit=5.0)


def _run(code: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=REPO_ROOT)


def test_importing_and_planning_exits_cleanly() -> None:
    """ompl 1.7.0 double-frees at exit unless its dll_loader is disabled (exit code 139)."""
    completed = _run(
        "from motionlab import plan\n"
        "from motionlab.scenarios.disks.builtin import builtin_scenario\n"
        "r = plan(builtin_scenario('empty'), 'rrtconnect', 5.0, seed=1)\n"
        "assert r.solved\n"
    )
    assert completed.returncode == 0, completed.stderr


PATH_DIGEST = (
    "import hashlib, sys\n"
    "from motionlab import plan\n"
    "from motionlab.scenarios.disks.builtin import builtin_scenario\n"
    "r = plan(builtin_scenario(sys.argv[1]), sys.argv[2], 10.0, seed=int(sys.argv[3]))\n"
    "print(r.solved, hashlib.sha256(r.path.tobytes()).hexdigest())\n"
)


@pytest.mark.parametrize(("scenario", "planner"), [("empty", "rrt"), ("big_circle", "rrtconnect"), ("narrow_passage", "rrtconnect")])
def test_a_seeded_run_gives_the_same_path_in_every_fresh_process(scenario: str, planner: str) -> None:
    outputs = set()
    for _ in range(2):
        completed = subprocess.run(
            [sys.executable, "-c", PATH_DIGEST, scenario, planner, "42"], capture_output=True, text=True, timeout=120, cwd=REPO_ROOT
        )
        assert completed.returncode == 0, completed.stderr
        outputs.add(completed.stdout)
    assert len(outputs) == 1
    assert outputs.pop().startswith("True")


def test_a_numpy_integer_seed_gives_the_path_of_the_same_python_integer() -> None:
    digests = []
    for seed in ("42", "numpy.int64(42)"):
        code = PATH_DIGEST.replace("seed=int(sys.argv[3])", f"seed={seed}").replace("import hashlib, sys", "import hashlib, sys, numpy")
        completed = subprocess.run([sys.executable, "-c", code, "big_circle", "rrtconnect"], capture_output=True, text=True, timeout=120, cwd=REPO_ROOT)
        assert completed.returncode == 0, completed.stderr
        digests.append(completed.stdout)
    assert digests[0] == digests[1] and digests[0].startswith("True")


def test_different_seeds_give_different_paths() -> None:
    outputs = []
    for seed in (1, 2):
        completed = subprocess.run(
            [sys.executable, "-c", PATH_DIGEST, "big_circle", "rrtconnect", str(seed)], capture_output=True, text=True, timeout=120, cwd=REPO_ROOT
        )
        assert completed.returncode == 0, completed.stderr
        assert completed.stdout.startswith("True")
        outputs.append(completed.stdout)
    assert outputs[0] != outputs[1]


def test_any_second_seeded_plan_in_one_process_is_refused_rather_than_silently_different() -> None:
    """OMPL's generators move on after a plan: the same seed again would not repeat the first result."""
    completed = _run(
        "from motionlab import plan, SeedError\n"
        "from motionlab.scenarios.disks.builtin import builtin_scenario\n"
        "s = builtin_scenario('empty')\n"
        "plan(s, 'rrtconnect', 5.0, seed=1)\n"
        "for seed in (1, 2):\n"
        "    try:\n"
        "        plan(s, 'rrtconnect', 5.0, seed=seed)\n"
        "    except SeedError as e:\n"
        "        print('refused', seed, e)\n"
        "print('unseeded', plan(s, 'rrtconnect', 5.0).solved)\n"
    )
    assert completed.returncode == 0, completed.stderr
    lines = completed.stdout.splitlines()
    assert lines[0].startswith("refused 1 seed: this process already ran a plan seeded with 1")
    assert lines[1].startswith("refused 2 seed: this process already ran a plan seeded with 1")
    assert lines[2] == "unseeded True"
