"""run_benchmark: the benchmark as one library call, with the results read back."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from motionlab import builtin_scenario, read_records, run_benchmark
from motionlab.geometry.errors import InputError
from motionlab.scenarios.benchmark.api import run_specs
from motionlab.scenarios.benchmark.directory_lock import locked_directory


def test_run_benchmark_writes_the_outputs_and_the_rows_read_back(tmp_path: Path) -> None:
    records, summaries, report = run_benchmark([builtin_scenario("empty")], ["rrtconnect"], seeds=2, time_limit=1.0, out=tmp_path)
    assert len(records) == 2 and all(r.solved for r in records)
    assert report == tmp_path / "report.md" and report.exists()
    assert [s.config for s in summaries] == ["rrtconnect"]
    assert sorted(read_records(tmp_path / "results.jsonl")) == sorted(r.key for r in records)


def test_two_problems_under_one_name_are_refused_before_any_run(tmp_path: Path) -> None:
    empty, barrier = builtin_scenario("empty"), builtin_scenario("barrier")
    impostor = replace(barrier, name=empty.name)  # a different problem: the barrier's wall, the empty name
    with pytest.raises(InputError, match=r"^scenarios: two different problems are both named 'empty'; give each its own name$"):
        run_benchmark([empty, impostor], ["rrtconnect"], seeds=1, time_limit=0.2, out=tmp_path)
    assert not (tmp_path / "results.jsonl").exists() or not read_records(tmp_path / "results.jsonl")
    records, _, _ = run_benchmark([empty, empty], ["rrtconnect"], seeds=1, time_limit=0.2, out=tmp_path)  # the same one twice is one
    assert len(records) == 1


def test_a_scenario_changed_since_the_results_in_out_is_refused(tmp_path: Path) -> None:
    empty = builtin_scenario("empty")
    run_benchmark([empty], ["rrtconnect"], seeds=1, time_limit=0.2, out=tmp_path)
    edited = replace(builtin_scenario("barrier"), name=empty.name)
    with pytest.raises(InputError, match=r"^out: it holds results of a different problem also named 'empty'.*; use another output directory"):
        run_benchmark([edited], ["rrtconnect"], seeds=1, time_limit=0.2, out=tmp_path)
    assert len(read_records(tmp_path / "results.jsonl")) == 1


def test_every_error_about_the_output_directory_names_the_library_parameter(tmp_path: Path) -> None:
    """run_benchmark's caller passed ``out=``, ``time_limit=`` and ``wait=``: no message names a flag it never typed."""
    empty = builtin_scenario("empty")

    def run(out: Path, budget: float = 0.2) -> None:
        run_benchmark([empty], ["rrtconnect"], seeds=1, time_limit=budget, out=out)

    (tmp_path / "file").write_text("")
    with pytest.raises(InputError, match=r"^out: cannot create .*file/sub: Not a directory$"):
        run(tmp_path / "file" / "sub")
    (tmp_path / "a" / "report.md").mkdir(parents=True)
    with pytest.raises(InputError, match=r"^out: .*report.md is a directory; expected a regular file there, or nothing$"):
        run(tmp_path / "a")
    out = tmp_path / "b"
    run(out)
    with pytest.raises(InputError, match=r"^time_limit: the output directory holds rrtconnect runs on 'empty' with a 0.2 s budget, and this sweep's is 0.3 s"):
        run(out, 0.3)
    with locked_directory(out), pytest.raises(InputError, match=r"^out: .* is in use by another motionlab bench \(PID \d+\); pass wait=True to wait"):
        run(out)
    assert len(read_records(out / "results.jsonl")) == 1


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"seeds": 0}, r"^seeds: expected a positive number of runs per planner and scenario, got 0$"),
        ({"jobs": 0}, r"^jobs: expected a positive number of worker processes, got 0$"),
        ({"time_limit": -1.0}, r"^time_limit: expected a positive number of seconds"),
    ],
)
def test_a_bad_sweep_is_refused_naming_the_library_parameter(tmp_path: Path, arguments: dict, message: str) -> None:
    """``seeds`` and ``jobs`` were named ``--seeds:`` and ``--jobs:``, flags a library caller never typed."""
    given = {"seeds": 1, "time_limit": 0.2, "jobs": 1} | arguments
    with pytest.raises(InputError, match=message):
        run_benchmark([builtin_scenario("empty")], ["rrtconnect"], out=tmp_path / "out", **given)
    assert not (tmp_path / "out" / "results.jsonl").exists()


EMPTY = builtin_scenario("empty")


@pytest.mark.parametrize(
    ("scenarios", "planners", "message"),
    [
        ([EMPTY], "rrtconnect", r"^planners: expected a list of planner configs .*, got the string 'rrtconnect'$"),  # ran as planners 'r', 'r', 't', ...
        ([EMPTY], [], r"^planners: expected at least one, got none$"),  # ZeroDivisionError in the plots after no run
        ([EMPTY], ["rrtconnect", 3], r"^planners\[1\]: expected a str, got the number 3$"),
        (EMPTY, ["rrtconnect"], r"^scenarios: expected a list of Scenario objects .*, got Scenario\("),  # TypeError: not iterable
        ([], ["rrtconnect"], r"^scenarios: expected at least one, got none$"),  # ZeroDivisionError in the plots
        (["empty"], ["rrtconnect"], r"^scenarios\[0\]: expected a Scenario, got the string 'empty'$"),  # AttributeError: no .name
    ],
)
def test_what_is_not_a_list_of_scenarios_or_configs_is_refused_before_any_run(tmp_path: Path, scenarios: object, planners: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        run_benchmark(scenarios, planners, seeds=1, time_limit=0.2, out=tmp_path / "out")  # type: ignore[arg-type]
    assert not (tmp_path / "out").exists()


def test_out_may_be_a_string_and_is_created_with_its_parents(tmp_path: Path) -> None:
    """A str raised AttributeError (no .mkdir); a number is refused naming out."""
    records, _, report = run_benchmark([builtin_scenario("empty")], ["rrtconnect"], seeds=1, time_limit=0.2, out=str(tmp_path / "a" / "b"))
    assert report == tmp_path / "a" / "b" / "report.md" and [r.key for r in records] == list(read_records(tmp_path / "a" / "b" / "results.jsonl"))
    with pytest.raises(InputError, match=r"^out: expected a directory path, got the number 3$"):
        run_benchmark([builtin_scenario("empty")], ["rrtconnect"], seeds=1, time_limit=0.2, out=3)  # type: ignore[arg-type]


def test_run_specs_refuses_an_empty_list_of_runs(tmp_path: Path) -> None:
    with pytest.raises(InputError, match=r"^specs: expected at least one run, got none$"):
        run_specs([], tmp_path)
    assert list(tmp_path.iterdir()) == []


def test_a_sweep_whose_runs_cannot_fit_in_memory_is_refused_before_they_are_built(tmp_path: Path) -> None:
    # A trillion seeds spent minutes building RunSpec objects before anything was checked.
    with pytest.raises(InputError, match=r"^seeds: 1,000,000,000,000 runs \(1,000,000,000,000 seeds x 1 planners x 1 scenarios\) of 0\.1 s needs ~.* of memory"):
        run_benchmark([EMPTY], ["rrt"], 10**12, 0.1, tmp_path / "out")
    assert not (tmp_path / "out").exists()
