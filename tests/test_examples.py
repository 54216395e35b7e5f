"""The scripts in examples/: each runs as a user would run it, from outside the repository, and prints a verified result.

Every example exits non-zero when its plan is not solved (verified exactly), and the
tests also read what it printed: solved and verified paths with a positive length,
and the facts the example is about (identical seeded paths, records read back).
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import REPO_ROOT

EXAMPLES = REPO_ROOT / "examples"
TIMEOUT_S = 300

SOLVED = r"solved: True\s+verified: True\s+length: (\d+\.\d+)"
EXPECTED: dict[str, list[str]] = {
    "01_plan_builtin_scenario.py": [r"planner: rrtconnect\s+scenario: narrow_passage", r"solved: True\s+verified: True\s+exact: True",
                                    r"path: \d+ waypoints of dimension 8", r"length: (\d+\.\d+) \(before shortcut"],
    "02_own_cspace_ompl.py": [rf"rrtconnect: {SOLVED}\s+dense check: True", rf"RRTstar: {SOLVED}\s+dense check: True",
                              rf"KPIECE1: {SOLVED}\s+dense check: True"],
    "03_python_planner.py": [rf"tiny_rrt: {SOLVED}\s+edge checks: [1-9]", rf"short_rrt: {SOLVED}.*'range': '0.2'"],
    "04_klampt_cspace_into_motionlab.py": [rf"{SOLVED}\s+waypoints: \d+\s+dense feasible: True"],
    "05_motionlab_scenario_into_klampt.py": [r"MotionPlan rrt: waypoints: [1-9]\d*\s+exact edge check: True\s+edge checks: [1-9]",
                                             rf"klampt:prm: {SOLVED}"],
    "06_benchmark_and_read_back.py": [r"prm: 2/2 solved", r"rrtconnect: 2/2 solved", rf"rrtconnect seed 2: {SOLVED}",
                                      r"records read back: 4\s+report: report.md"],
    "07_reproducible_seeds.py": [r"seed 1 twice gives the identical path: True", r"second seeded plan in one process: SeedError"],
}
"""Each example and what its output must contain (regular expressions; a group is a path length, which must be > 0)."""


def run_example(name: str, cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, str(EXAMPLES / name), *args], capture_output=True, text=True, timeout=TIMEOUT_S, cwd=cwd)


def test_every_example_is_tested_and_short() -> None:
    scripts = sorted(path.name for path in EXAMPLES.glob("*.py"))
    assert scripts == sorted(EXPECTED)
    for name in scripts:
        text = (EXAMPLES / name).read_text()
        assert len(text.splitlines()) <= 60, f"{name} is longer than a short example (60 lines)"
        assert text.startswith('"""'), f"{name} does not start by saying what it shows"


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_example_runs_and_prints_a_verified_result(name: str, tmp_path: Path) -> None:
    args = (str(tmp_path / "bench"),) if name.startswith("06_") else ()
    completed = run_example(name, tmp_path, *args)
    assert completed.returncode == 0, f"{name} exited {completed.returncode}\n{completed.stdout}\n{completed.stderr}"
    for pattern in EXPECTED[name]:
        match = re.search(pattern, completed.stdout)
        assert match, f"{name}: no {pattern!r} in its output:\n{completed.stdout}"
        assert all(float(length) > 0.0 for length in match.groups())
    written = sorted(path.name for path in tmp_path.iterdir())
    assert written == (["bench"] if args else []), f"{name} wrote outside the directory it was given: {written}"
    if args:
        check_benchmark_output(tmp_path / "bench", completed.stdout)


def check_benchmark_output(out: Path, stdout: str) -> None:
    """The benchmark example's files are in ``out``, and what it printed is what its results.jsonl holds."""
    from motionlab import read_records

    assert {"results.jsonl", "results.csv", "report.md"} <= {path.name for path in out.iterdir()}
    records = read_records(out / "results.jsonl")
    assert sorted((r.config, r.seed) for r in records.values()) == [("prm", 1), ("prm", 2), ("rrtconnect", 1), ("rrtconnect", 2)]
    printed = {(m[0], int(m[1])): float(m[2]) for m in re.findall(r"(\w+) seed (\d+): solved: True\s+verified: True\s+length: (\d+\.\d+)", stdout)}
    assert printed == pytest.approx({(r.config, r.seed): r.length for r in records.values()}, abs=1e-3)
