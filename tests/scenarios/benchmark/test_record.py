"""``run_record``: a path that fails the exact check is an ``invalid_path`` failure, never a success; a run that overran is one too.

The run is real: OMPL with discrete edge checks at a coarse resolution on the
infeasible ``barrier`` scenario, where the planner's path goes through the
wall (the adversarial case of issue 15). The oracle is the C-space's exact
continuous motion check, applied here segment by segment.
"""

from __future__ import annotations

import json
import subprocess
import sys

import sqlite3
from dataclasses import replace
from typing import Any

import numpy as np
import pytest

import motionlab
from motionlab.scenarios.benchmark.arena_db import write_database
from motionlab.scenarios.benchmark.experiments import group_experiments
from motionlab.scenarios.benchmark.record import SCALAR_FIELDS, RunRecord, overran_record
from motionlab.scenarios.benchmark.report import ReportInputs, console_table, write_report
from motionlab.scenarios.benchmark.runs import PlannerConfig, RunSpec
from motionlab.scenarios.benchmark.stats import summarize
from motionlab.scenarios.benchmark.store import ResultStore, read_records
from motionlab.scenarios.disks.builtin import builtin_scenario
from motionlab.scenarios.problems.json_format import scenario_to_json
from motionlab.scenarios.problems.robot_kinds import cspace_for
from tests.conftest import REPO_ROOT

DISCRETE_RUN = """
import json, sys
from motionlab.planning.ompl.options import PlanOptions
from motionlab.scenarios.benchmark.record import run_record
from motionlab.scenarios.benchmark.runs import RunSpec, PlannerConfig
from motionlab.scenarios.disks.builtin import builtin_scenario
from motionlab.scenarios.problems.json_format import scenario_to_json
from motionlab.scenarios.problems.plan import plan
scenario = builtin_scenario("barrier")
spec = RunSpec("barrier", scenario_to_json(scenario), PlannerConfig("rrtconnect"), 1, 2.0)
result = plan(scenario, "rrtconnect", 2.0, 1, options=PlanOptions(motion_check="discrete", resolution=0.3))
path = result.path if len(result.path) else getattr(result, "unverified_path")
json.dump({"record": run_record(spec, result, 1.0, 1.0, 1.0).to_json(), "returned": path.tolist()}, sys.stdout)
"""


@pytest.fixture(scope="module")
def discrete_run() -> dict[str, Any]:
    done = subprocess.run([sys.executable, "-c", DISCRETE_RUN], capture_output=True, text=True, timeout=300, cwd=REPO_ROOT)
    assert done.returncode == 0, done.stderr
    output: dict[str, Any] = json.loads(done.stdout)
    return output


def test_a_colliding_path_is_recorded_as_an_invalid_path_failure(tmp_path, discrete_run: dict[str, Any]) -> None:
    output = discrete_run
    returned = np.array(output["returned"])
    cspace = cspace_for(builtin_scenario("barrier"))
    assert not all(cspace.is_motion_valid(a, b) for a, b in zip(returned[:-1], returned[1:]))  # the oracle: it collides
    record = RunRecord.from_json(output["record"])
    assert record.invalid_path and not record.solved and not record.verified
    assert record.motionlab_version == motionlab.__version__  # a saved row says what produced it
    [summary] = summarize([record])
    assert summary.successes == 0 and summary.invalid_paths == 1
    report = write_report([summary], ReportInputs(command="test"), tmp_path / "report.md").read_text()
    assert "Invalid paths: 1 runs returned a path that fails the exact continuous check; they count as failures." in report


def test_an_invalid_path_keeps_the_planners_exact_claim_and_its_own_key_in_every_output(tmp_path, discrete_run: dict[str, Any]) -> None:
    """Its status was "Approximate solution", though the planner returned the path as reaching the goal;
    and the tables printed the failure without saying which configuration's paths failed the check."""
    returned = np.array(discrete_run["returned"])
    barrier = builtin_scenario("barrier")
    np.testing.assert_allclose(returned[[0, -1]], [barrier.start, barrier.goal], atol=1e-9)  # the oracle: start to goal, an exact claim
    record = RunRecord.from_json(discrete_run["record"])
    assert record.status == "Exact solution" and not record.solved
    database = write_database(group_experiments([record]), tmp_path / "benchmark.db")
    with sqlite3.connect(database) as conn:
        row = conn.execute(
            "SELECT enums.description, runs.solved, runs.invalid_path, runs.approximate_solution FROM runs "
            "JOIN enums ON enums.name = 'status' AND enums.value = runs.status"
        ).fetchone()
    assert row == ("Exact solution", 0, 1, 0)
    [summary] = summarize([record])
    header, line = console_table([summary]).splitlines()
    start = header.index("invalid")  # the printed table's columns are left-aligned under their headers
    assert line[start:].split("  ")[0] == "1"
    report = write_report([summary], ReportInputs(command="test", infeasible=frozenset({"barrier"})), tmp_path / "report.md").read_text()
    assert "| barrier | rrtconnect | 1 | 0% [0-79] | 1 |" in report
    assert "Infeasible by construction: barrier (0 runs returned a verified path; expected 0)." in report



def _overran() -> tuple[RunSpec, RunRecord]:
    spec = RunSpec("barrier", scenario_to_json(builtin_scenario("barrier")), PlannerConfig("rrtconnect"), 3, 0.5)
    return spec, overran_record(spec, 61.0)


def test_a_run_that_overran_is_a_failure_with_its_own_key_in_every_output(tmp_path) -> None:
    """A planning process killed at its deadline (killed for real in test_dask_failures) took its measurements with it."""
    spec, record = _overran()
    assert record.overran and not record.solved and record.status == "Crash" and record.key == spec.key
    assert record.total_time_s == record.worker_time_s == 61.0 and np.isnan(record.time_to_first_solution_s)
    assert record.state_checks is None and record.path == () and np.isnan(record.peak_rss_mb)
    ResultStore(tmp_path).append(record)
    assert read_records(tmp_path / "results.jsonl")[spec.key].to_json() == record.to_json()
    header, row = (tmp_path / "results.csv").read_text().splitlines()
    assert dict(zip(header.split(","), row.split(",")))["overran"] == "True" and "overran" in SCALAR_FIELDS
    [summary] = summarize([record])
    assert summary.successes == 0 and summary.overran == 1 and summary.invalid_paths == 0
    assert np.isnan(summary.peak_memory_mb)
    report = write_report([summary], ReportInputs(command="test"), tmp_path / "report.md").read_text()
    assert "Overran: 1 run was still busy at the deadline (twice the budget plus an allowance) and killed; they count as failures" in report
    assert "| barrier | rrtconnect | 1 | 0% [0-79] | 0 | - | - | - | - | - |" in report
    database = write_database(group_experiments([record]), tmp_path / "benchmark.db")
    with sqlite3.connect(database) as conn:
        row = conn.execute(
            "SELECT enums.description, runs.solved, runs.time FROM runs JOIN enums ON enums.name = 'status' AND enums.value = runs.status"
        ).fetchone()
    assert row == ("Crash", 0, 61.0)


def test_rows_written_before_overran_existed_are_read_as_not_overran() -> None:
    _, record = _overran()
    older = {name: value for name, value in record.to_json().items() if name != "overran"}
    assert RunRecord.from_json(older).overran is False


def test_a_run_that_overran_joins_its_configurations_block_in_the_arena_outputs(discrete_run: dict[str, Any]) -> None:
    """It recorded no parameters: it must not start a block of its own, nor hide the block's progress."""
    measured = replace(RunRecord.from_json(discrete_run["record"]), optimizing=True, progress=((0.1, 5.0), (0.2, 4.0)))
    spec = RunSpec("barrier", scenario_to_json(builtin_scenario("barrier")), PlannerConfig("rrtconnect"), 3, 2.0)
    hung = overran_record(spec, 64.0)
    [experiment] = group_experiments([hung, measured])  # the run that overran first, as a sweep may return it
    [block] = experiment.planners
    assert dict(block.settings)["planner"] == "rrtconnect" and len(block.settings) > 3  # the measured run's parameters
    assert len(block.runs) == 2 and block.progress == (measured.progress, ())
    [alone] = group_experiments([hung])[0].planners
    assert alone.progress is None and [name for name, _ in alone.settings] == ["planner", "shortcut", "time_limit"]
