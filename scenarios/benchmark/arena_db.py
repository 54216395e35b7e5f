"""``benchmark.db``: a Planner Arena database in the schema ``ompl_benchmark_statistics.py`` creates.

Tables (OMPL's "benchmark database schema"): ``experiments`` (one row per
scenario), ``plannerConfigs`` (one row per planner name and settings),
``enums`` (the ``status`` enum), ``runs`` (one row per run, one column per
run property, spaces in property names becoming underscores) and
``progress`` (``runid``, ``time`` and ``best_cost`` samples of optimizing
planners). The ompl 1.7.0 wheel ships no statistics script, so the database
is written here directly; ``plannerarena.database.load_database`` reads it.

The whole database is written in one transaction into a temporary file that
then replaces ``benchmark.db``, so a reader sees the old database or the new
one, never a part.
"""

from __future__ import annotations

import os
import sqlite3
import tempfile
from collections.abc import Sequence
from pathlib import Path

from motionlab.scenarios.benchmark.experiments import (
    OMPL_VERSION,
    PLANNER_STATUSES,
    PROGRESS_PROPERTIES,
    RUN_PROPERTIES,
    Experiment,
)

SCHEMA = """
CREATE TABLE experiments
    (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512),
    totaltime REAL, timelimit REAL, memorylimit REAL, runcount INTEGER,
    version VARCHAR(128), hostname VARCHAR(1024), cpuinfo TEXT,
    date DATETIME, seed INTEGER, setup TEXT);
CREATE TABLE plannerConfigs
    (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL, settings TEXT);
CREATE TABLE enums
    (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));
CREATE TABLE runs
    (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER,
    FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
    FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
CREATE TABLE progress
    (runid INTEGER, time REAL, PRIMARY KEY (runid, time),
    FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);
"""


def _column(name: str) -> str:
    return name.replace(" ", "_")


def _create(conn: sqlite3.Connection) -> None:
    for statement in SCHEMA.split(";"):  # not executescript, which commits the open transaction first
        if statement.strip():
            conn.execute(statement)
    for name, kind, _ in RUN_PROPERTIES:
        conn.execute(f"ALTER TABLE runs ADD {_column(name)} {kind}")
    for name, kind in PROGRESS_PROPERTIES:
        if name != "time":
            conn.execute(f"ALTER TABLE progress ADD {_column(name)} {kind}")
    conn.executemany("INSERT INTO enums VALUES (?, ?, ?)", [("status", i, s) for i, s in enumerate(PLANNER_STATUSES)])


def _planner_id(conn: sqlite3.Connection, name: str, settings: str) -> int:
    row = conn.execute("SELECT id FROM plannerConfigs WHERE name = ? AND settings = ?", (name, settings)).fetchone()
    if row is not None:
        return int(row[0])
    cursor = conn.execute("INSERT INTO plannerConfigs (name, settings) VALUES (?, ?)", (name, settings))
    return int(cursor.lastrowid or 0)


def _insert(conn: sqlite3.Connection, experiment: Experiment) -> None:
    cursor = conn.execute(
        "INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, version, hostname, cpuinfo, date, seed, setup)"
        " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
        (
            experiment.name,
            experiment.total_time_s,
            experiment.time_limit_s,
            -1.0,
            experiment.run_count,
            f"OMPL {OMPL_VERSION}",
            experiment.host,
            experiment.cpuinfo,
            experiment.date,
            experiment.seed,
            experiment.setup,
        ),
    )
    experiment_id = cursor.lastrowid
    columns = ", ".join(["experimentid", "plannerid", *(_column(name) for name, _, _ in RUN_PROPERTIES)])
    marks = ", ".join("?" * (len(RUN_PROPERTIES) + 2))
    progress_columns = ", ".join(["runid", *(_column(name) for name, _ in PROGRESS_PROPERTIES)])
    for block in experiment.planners:
        settings = "".join(f"{name} = {value};" for name, value in block.settings)
        planner_id = _planner_id(conn, block.name, settings)
        for index, values in enumerate(block.runs):
            run_id = conn.execute(f"INSERT INTO runs ({columns}) VALUES ({marks})", (experiment_id, planner_id, *values)).lastrowid
            if block.progress is not None:
                conn.executemany(
                    f"INSERT OR IGNORE INTO progress ({progress_columns}) VALUES (?, ?, ?)",
                    [(run_id, t, cost) for t, cost in block.progress[index]],
                )


def write_database(experiments: Sequence[Experiment], path: Path) -> Path:
    """Write a fresh ``benchmark.db`` at ``path`` (one transaction, atomically replacing any old one)."""
    fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    tmp = Path(name)
    try:
        conn = sqlite3.connect(tmp, isolation_level=None)  # transactions are explicit below
        try:
            conn.execute("PRAGMA foreign_keys = ON")
            conn.execute("BEGIN IMMEDIATE")
            try:
                _create(conn)
                for experiment in experiments:
                    _insert(conn, experiment)
            except BaseException:
                conn.execute("ROLLBACK")
                raise
            conn.execute("COMMIT")
        finally:
            conn.close()
        tmp.replace(path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path
