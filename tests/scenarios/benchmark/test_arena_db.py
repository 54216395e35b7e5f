"""benchmark.db's ``plannerConfigs``: each run's settings, each name once, as its row in results.jsonl records them.

The oracle is the run's own row (results.jsonl), read here with a parser of the
``name = value;`` settings text written for this test; the database is read with
sqlite3, not with the code that wrote it.
"""

from __future__ import annotations

import dataclasses
import sqlite3
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from motionlab import builtin_scenario, run_benchmark
from motionlab.scenarios.benchmark.arena_db import write_database
from motionlab.scenarios.benchmark.experiments import group_experiments
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.benchmark.store import read_records

PLANNERS = ("rrtconnect", "klampt:rrt+shortcut", "klampt:prm")


@pytest.fixture(scope="module")
def klampt_records(tmp_path_factory: pytest.TempPathFactory) -> list[RunRecord]:
    out = tmp_path_factory.mktemp("klampt_bench")
    run_benchmark([builtin_scenario("empty")], list(PLANNERS), seeds=2, time_limit=1.0, out=out, jobs=1)
    return list(read_records(out / "results.jsonl").values())


def _settings(text: str) -> list[tuple[str, str]]:
    """``"a = 1;b = x;"`` -> ``[("a", "1"), ("b", "x")]``, every item kept (duplicates too)."""
    return [tuple(item.split(" = ", 1)) for item in text.split(";") if item]  # type: ignore[misc]


def _recorded(record: RunRecord) -> dict[str, str]:
    """What the row says the run planned with: its planner, shortcut and budget, and every recorded parameter."""
    params = dict(item.split("=", 1) for item in record.params.split(";") if item)
    return {"planner": record.planner, "shortcut": str(record.shortcut).lower(), "time_limit": repr(record.time_limit_s), **params}


def _settings_by_run(path: Path) -> dict[tuple[str, str, int], list[tuple[str, str]]]:
    """(experiment, config, seed) -> the settings of the run's planner config, read with sqlite3."""
    with sqlite3.connect(path) as conn:
        rows = conn.execute(
            "SELECT experiments.name, plannerConfigs.name, runs.seed, plannerConfigs.settings FROM runs "
            "JOIN plannerConfigs ON plannerConfigs.id = runs.plannerid JOIN experiments ON experiments.id = runs.experimentid"
        ).fetchall()
    return {(experiment, name.removeprefix("geometric_"), seed): _settings(text) for experiment, name, seed, text in rows}


def _check_against_rows(database: Path, records: list[RunRecord]) -> None:
    found = _settings_by_run(database)
    assert len(found) == len(records)
    for record in records:
        settings = found[(record.scenario, record.config, record.seed)]
        repeated = [name for name, count in Counter(name for name, _ in settings).items() if count > 1]
        assert not repeated, f"{record.config}: {repeated} listed more than once"
        assert dict(settings) == _recorded(record)


def test_klampt_configs_list_each_setting_once_as_the_run_recorded_it(klampt_records: list[RunRecord], tmp_path: Path) -> None:
    """Klampt runs listed ``shortcut`` twice (``shortcut = true`` and Klampt's ``shortcut = 1.0``)."""
    assert sorted({r.config for r in klampt_records}) == sorted(PLANNERS) and all(r.solved for r in klampt_records)
    database = write_database(group_experiments(klampt_records), tmp_path / "benchmark.db")
    _check_against_rows(database, klampt_records)
    shortcut = {dict(_settings_by_run(database)[("empty", r.config, r.seed)])["shortcut"] for r in klampt_records if r.planner == "klampt:rrt"}
    assert shortcut == {"true"}


def test_rows_from_before_the_fix_still_list_shortcut_once(klampt_records: list[RunRecord], tmp_path: Path) -> None:
    """A resumed directory may hold Klampt rows that recorded ``shortcut=1.0`` among their params."""
    old = [dataclasses.replace(r, params=r.params + ";shortcut=1.0") for r in klampt_records if r.planner == "klampt:rrt"]
    database = write_database(group_experiments(old), tmp_path / "benchmark.db")
    for settings in _settings_by_run(database).values():
        assert [name for name, _ in settings].count("shortcut") == 1 and dict(settings)["shortcut"] == "true"


def test_runs_of_one_config_with_different_parameters_each_keep_their_own(klampt_records: list[RunRecord], tmp_path: Path) -> None:
    """A family's problems each get OMPL's range from their own bounds; the database gave every run the first run's."""
    ours = sorted((r for r in klampt_records if r.config == "rrtconnect"), key=lambda r: r.seed)
    ranges = ("0.5", "0.75")
    differing = [dataclasses.replace(r, params=f"intermediate_states=0;range={value}") for r, value in zip(ours, ranges)]
    database = write_database(group_experiments(differing), tmp_path / "benchmark.db")
    _check_against_rows(database, differing)
    with sqlite3.connect(database) as conn:
        names = {name for (name,) in conn.execute("SELECT name FROM plannerConfigs")}
    assert names == {"geometric_rrtconnect"}  # one planner for Planner Arena, which groups runs by name


def _travelled(path: tuple[tuple[float, ...], ...]) -> float:
    """The oracle of a disk fleet's path length: the distance each disk's centre travels, summed over disks."""
    centres = np.asarray(path).reshape(len(path), -1, 2)
    return float(np.linalg.norm(np.diff(centres, axis=0), axis=2).sum())


def test_klampts_shortcut_runs_give_no_raw_length_and_no_simplification_time(klampt_records: list[RunRecord], tmp_path: Path) -> None:
    """Klampt shortcuts while it plans and returns only its best path: the database said 0 s of shortcutting and a
    "solution length" before shortcutting equal to the shortcut one."""
    database = write_database(group_experiments(klampt_records), tmp_path / "benchmark.db")
    with sqlite3.connect(database) as conn:
        rows = conn.execute(
            "SELECT plannerConfigs.name, runs.seed, runs.solution_length, runs.simplified_solution_length, runs.simplification_time "
            "FROM runs JOIN plannerConfigs ON plannerConfigs.id = runs.plannerid"
        ).fetchall()
    by_run = {(name.removeprefix("geometric_"), seed): values for name, seed, *values in rows}
    for record in klampt_records:
        raw, simplified, simplify_s = by_run[(record.config, record.seed)]
        if record.config == "klampt:rrt+shortcut":
            assert raw is None and simplify_s is None
            assert simplified == pytest.approx(_travelled(record.path), rel=1e-9)
        else:  # no shortcutting: the returned path is the planner's own
            assert raw == pytest.approx(_travelled(record.path), rel=1e-9) and simplified is None and simplify_s is None
