"""bench_families: arguments checked first, rows that name their problem, summaries per family, light workers.

Oracles: a row's ``problem`` name, resolved the way ``motionlab bench --scenarios``
resolves it, rebuilds exactly the scenario text the run recorded, and parsing it
gives the family, the seed range and the disk count the sweep asked for. The
worker test runs multiprocessing's own preparation of a worker
(``multiprocessing.spawn.prepare``) in a fresh interpreter.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import re
import shutil
import sqlite3
import subprocess
import sys
import textwrap
from collections import Counter
from dataclasses import dataclass, replace
from pathlib import Path

import pytest

from motionlab.geometry.errors import InputError
from motionlab.scenarios.benchmark.runs import parse_config, require_comparable_results
from motionlab.scenarios.benchmark.stats import summarize
from motionlab.scenarios.benchmark.store import read_records
from motionlab.scenarios.disks import bench_families
from motionlab.scenarios.disks.bench_families import family_runs
from motionlab.scenarios.disks.families import parse_family_name
from motionlab.scenarios.problems.catalog import resolve_scenario
from motionlab.scenarios.problems.json_format import scenario_to_json

FAMILIES = ("crossing-open", "crossing-corridor-infeasible")
SEEDS = (0, 1)  # --seeds tuning --first 2
DISKS = 3  # not 4, so the names carry the disk count: FAMILY:3@SEED
ARGV = ["--seeds", "tuning", "--first", "2", "--families", *FAMILIES, "--disks", str(DISKS),
        "--planners", "rrtconnect", "--time", "0.3", "--jobs", "2"]  # fmt: skip


@dataclass(frozen=True)
class Sweep:
    """A finished sweep: its --out and what it printed."""

    out: Path
    table: str


@pytest.fixture(scope="module")
def sweep(tmp_path_factory: pytest.TempPathFactory) -> Sweep:
    out = tmp_path_factory.mktemp("families") / "out"
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        assert bench_families.main([*ARGV, "--out", str(out)]) == 0
    return Sweep(out, printed.getvalue())


def _csv_rows(out: Path) -> dict[str, dict[str, str]]:
    with open(out / "results.csv", newline="") as handle:
        return {row["key"]: row for row in csv.DictReader(handle)}


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--first", "0"], "--first: expected a positive whole number of seeds, got 0"),
        (["--first", "51"], "--first: expected at most 50 evaluation seeds, got 51"),
        (["--jobs", "0"], "--jobs: expected a positive number of worker processes, got 0"),
        (["--time", "-1"], "--time: expected a positive number of seconds"),
        (["--time", "nan"], "--time: expected a positive number of seconds"),
        (["--planners", "rrt[range=-1]"], "param range: expected a number"),
        (["--disks", "13", "--first", "1"], "disks: expected at most 12"),
        (["--families", "crossing-circle", "--disks", "10", "--first", "1"], "could not place 10 disks for crossing-circle:10@1000"),
        (["--time", "60"], "--seeds: 1,750 runs (50 seeds x 7 families x 5 planners) of 60 s is ~29.2 h"),
        (["--time", "4000", "--first", "1"], "--time: 35 runs (1 seeds x 7 families x 5 planners) of 4000 s"),
    ],
)
def test_bench_families_refuses_bad_arguments_before_any_run(tmp_path, capsys, argv: list[str], message: str) -> None:
    out = tmp_path / "families"
    with pytest.raises(SystemExit) as exit_info:
        bench_families.main([*argv, "--out", str(out)])
    assert exit_info.value.code == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_the_summaries_group_each_familys_problems_under_the_family(sweep: Sweep) -> None:
    records = list(read_records(sweep.out / "results.jsonl").values())
    assert sorted(r.scenario for r in records) == ["crossing-corridor-infeasible"] * 2 + ["crossing-open"] * 2
    assert not any(r.solved for r in records if r.scenario == "crossing-corridor-infeasible")
    solved_open = sum(r.solved for r in records if r.scenario == "crossing-open")
    assert f"| crossing-open | rrtconnect | {solved_open}/2 " in sweep.table
    assert "| crossing-corridor-infeasible | rrtconnect | 0/2 (0%) | 0 | 0 | - |" in sweep.table
    report = (sweep.out / "report.md").read_text()
    assert "bench_families --seeds tuning" in report
    problems = {r.problem for r in records}
    assert len(problems) == 4  # two seeds of each family, each its own problem
    assert "4 runs: seed 1 per planner and problem (4 problems in 2 families), " in report
    assert "| crossing-open | rrtconnect | 2 |" in report and "| crossing-open:3@0 |" not in report  # one row per family


def test_the_database_gives_each_problems_run_the_parameters_its_row_records(sweep: Sweep) -> None:
    """OMPL's range follows each problem's bounds; plannerConfigs gave every run of a family the first problem's."""
    records = read_records(sweep.out / "results.jsonl").values()
    recorded = Counter((r.scenario, f"geometric_{r.config}", f"range={_param(r.params, 'range')}") for r in records)
    with sqlite3.connect(sweep.out / "benchmark.db") as conn:
        rows = conn.execute(
            "SELECT experiments.name, plannerConfigs.name, plannerConfigs.settings FROM runs "
            "JOIN plannerConfigs ON plannerConfigs.id = runs.plannerid JOIN experiments ON experiments.id = runs.experimentid"
        ).fetchall()
    stored = Counter((experiment, name, f"range={_param(settings.replace(' = ', '='), 'range')}") for experiment, name, settings in rows)
    assert stored == recorded and len({key[2] for key in recorded}) > 1  # the problems do differ


def _param(text: str, name: str) -> str:
    """The value of ``name`` in ``a=1;b=2`` (``;``-separated, optional trailing ``;``)."""
    [value] = [item.split("=", 1)[1] for item in text.split(";") if item.split("=", 1)[0] == name]
    return value


def test_the_table_counts_each_configs_invalid_paths_among_its_failures(sweep: Sweep) -> None:
    records = list(read_records(sweep.out / "results.jsonl").values())
    first = next(r for r in records if r.scenario == "crossing-open")
    marked = [replace(r, solved=False, invalid_path=True) if r is first else r for r in records]
    table = bench_families.comparison_table(summarize(marked))
    solved = sum(r.solved for r in marked if r.scenario == "crossing-open")
    assert f"| crossing-open | rrtconnect | {solved}/2 ({50 * solved:.0f}%) | 1 | 0 |" in table


def test_the_table_counts_each_configs_runs_that_overran_among_its_failures(sweep: Sweep) -> None:
    records = list(read_records(sweep.out / "results.jsonl").values())
    first = next(r for r in records if r.scenario == "crossing-open")
    marked = [replace(r, solved=False, overran=True, status="Crash") if r is first else r for r in records]
    table = bench_families.comparison_table(summarize(marked))
    solved = sum(r.solved for r in marked if r.scenario == "crossing-open")
    assert f"| crossing-open | rrtconnect | {solved}/2 ({50 * solved:.0f}%) | 0 | 1 |" in table


def test_every_row_names_the_problem_that_rebuilds_the_scenario_it_ran(sweep: Sweep) -> None:
    records = read_records(sweep.out / "results.jsonl")
    csv_rows = _csv_rows(sweep.out)
    assert sorted(csv_rows) == sorted(records)
    for key, record in records.items():
        assert csv_rows[key]["problem"] == record.problem
        assert parse_family_name(record.problem) in [(record.scenario, seed, DISKS) for seed in SEEDS]
        assert scenario_to_json(resolve_scenario(record.problem)) == record.scenario_json  # what --scenarios NAME reruns
    assert sorted(r.problem for r in records.values()) == sorted(f"{family}:{DISKS}@{seed}" for family in FAMILIES for seed in SEEDS)


def test_a_rerun_skips_the_finished_runs_also_in_rows_written_before_the_problem_column(sweep: Sweep, tmp_path: Path) -> None:
    out = shutil.copytree(sweep.out, tmp_path / "out")
    jsonl = out / "results.jsonl"
    rows = [json.loads(line) for line in jsonl.read_text().splitlines()]
    names = {row["key"]: row.pop("problem") for row in rows}  # as the rows were written before the change
    jsonl.write_text("".join(json.dumps(row) + "\n" for row in rows))
    old = jsonl.read_bytes()
    (out / "results.csv").unlink()
    with contextlib.redirect_stdout(io.StringIO()):
        assert bench_families.main([*ARGV, "--out", str(out)]) == 0
    assert jsonl.read_bytes() == old  # every run was finished: nothing ran, nothing was appended
    assert {key: row["problem"] for key, row in _csv_rows(out).items()} == names  # the old rows' problems, recovered


def test_a_rerun_with_another_budget_into_the_same_out_is_refused_before_any_run(sweep: Sweep, tmp_path: Path, capsys) -> None:
    out = shutil.copytree(sweep.out, tmp_path / "out")
    before = (out / "results.jsonl").read_bytes()
    argv = [*ARGV[: ARGV.index("--time")], "--time", "0.4", "--jobs", "2", "--out", str(out)]
    with pytest.raises(SystemExit) as exit_info:
        bench_families.main(argv)
    assert exit_info.value.code == 2
    assert "--time: the output directory holds rrtconnect runs on 'crossing-open' with a 0.3 s budget, and this sweep's is 0.4 s" in capsys.readouterr().err
    assert (out / "results.jsonl").read_bytes() == before


def test_a_family_holds_many_problems_but_a_problem_name_stands_for_one() -> None:
    specs = family_runs(["crossing-open"], [0, 1], [parse_config("rrtconnect")], 4, 0.5)
    assert [(s.scenario, s.problem) for s in specs] == [("crossing-open", "crossing-open@0"), ("crossing-open", "crossing-open@1")]
    require_comparable_results(specs, [])  # two problems summarised under one family name
    impostor = replace(specs[1], scenario_json=specs[1].scenario_json.replace('"crossing-open@1"', '"crossing-open@0"'))
    with pytest.raises(InputError, match=r"^scenarios: two different problems are both named 'crossing-open@0'"):
        require_comparable_results([specs[0], impostor], [])


@pytest.mark.parametrize(
    ("families", "configs", "time_limit", "message"),
    [
        ([], ["rrtconnect"], 0.5, "families: expected at least one, got none"),
        (["crossing-open"], [], 0.5, "configs: expected at least one, got none"),
        (["crossing-open"], ["rrtconnect"], 0, "time_limit: expected a positive number of seconds, at most 1,000,000, got 0"),
        (["crossing-open"], ["rrtconnect"], 1e10, "time_limit: expected a positive number of seconds, at most 1,000,000, got 10000000000.0"),
        (["crossing-nowhere"], ["rrtconnect"], 0.5, "family: unknown family 'crossing-nowhere'"),
    ],
)
def test_family_runs_refuses_bad_input_naming_the_field(families: list[str], configs: list[str], time_limit: float, message: str) -> None:
    with pytest.raises(InputError, match="^" + re.escape(message)):
        family_runs(families, [0], [parse_config(name) for name in configs], 4, time_limit)


WORKER_PREPARATION = """
    import json, sys
    import multiprocessing.forkserver  # the fork server's own state ...
    import motionlab.scenarios.benchmark.preload  # ... after its preload
    from multiprocessing import spawn

    before = set(sys.modules)
    spawn.prepare({"init_main_from_name": "motionlab.scenarios.disks.bench_families"})  # what `python -m` gives a worker
    print(json.dumps({"main": sys.modules["__mp_main__"].__spec__.name, "new": sorted(set(sys.modules) - before)}))
"""


def test_a_worker_imports_nothing_but_this_module_and_the_standard_library_with_it() -> None:
    """Each worker re-imports the ``python -m`` module as ``__mp_main__``; the sweep machinery (matplotlib, scipy, meshcat) must not come with it."""
    done = subprocess.run([sys.executable, "-c", textwrap.dedent(WORKER_PREPARATION)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    prepared = json.loads(done.stdout.splitlines()[-1])
    assert prepared["main"] == "motionlab.scenarios.disks.bench_families"
    packages = {name.split(".")[0] for name in prepared["new"]} - {"__main__", "__mp_main__"}
    assert sorted(packages - set(sys.stdlib_module_names) - {"motionlab"}) == []


def test_lost_runs_exit_4_with_one_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    """A planning process killed mid-sweep (RunsLost from the pool) was a traceback; it is one line and status 4, as in motionlab bench."""
    from motionlab.scenarios.benchmark import api
    from motionlab.scenarios.benchmark.errors import RunsLost

    def killed(*_: object, **__: object) -> None:
        raise RunsLost("benchmark worker died (exit code -9) running prm on crossing-open with seed 1; finished runs are stored, rerun to do the rest")

    monkeypatch.setattr(api, "run_specs", killed)
    code = bench_families.main(["--seeds", "tuning", "--first", "1", "--families", "crossing-open", "--planners", "prm", "--time", "0.1", "--jobs", "1", "--out", str(tmp_path)])
    assert code == 4
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.endswith("finished runs are stored, rerun to do the rest\n") and "error: benchmark worker died" in err
