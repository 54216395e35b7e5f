"""results.jsonl / results.csv: complete rows only, reload, torn-line recovery."""

from __future__ import annotations

import csv
import json
import math
from dataclasses import replace
from pathlib import Path

from motionlab.scenarios.benchmark.store import ResultStore, read_records
from motionlab.scenarios.benchmark.record import SCALAR_FIELDS, RunRecord


def _record(key: str, solved: bool) -> RunRecord:
    nan = math.nan
    return RunRecord(
        key=key, scenario="empty", config="prm", planner="prm", shortcut=False, seed=1, time_limit_s=0.5,
        solved=solved, exact=solved, status="Exact solution" if solved else "Timeout",
        time_to_first_solution_s=0.1 if solved else nan, total_time_s=0.1, simplify_time_s=0.0,
        first_solution_cost=2.0 if solved else nan, final_cost=2.0 if solved else nan, raw_length=2.0 if solved else nan,
        length=2.0 if solved else nan, smoothness_rad=0.5 if solved else nan, min_clearance=0.01 if solved else nan,
        waypoints=2 if solved else 0, roadmap_vertices=10, roadmap_edges=20, state_checks=30, edge_checks=40,
        sampled_states=0, peak_rss_mb=100.0, run_memory_mb=1.5, worker_time_s=0.11,
        progress=((0.1, 2.0),) if solved else (), path=((0.0, 0.0), (1.0, 1.0)) if solved else (),
    )  # fmt: skip


def test_rows_round_trip_and_csv_matches_jsonl(tmp_path: Path) -> None:
    store = ResultStore(tmp_path)
    records = [_record("a", True), _record("b", False)]
    for record in records:
        store.append(record)
    again = ResultStore(tmp_path).records
    assert list(again) == ["a", "b"]
    assert again["a"].path == records[0].path and math.isnan(again["b"].length)
    with open(tmp_path / "results.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert tuple(rows[0]) == SCALAR_FIELDS
    assert [r["key"] for r in rows] == ["a", "b"]
    assert rows[1]["length"] == "" and float(rows[0]["length"]) == 2.0


def test_torn_last_line_is_dropped_and_files_rewritten(tmp_path: Path) -> None:
    store = ResultStore(tmp_path)
    store.append(_record("a", True))
    jsonl = tmp_path / "results.jsonl"
    whole = json.dumps(_record("b", True).to_json())
    with open(jsonl, "a") as handle:
        handle.write(whole[: len(whole) // 2])  # what a power cut mid-write could leave
    reopened = ResultStore(tmp_path)
    assert list(reopened.records) == ["a"]
    assert jsonl.read_text().count("\n") == 1 and jsonl.read_text().endswith("\n")
    assert (tmp_path / "results.csv").read_text().count("\n") == 2
    reopened.append(_record("b", True))
    assert list(read_records(jsonl)) == ["a", "b"]


def test_duplicate_keys_keep_the_first_row(tmp_path: Path) -> None:
    store = ResultStore(tmp_path)
    store.append(_record("a", True))
    store.append(replace(_record("a", False)))
    assert read_records(tmp_path / "results.jsonl")["a"].solved
