"""run_benchmark: the benchmark as one library call, with the results read back."""

from __future__ import annotations

from pathlib import Path

from motionlab import builtin_scenario, read_records, run_benchmark


def test_run_benchmark_writes_the_outputs_and_the_rows_read_back(tmp_path: Path) -> None:
    records, summaries, report = run_benchmark([builtin_scenario("empty")], ["rrtconnect"], seeds=2, time_limit=1.0, out=tmp_path)
    assert len(records) == 2 and all(r.solved for r in records)
    assert report == tmp_path / "report.md" and report.exists()
    assert [s.config for s in summaries] == ["rrtconnect"]
    assert sorted(read_records(tmp_path / "results.jsonl")) == sorted(r.key for r in records)
