"""run_benchmark: the benchmark as one library call, with the results read back."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from motionlab import builtin_scenario, read_records, run_benchmark
from motionlab.geometry.errors import InputError


def test_run_benchmark_writes_the_outputs_and_the_rows_read_back(tmp_path: Path) -> None:
    records, summaries, report = run_benchmark([builtin_scenario("empty")], ["rrtconnect"], seeds=2, time_limit=1.0, out=tmp_path)
    assert len(records) == 2 and all(r.solved for r in records)
    assert report == tmp_path / "report.md" and report.exists()
    assert [s.config for s in summaries] == ["rrtconnect"]
    assert sorted(read_records(tmp_path / "results.jsonl")) == sorted(r.key for r in records)


def test_two_problems_under_one_name_are_refused_before_any_run(tmp_path: Path) -> None:
    empty, barrier = builtin_scenario("empty"), builtin_scenario("barrier")
    impostor = replace(barrier, name=empty.name)  # a different problem: the barrier's wall, the empty name
    with pytest.raises(InputError, match=r"^--scenarios: two different problems are both named 'empty'; give each its own name$"):
        run_benchmark([empty, impostor], ["rrtconnect"], seeds=1, time_limit=0.2, out=tmp_path)
    assert not (tmp_path / "results.jsonl").exists() or not read_records(tmp_path / "results.jsonl")
    records, _, _ = run_benchmark([empty, empty], ["rrtconnect"], seeds=1, time_limit=0.2, out=tmp_path)  # the same one twice is one
    assert len(records) == 1


def test_a_scenario_changed_since_the_results_in_out_is_refused(tmp_path: Path) -> None:
    empty = builtin_scenario("empty")
    run_benchmark([empty], ["rrtconnect"], seeds=1, time_limit=0.2, out=tmp_path)
    edited = replace(builtin_scenario("barrier"), name=empty.name)
    with pytest.raises(InputError, match=r"^--out: it holds results of a different problem also named 'empty'"):
        run_benchmark([edited], ["rrtconnect"], seeds=1, time_limit=0.2, out=tmp_path)
    assert len(read_records(tmp_path / "results.jsonl")) == 1
