"""One writer per ``motionlab bench --out``: real processes competing for a real ``flock``.

The test process itself holds the directory's lock first, so the bench
processes started next are certainly concurrent with it and with each other;
releasing it lets them run, one after the other.
"""

from __future__ import annotations

import json
import os
import queue
import signal
import sqlite3
import subprocess
import sys
import threading
from collections import Counter
from pathlib import Path

import pytest

from motionlab.scenarios.benchmark.directory_lock import locked_directory
from tests.conftest import REPO_ROOT

BENCH = ("bench", "--scenarios", "empty", "--seeds", "2", "--time", "0.2", "--jobs", "1", "--quiet")
"""A small real sweep: two seeded runs per planner."""


def start_bench(out: Path, *extra: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "motionlab.scenarios.cli", *BENCH, "--out", str(out), *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=REPO_ROOT,
    )


def wait_for_line(process: subprocess.Popen[str], needle: str, seconds: float = 120.0) -> list[str]:
    """Lines of ``process``'s stderr up to the first that contains ``needle``; fails if it never comes."""
    lines: queue.Queue[str] = queue.Queue()

    def pump() -> None:
        for line in process.stderr:  # type: ignore[union-attr]
            lines.put(line)
            if needle in line:
                return
        lines.put("")

    threading.Thread(target=pump, daemon=True).start()
    seen = []
    while True:
        line = lines.get(timeout=seconds)
        assert line, f"stderr ended before {needle!r}: {''.join(seen)}"
        seen.append(line)
        if needle in line:
            return seen


def finish(process: subprocess.Popen[str]) -> tuple[str, str]:
    try:
        out, err = process.communicate(timeout=600)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 0, err
    return out, err


def result_keys(out: Path) -> Counter[str]:
    lines = (out / "results.jsonl").read_text(encoding="utf-8").splitlines()
    return Counter(json.loads(line)["key"] for line in lines if line.strip())


def test_a_second_writer_fails_at_once_naming_the_directory_and_the_holder(tmp_path: Path) -> None:
    with locked_directory(tmp_path):
        completed = subprocess.run(
            [sys.executable, "-m", "motionlab.scenarios.cli", *BENCH, "--out", str(tmp_path)],
            capture_output=True, text=True, timeout=120, cwd=REPO_ROOT,
        )
    assert completed.returncode == 2
    lines = completed.stderr.strip().splitlines()
    assert lines == [
        f"motionlab bench: error: --out: {tmp_path} is in use by another motionlab bench (PID {os.getpid()}); "
        "pass --wait to wait for it, or choose another directory"
    ]
    assert not (tmp_path / "results.jsonl").exists()


def test_two_writers_with_the_same_arguments_run_every_run_once(tmp_path: Path) -> None:
    waiting = f"waiting for the motionlab bench with PID {os.getpid()} to finish writing {tmp_path}"
    with locked_directory(tmp_path):
        first, second = start_bench(tmp_path, "--planners", "rrtconnect", "--wait"), start_bench(tmp_path, "--planners", "rrtconnect", "--wait")
        for process in (first, second):
            wait_for_line(process, waiting)
    for process in (first, second):
        finish(process)
    keys = result_keys(tmp_path)
    assert len(keys) == 2 and set(keys.values()) == {1}  # 2 runs, each written once: nobody ran one twice


def test_two_writers_with_different_planners_both_keep_their_rows(tmp_path: Path) -> None:
    waiting = f"waiting for the motionlab bench with PID {os.getpid()}"
    with locked_directory(tmp_path):
        writers = [start_bench(tmp_path, "--planners", planner, "--wait") for planner in ("rrtconnect", "prm")]
        for process in writers:
            wait_for_line(process, waiting)
    for process in writers:
        finish(process)
    rows = [json.loads(line) for line in (tmp_path / "results.jsonl").read_text().splitlines()]
    assert Counter(row["config"] for row in rows) == {"rrtconnect": 2, "prm": 2}
    assert set(result_keys(tmp_path).values()) == {1}
    with sqlite3.connect(tmp_path / "benchmark.db") as db:
        counts = dict(db.execute(
            "SELECT plannerConfigs.name, COUNT(*) FROM runs JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id "
            "GROUP BY plannerConfigs.name"
        ).fetchall())
    assert counts == {"geometric_rrtconnect": 2, "geometric_prm": 2}
    report = (tmp_path / "report.md").read_text()
    assert "| empty | rrtconnect | 2 |" in report and "| empty | prm | 2 |" in report
    assert "4 runs: seeds 1-2 per planner and scenario, 0.2 s budget per run." in report


def test_the_lock_ends_with_its_holder_even_when_it_is_killed(tmp_path: Path) -> None:
    holder = subprocess.Popen(
        [sys.executable, "-c",
         "import sys, time\n"
         "from pathlib import Path\n"
         "from motionlab.scenarios.benchmark.directory_lock import locked_directory\n"
         "with locked_directory(Path(sys.argv[1])):\n"
         "    print('held', flush=True)\n"
         "    time.sleep(600)\n",
         str(tmp_path)],
        stdout=subprocess.PIPE, text=True, cwd=REPO_ROOT,
    )
    try:
        assert holder.stdout.readline().strip() == "held"  # type: ignore[union-attr]
        with pytest.raises(ValueError, match=rf"in use by another motionlab bench \(PID {holder.pid}\)"):
            with locked_directory(tmp_path):
                pass
    finally:
        os.kill(holder.pid, signal.SIGKILL)
        holder.wait()
    with locked_directory(tmp_path) as directory:  # the kernel released the dead holder's lock
        assert directory == tmp_path
