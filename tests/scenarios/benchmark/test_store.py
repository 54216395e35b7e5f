"""results.jsonl / results.csv: complete rows only, reload, torn-line recovery, unreadable rows skipped and kept."""

from __future__ import annotations

import csv
import json
import logging
import math
import signal
from dataclasses import replace
from pathlib import Path

import pytest

from motionlab.geometry.errors import InputError
from motionlab.scenarios.benchmark import store as store_module
from motionlab.scenarios.benchmark.store import ResultStore, read_records
from motionlab.scenarios.benchmark.record import SCALAR_FIELDS, RunRecord


def _record(key: str, solved: bool) -> RunRecord:
    nan = math.nan
    return RunRecord(
        key=key, scenario="empty", problem="empty", config="prm", planner="prm", shortcut=False, seed=1, time_limit_s=0.5,
        solved=solved, exact=solved, verified=solved, invalid_path=False, status="Exact solution" if solved else "Timeout",
        time_to_first_solution_s=0.1 if solved else nan, total_time_s=0.1, simplify_time_s=0.0,
        first_solution_cost=2.0 if solved else nan, final_cost=2.0 if solved else nan, raw_length=2.0 if solved else nan,
        length=2.0 if solved else nan, smoothness_rad=0.5 if solved else nan, min_clearance=0.01 if solved else nan,
        waypoints=2 if solved else 0, roadmap_vertices=10, roadmap_edges=20, state_checks=30, edge_checks=40,
        sampled_states=0, optimizing=False, setup_s=0.2, params="max_nearest_neighbors=10", peak_rss_mb=100.0, run_memory_mb=1.5, worker_time_s=0.11,
        progress=((0.1, 2.0),) if solved else (), path=((0.0, 0.0), (1.0, 1.0)) if solved else (),
        scenario_json='{"name": "empty"}',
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


def test_a_graph_that_was_not_counted_round_trips_as_null(tmp_path: Path) -> None:
    store = ResultStore(tmp_path)
    store.append(replace(_record("a", True), roadmap_vertices=None, roadmap_edges=None))
    again = ResultStore(tmp_path).records["a"]
    assert again.roadmap_vertices is None and again.roadmap_edges is None
    with open(tmp_path / "results.csv", newline="") as handle:
        row = next(csv.DictReader(handle))
    assert row["roadmap_vertices"] == "" and row["roadmap_edges"] == ""


def test_a_torn_last_line_is_skipped_kept_and_ended(tmp_path: Path, caplog) -> None:
    store = ResultStore(tmp_path)
    store.append(_record("a", True))
    jsonl = tmp_path / "results.jsonl"
    whole = json.dumps(_record("b", True).to_json())
    with open(jsonl, "a") as handle:
        handle.write(whole[: len(whole) // 2])  # what a power cut mid-write could leave
    before = jsonl.read_bytes()
    with caplog.at_level(logging.WARNING):
        reopened = ResultStore(tmp_path)
    assert list(reopened.records) == ["a"]
    assert f"{jsonl}:2: skipping an unreadable row (incomplete: no line end" in caplog.text
    assert jsonl.read_bytes() == before + b"\n"  # nothing removed; the next row starts on its own line
    assert (tmp_path / "results.csv").read_text().count("\n") == 2
    reopened.append(_record("b", True))
    assert list(read_records(jsonl)) == ["a", "b"]


def _row_with(**changes: object) -> bytes:
    data = _record("x", True).to_json()
    data.update(changes)
    return json.dumps(data).encode()


@pytest.mark.parametrize(
    ("line", "reason"),
    [
        (b'{"key": "\xff\xfe"}', "not UTF-8 text (byte 9 is 0xff)"),
        (b"{not json", "not JSON (Expecting property name enclosed in double quotes at column 2)"),
        (b"[" * 100_000 + b"]" * 100_000, "nested too deeply"),
        (b"[1, 2]", "expected a JSON object, got [1, 2]"),
        (_row_with(solved="false"), "solved: expected true or false, got 'false'"),
        (_row_with(seed="1"), "seed: expected a non-negative integer, got the string '1'"),
        (_row_with(seed=True), "seed: expected a non-negative integer, got the boolean true"),
        (_row_with(length="2.0"), "length: expected a number, got the string '2.0'"),
        (_row_with(status="Solved!"), "status: expected one of Exact solution, Approximate solution, Timeout"),
        (_row_with(path=[[0.0, "1"]]), "path: expected numbers"),
        (_row_with(progress=0), r"progress: expected an array of shape (Nx2), got the number 0"),
        (_row_with(scenario_json=None), "scenario_json: expected a string, got None"),
    ],
    ids=["utf8", "json", "deep", "not-object", "solved-str", "seed-str", "seed-bool", "length-str", "status",
         "path", "progress", "scenario-json"],
)
def test_unreadable_rows_are_skipped_with_file_and_line_and_keep_their_bytes(tmp_path: Path, caplog, line: bytes, reason: str) -> None:
    jsonl = tmp_path / "results.jsonl"
    good = [json.dumps(_record(k, True).to_json()).encode() for k in ("a", "b")]
    jsonl.write_bytes(b"\n".join([good[0], line, good[1]]) + b"\n")
    before = jsonl.read_bytes()
    with caplog.at_level(logging.WARNING):
        store = ResultStore(tmp_path)
    assert list(store.records) == ["a", "b"]
    assert f"{jsonl}:2: skipping an unreadable row ({reason}" in caplog.text
    store.append(_record("c", True))
    assert jsonl.read_bytes().startswith(before)  # the bad row's bytes are still there
    assert list(ResultStore(tmp_path).records) == ["a", "b", "c"]


def test_a_results_file_that_is_not_a_regular_file_is_refused(tmp_path: Path) -> None:
    (tmp_path / "results.jsonl").mkdir()
    with pytest.raises(ValueError, match="results.jsonl: is a directory, expected a results file"):
        ResultStore(tmp_path)


def test_rows_written_before_the_version_was_recorded_still_read(tmp_path: Path) -> None:
    old = _record("a", True).to_json()
    del old["motionlab_version"]
    (tmp_path / "results.jsonl").write_text(json.dumps(old) + "\n")
    assert ResultStore(tmp_path).records["a"].motionlab_version == ""
    assert "motionlab_version" in SCALAR_FIELDS  # and every new row has the column


def test_rows_written_before_the_problem_column_read_with_the_name_their_scenario_records(tmp_path: Path, caplog) -> None:
    old = {**_record("a", True).to_json(), "scenario": "crossing-circle", "scenario_json": '{"name": "crossing-circle@26"}'}
    del old["problem"]
    nameless = {**old, "key": "b", "scenario_json": "{}"}
    (tmp_path / "results.jsonl").write_text(json.dumps(old) + "\n" + json.dumps(nameless) + "\n")
    with caplog.at_level(logging.WARNING):
        store = ResultStore(tmp_path)
    assert list(store.records) == ["a"] and store.records["a"].problem == "crossing-circle@26"
    assert "results.jsonl:2: skipping an unreadable row (problem: missing, and scenario_json: expected a scenario" in caplog.text
    with open(tmp_path / "results.csv", newline="") as handle:
        assert [row["problem"] for row in csv.DictReader(handle)] == ["crossing-circle@26"]  # the rewritten CSV has the column


def test_duplicate_keys_keep_the_first_row(tmp_path: Path) -> None:
    store = ResultStore(tmp_path)
    store.append(_record("a", True))
    store.append(replace(_record("a", False)))
    assert read_records(tmp_path / "results.jsonl")["a"].solved


def test_ctrl_c_between_the_two_writes_waits_until_both_rows_are_written(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    store = ResultStore(tmp_path)
    real_append, handler = store_module._append, signal.getsignal(signal.SIGINT)

    def append_then_ctrl_c(path: Path, text: str) -> None:  # the key press lands right after the jsonl write
        real_append(path, text)
        if path.name == "results.jsonl":
            signal.raise_signal(signal.SIGINT)

    monkeypatch.setattr(store_module, "_append", append_then_ctrl_c)
    with pytest.raises(KeyboardInterrupt):
        store.append(_record("a", True))
    assert list(store.records) == ["a"]
    with open(tmp_path / "results.csv", newline="") as handle:
        assert [row["key"] for row in csv.DictReader(handle)] == ["a"]
    assert list(read_records(tmp_path / "results.jsonl")) == ["a"]
    assert signal.getsignal(signal.SIGINT) is handler  # put back


def test_read_records_takes_a_string_path_and_names_a_path_of_another_type(tmp_path: Path) -> None:
    # AttributeError: 'str' object has no attribute 'exists'
    store = ResultStore(tmp_path)
    store.append(_record("a", True))
    assert list(read_records(str(tmp_path / "results.jsonl"))) == ["a"]
    assert read_records(str(tmp_path / "missing.jsonl")) == {}
    with pytest.raises(InputError, match=r"^path: expected the path of a results file, got None$"):
        read_records(None)  # type: ignore[arg-type]
