"""Requests too large are refused up front with one line naming the flag, the estimate and the limit.

The cases are those the adversarial pass of issue 15 found eating memory or
hanging. Each would allocate gigabytes or run for hours if it started, so a
pass here means it was refused before any work (the test process would
otherwise be killed or time out).
"""

from __future__ import annotations

import logging
from pathlib import Path

import pytest

from motionlab.scenarios.benchmark.executors import LocalPool, capped_jobs
from motionlab.scenarios.benchmark.runs import PlannerConfig, build_runs
from motionlab.scenarios.cli import main
from motionlab.scenarios.disks.builtin import builtin_scenario

CASES = [
    (["bench", "--seeds", "1000000000"], "--seeds: 20,000,000,000 runs (1,000,000,000 seeds x 4 planners x 5 scenarios) of 2 s needs"),
    (["traffic", "--n", "10000000", "--steps", "10"], "--n: 10,000,000 vehicles needs"),
    (["traffic", "--n", "100", "--steps", "100000000"], "--steps: 100,000,000 steps of 100 vehicles needs"),
    (["cobstacle", "sampled", "--counts", "1000", "1000", "1000"], "--counts: the surface of a 1,000 x 1,000 x 1,000 grid needs"),
    (["cobstacle", "pr", "--counts", "100000", "100000"], "--counts: a 100,000 x 100,000 grid needs"),
    (["cspace", "scenarios/gripper/data/gripper_empty.env", "--res", "5000"], "--res: a 5,000 x 5,000 x 5,000 grid needs"),
    (["ddrive", "--res", "0.0001"], "--res: a 50,002 x 30,002 x 8 lattice needs"),
]


@pytest.mark.parametrize(("argv", "message"), CASES, ids=[" ".join(a[:3]) for a, _ in CASES])
def test_memory_the_machine_does_not_have_is_refused_even_with_force(capsys, tmp_path: Path, argv: list[str], message: str) -> None:
    for extra in ([], ["--force"]):
        assert main([*argv, "--out", str(tmp_path / "out"), *extra]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith(f"motionlab {argv[0]}: error: {message}")
        assert "of memory" in err[0] and "--force does not lift this" in err[0]
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


WORK = [
    (["bench", "--seeds", "10000"], "--seeds: 200,000 runs (10,000 seeds x 4 planners x 5 scenarios) of 2 s is ~"),
    (["plan", "--scenario", "empty", "--time", "1e6"], "--time: a 1e+06 s planning budget is ~11.6 days"),
    (["ddrive", "--planner", "rrtconnect", "--time", "86400"], "--time: a 86400 s planning budget is ~24.0 h"),
]


@pytest.mark.parametrize(("argv", "message"), WORK, ids=[" ".join(a[:3]) for a, _ in WORK])
def test_work_over_the_limit_is_refused_and_names_force(capsys, tmp_path: Path, argv: list[str], message: str) -> None:
    assert main([*argv, "--out", str(tmp_path / "out")] if argv[0] != "plan" else argv) == 2
    [line] = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(f"motionlab {argv[0]}: error: {message}")
    assert "over the limit of 1.0 h of one core; pass --force to run it anyway" in line


def test_force_lifts_the_work_limit(cli) -> None:
    completed = cli("plan", "--scenario", "empty", "--planner", "rrtconnect", "--seed", "1", "--time", "7200", "--force")
    assert completed.returncode == 0, completed.stderr  # a feasible planner stops at its first solution


def test_jobs_are_capped_at_the_runs_to_do(capsys, caplog, tmp_path: Path) -> None:
    argv = ["bench", "--scenarios", "empty", "--planners", "rrtconnect", "--seeds", "1", "--time", "0.2", "--jobs", "64"]
    with caplog.at_level(logging.INFO, logger="motionlab"):
        assert main([*argv, "--out", str(tmp_path), "--quiet"]) == 0
    assert "--jobs 64 capped at 1, the number of runs to do" in caplog.text
    assert capped_jobs(8, 0) == 1 and capped_jobs(2, 5) == 2


def test_the_local_pool_forks_no_spare_beyond_the_queued_runs() -> None:
    specs = build_runs([builtin_scenario("empty")], [PlannerConfig("rrtconnect")], 3, 0.2)
    pool = LocalPool(8)
    try:
        spares = []
        for record in pool.run(specs):
            spares.append(pool.warm_spares)
        assert spares == [0, 0, 0]  # 3 runs were dispatched at once; nothing was left to warm up for
    finally:
        pool.close()
