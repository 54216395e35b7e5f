"""The files of a real tiny benchmark: Planner Arena database, OMPL logs, report, plots, viewer pages."""

from __future__ import annotations

import dataclasses
import math
import sqlite3
from pathlib import Path

import numpy as np
import pytest
from plannerarena.database import load_database

from motionlab import builtin_scenario, run_benchmark
from motionlab.geometry.errors import InputError
from motionlab.scenarios.benchmark.experiments import PLANNER_STATUSES, RUN_PROPERTIES
from motionlab.scenarios.benchmark.file_names import file_stem
from motionlab.scenarios.benchmark.plots import cost_quartiles, success_labels
from motionlab.scenarios.benchmark.record import RunRecord
from tests.scenarios.benchmark.test_comparison import _summary

from .conftest import PLANNERS, SCENARIOS, SEEDS

RUNS = len(SCENARIOS) * len(PLANNERS) * SEEDS


def test_plannerarena_loads_the_database(bench_dir: Path) -> None:
    data = load_database(bench_dir / "benchmark.db")
    assert data["runs"].height == RUNS
    assert sorted(data["planner_configs"]["planner"].cast(str).to_list()) == sorted(PLANNERS)
    assert data["problem_names"] == list(SCENARIOS)
    assert {"time", "solved", "solution length", "status"} <= set(data["attributes"])
    runs = data["runs"]
    for scenario in SCENARIOS:
        for planner in PLANNERS:
            rows = runs.filter((runs["experiment"] == scenario) & (runs["planner"].cast(str) == planner))
            assert rows.height == SEEDS
    assert runs.filter(runs["experiment"] == "barrier")["solved"].sum() == 0


def test_progress_rows_only_for_optimizing_planners(bench_dir: Path, bench_records: list[RunRecord]) -> None:
    with sqlite3.connect(bench_dir / "benchmark.db") as conn:
        planners = {
            name for (name,) in conn.execute(
                "SELECT DISTINCT plannerConfigs.name FROM progress JOIN runs ON runs.id = progress.runid "
                "JOIN plannerConfigs ON plannerConfigs.id = runs.plannerid"
            )
        }  # fmt: skip
        count = conn.execute("SELECT COUNT(*) FROM progress").fetchone()[0]
        statuses = conn.execute("SELECT description FROM enums WHERE name = 'status' ORDER BY value").fetchall()
    assert planners == {"geometric_prmstar+shortcut"}
    assert count == sum(len(r.progress) for r in bench_records if r.planner == "prmstar")
    assert tuple(s for (s,) in statuses) == PLANNER_STATUSES


def _parse_log(text: str) -> dict[str, list[dict[str, str]]]:
    """A reader following OMPL's documented log grammar (EBNF), independent of the writer."""
    lines = iter(text.splitlines())
    assert next(lines).startswith("OMPL version ")
    assert next(lines).startswith("Experiment ")
    assert next(lines).startswith("Running on ") and next(lines).startswith("Starting at ")
    for _ in range(2):  # setup and cpuinfo
        assert next(lines) == "<<<|"
        while next(lines) != "|>>>":
            pass
    for suffix in ("is the random seed", "seconds per run", "MB per run", "runs per planner", "seconds spent to collect the data"):
        assert next(lines).endswith(suffix)
    enums = int(next(lines).split()[0])
    for _ in range(enums):
        next(lines)
    planners: dict[str, list[dict[str, str]]] = {}
    for _ in range(int(next(lines).split()[0])):
        name = next(lines)
        for _ in range(int(next(lines).split()[0])):
            assert " = " in next(lines)
        props = [" ".join(next(lines).split()[:-1]) for _ in range(int(next(lines).split()[0]))]
        runs = []
        for _ in range(int(next(lines).split()[0])):
            values = next(lines).split("; ")[:-1]
            assert len(values) == len(props)
            runs.append(dict(zip(props, values)))
        line = next(lines)
        if line != ".":
            assert line.endswith("progress properties for each run")
            for _ in range(int(line.split()[0])):
                next(lines)
            for _ in range(int(next(lines).split()[0])):
                for sample in next(lines).split(";")[:-1]:
                    assert len(sample.split(",")[:-1]) == 2
            assert next(lines) == "."
        planners[name] = runs
    return planners


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_ompl_logs_follow_the_documented_grammar(bench_dir: Path, bench_records: list[RunRecord], scenario: str) -> None:
    planners = _parse_log((bench_dir / "logs" / f"{scenario}.log").read_text())
    assert sorted(planners) == sorted(f"geometric_{p}" for p in PLANNERS)
    for name, runs in planners.items():
        mine = sorted((r for r in bench_records if r.scenario == scenario and f"geometric_{r.config}" == name), key=lambda r: r.seed)
        assert [int(run["seed"]) for run in runs] == [r.seed for r in mine]
        assert [bool(int(run["solved"])) for run in runs] == [r.solved for r in mine]
        assert [float(run["time"]) for run in runs] == [r.total_time_s for r in mine]
    assert len(RUN_PROPERTIES) == len(next(iter(planners.values()))[0])


def test_infeasible_scenario_has_no_success_and_no_path(bench_records: list[RunRecord]) -> None:
    rows = [r for r in bench_records if r.scenario == "barrier"]
    assert len(rows) == len(PLANNERS) * SEEDS
    assert all(not r.solved and r.path == () and r.status == "Timeout" and math.isnan(r.length) for r in rows)


def test_feasible_paths_start_and_end_at_the_scenario(bench_records: list[RunRecord]) -> None:
    from motionlab.scenarios.disks.builtin import builtin_scenario

    empty = builtin_scenario("empty")
    for record in (r for r in bench_records if r.scenario == "empty"):
        assert record.solved and record.exact
        assert record.path[0] == pytest.approx(tuple(empty.start)) and record.path[-1] == pytest.approx(tuple(empty.goal))


def test_report_plots_and_viewer_pages(bench_dir: Path) -> None:
    report = (bench_dir / "report.md").read_text()
    assert "| empty | rrtconnect | 2 | 100% [34-100]" in report
    assert "| barrier | prmstar+shortcut | 2 | 0% [0-66]" in report
    assert "Wilson" in report and "## Metrics" in report
    for png in ("success.png", "time.png", "length.png", "cost_over_time.png"):
        assert (bench_dir / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"]({png})" in report
    assert (bench_dir / "best_empty.html").exists() and not (bench_dir / "best_barrier.html").exists()
    assert "best_empty.html" in report


def test_the_cost_curves_reach_a_full_budget_prmstars_only_sample(bench_records: list[RunRecord]) -> None:
    """PRM* that spends its budget knows its cost only as its solve ends, just past the budget: the curve must get there."""
    rows = [r for r in bench_records if r.optimizing and r.scenario == "empty" and r.solved]
    assert rows and all(len(r.progress) == 1 for r in rows)
    sampled = [r.progress[0][0] for r in rows]
    grid, quartiles = cost_quartiles(rows)
    assert grid[-1] == max(*sampled, *(r.time_limit_s for r in rows))
    assert list(quartiles) == ["prmstar+shortcut"]
    median = quartiles["prmstar+shortcut"][1]
    assert median[-1] in {r.progress[0][1] for r in rows} and np.isnan(median[grid < min(sampled)]).all()


def test_cost_curves_of_no_runs_are_refused() -> None:
    with pytest.raises(InputError, match="^rows: expected at least one run record, got none$"):
        cost_quartiles([])


def test_report_comparison_is_the_one_derived_from_its_table(bench_dir: Path, bench_records: list[RunRecord]) -> None:
    from motionlab.scenarios.benchmark.comparison import comparison_section
    from motionlab.scenarios.benchmark.stats import summarize

    report = (bench_dir / "report.md").read_text()
    section = comparison_section(summarize(bench_records))
    assert section in report and report.index("## Summary") < report.index("## Comparison") < report.index("## Metrics")
    assert "### barrier\n\n- No configuration found a path" in section


@pytest.mark.parametrize("name", ["../../escaped", "/tmp/absolute", ".."])
def test_a_scenario_name_that_reads_as_a_path_writes_inside_out(tmp_path: Path, name: str) -> None:
    # the OMPL log and viewer page file names come from the scenario's name
    scenario = dataclasses.replace(builtin_scenario("empty"), name=name)
    out = tmp_path / "deep" / "out"
    run_benchmark([scenario], ["rrtconnect"], seeds=1, time_limit=0.5, out=out)
    written = [p for p in tmp_path.rglob("*") if p.is_file()]
    assert written and all(out in p.parents for p in written)
    assert (out / "logs" / f"{file_stem(name)}.log").is_file() and file_stem(name) not in ("", ".", "..")


def test_the_success_panel_names_each_run_count_when_they_differ() -> None:
    """The title gave the first configuration's count for all of them (e.g. 10 for a config run 50 times)."""
    same = [_summary("prm", 9, 10), _summary("rrt", 10, 10)]
    assert success_labels("s", same) == ("s (n = 10)", ["prm", "rrt"])
    mixed = [_summary("prm", 9, 10), _summary("rrt", 40, 50)]
    assert success_labels("s", mixed) == ("s", ["prm (n = 10)", "rrt (n = 50)"])


def test_summaries_are_grouped_by_scenario_whatever_order_the_runs_finished_in(bench_records: list[RunRecord]) -> None:
    from motionlab.scenarios.benchmark.stats import summarize

    # Parallel workers finish out of order: a run of the second scenario lands between two of the first's configs.
    by_scenario = {s: [r for r in bench_records if r.scenario == s] for s in SCENARIOS}
    first, second = by_scenario[SCENARIOS[0]], by_scenario[SCENARIOS[1]]
    late_config = [r for r in first if r.config == PLANNERS[1]]
    interleaved = [r for r in first if r.config == PLANNERS[0]] + second[:1] + late_config + second[1:]
    order = [(s.scenario, s.config) for s in summarize(interleaved)]
    assert order == [(scenario, planner) for scenario in SCENARIOS for planner in PLANNERS]
