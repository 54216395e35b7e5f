"""Exit statuses: bad input is one line and 2; lost runs one line and 4; a bug anywhere else keeps its traceback and exits 3."""

from __future__ import annotations

import argparse

import pytest

from motionlab.geometry.errors import InputError
from motionlab.scenarios.benchmark.errors import RunsLost
from motionlab.scenarios.cli import list_scenarios, main


def _planted(error: BaseException):
    def run(args: argparse.Namespace) -> int:
        raise error

    return run


@pytest.mark.parametrize("bug", [ZeroDivisionError("division by zero"), ValueError("a bug that happens to be a ValueError"), KeyError("k")])
def test_a_bug_in_a_command_exits_3_with_its_traceback(monkeypatch, capsys, bug: BaseException) -> None:
    monkeypatch.setattr(list_scenarios, "run", _planted(bug))
    assert main(["scenarios"]) == 3
    err = capsys.readouterr().err
    assert "Traceback (most recent call last)" in err
    assert type(bug).__name__ in err
    assert "motionlab scenarios: internal error" in err


def test_bad_input_exits_2_with_one_line(monkeypatch, capsys) -> None:
    monkeypatch.setattr(list_scenarios, "run", _planted(InputError("expected 3 numbers, got 2", file="w.toml", line=4, field="robot.start")))
    assert main(["scenarios"]) == 2
    err = capsys.readouterr().err
    assert err == "motionlab scenarios: error: w.toml:4: robot.start: expected 3 numbers, got 2\n"


def test_a_missing_file_exits_2(monkeypatch, capsys) -> None:
    monkeypatch.setattr(list_scenarios, "run", _planted(FileNotFoundError("nowhere.toml: no such scenario file")))
    assert main(["scenarios"]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_lost_runs_exit_4_with_one_line_not_as_bad_input(monkeypatch, capsys) -> None:
    lost = RunsLost("--dask: the sweep on tcp://127.0.0.1:8786 stopped: the connection to the scheduler was lost; finished runs are stored, rerun to do the rest")
    monkeypatch.setattr(list_scenarios, "run", _planted(lost))
    assert main(["scenarios"]) == 4
    assert capsys.readouterr().err == f"motionlab scenarios: error: {lost}\n"


def test_ctrl_c_exits_130(monkeypatch, capsys) -> None:
    monkeypatch.setattr(list_scenarios, "run", _planted(KeyboardInterrupt()))
    assert main(["scenarios"]) == 130
    assert "interrupted" in capsys.readouterr().err


def _unlocked_after_ctrl_c(args: argparse.Namespace) -> int:
    try:
        raise KeyboardInterrupt
    except KeyboardInterrupt:
        raise RuntimeError("release unlocked lock")  # what threading.Condition.wait raised as Ctrl-C unwound it


def test_an_error_raised_while_ctrl_c_unwinds_exits_130_not_as_a_bug(monkeypatch, capsys) -> None:
    monkeypatch.setattr(list_scenarios, "run", _unlocked_after_ctrl_c)
    assert main(["scenarios"]) == 130
    err = capsys.readouterr().err
    assert err == "motionlab scenarios: interrupted\n"  # no traceback, no "internal error"
