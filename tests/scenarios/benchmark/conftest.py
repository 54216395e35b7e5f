"""A tiny real benchmark (feasible ``empty`` + infeasible ``barrier``) shared by the output tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from motionlab.scenarios.benchmark.store import read_records
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.cli import main

SCENARIOS = ("empty", "barrier")
PLANNERS = ("rrtconnect", "prmstar+shortcut")
SEEDS = 2
TIME = 0.2


@pytest.fixture(scope="session")
def bench_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("bench")
    argv = ["bench", "--scenarios", *SCENARIOS, "--planners", *PLANNERS, "--seeds", str(SEEDS), "--time", str(TIME)]
    assert main([*argv, "--jobs", "2", "--out", str(out), "--quiet"]) == 0
    return out


@pytest.fixture(scope="session")
def bench_records(bench_dir: Path) -> list[RunRecord]:
    return list(read_records(bench_dir / "results.jsonl").values())
