"""bench_budget: its arguments are checked before any plan runs, and a configuration OMPL refuses is an error, not a traceback."""

from __future__ import annotations

import pytest

from motionlab.scenarios.disks import bench_budget


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--configs", "NoSuchPlanner"], "unknown planner 'NoSuchPlanner'"),
        (["--configs", "rrt/sideways"], "--configs: expected NAME[+shortcut][/discrete], got 'rrt/sideways'"),
        (["--problems", "0"], "--problems: expected a positive whole number of problems per family, got 0"),
        (["--problems", "101"], "--problems: expected at most 100 (the tuning seeds), got 101"),
        (["--budgets", "-1"], "--budgets"),
        (["--packed", "0"], "--packed: expected a positive whole number of disks, got 0"),
        (["--packed", "1000"], "expected at most 100 disks"),
        (["--budgets", "3600", "--problems", "3"], "--problems: 48 runs"),  # 48 runs of an hour: over the work limit without --force
        (["--budgets", "4000"], "--budgets: 48 runs (problems x configs x budgets) of 4000 s"),  # one run alone is over it
    ],
)
def test_bad_arguments_exit_2_before_any_plan(argv: list[str], message: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        bench_budget.main(argv)
    assert stop.value.code == 2
    out, err = capsys.readouterr()
    assert message in err and "| config |" not in out  # refused before the table starts


def test_a_configuration_ompl_refuses_on_the_space_exits_2_naming_it_before_the_table(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        bench_budget.main(["--configs", "rrt", "KPIECE1", "--budgets", "0.05", "--problems", "1"])
    assert stop.value.code == 2
    out, err = capsys.readouterr()
    assert "KPIECE1 cannot plan in this C-space" in err and out == ""  # no half table on stdout


def test_a_run_prints_one_row_per_config_and_budget(capsys: pytest.CaptureFixture[str]) -> None:
    assert bench_budget.main(["--configs", "rrt", "--budgets", "0.05", "--problems", "1"]) == 0
    rows = [line for line in capsys.readouterr().out.splitlines() if line.startswith("| rrt |")]
    assert len(rows) == 1 and rows[0].split("|")[3].strip() == "2"  # one problem per infeasible family
