"""``motionlab bench`` from the command line: bad arguments, and resuming after a killed run."""

from __future__ import annotations

import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from motionlab.geometry.errors import InputError
from motionlab.scenarios.benchmark.api import run_benchmark
from motionlab.scenarios.disks.builtin import builtin_scenario
from motionlab.scenarios.benchmark.store import read_records
from motionlab.scenarios.cli import main


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--planners", "rrtstar"], "unknown planner 'rrtstar'; expected one of:"),
        (["--seeds", "0"], "--seeds: expected a positive number of runs"),
        (["--time", "-1"], "--time: expected a positive number of seconds"),
        (["--time", "1e10"], "--time: expected a positive number of seconds, at most 1,000,000, got 10000000000.0"),
        (["--scenarios", "missing.toml"], "missing.toml: no such scenario file"),
        (["--scenarios", "nowhere"], "neither a built-in scenario"),
        (["--jobs", "0"], "--jobs: expected a positive number of worker processes"),
        (["--demo", "--seeds", "3"], "--demo: fixes scenarios"),
        (["--time", "4000"], "--time: 40 runs (10 seeds x 4 planners x 1 scenarios) of 4000 s is ~44.4 h of computation"),
        (["--seeds", "10000"], "--seeds: 40,000 runs (10,000 seeds x 4 planners x 1 scenarios) of 2 s is ~23.3 h"),
        (["--scaling", "--max-disks", "100", "--seeds", "1", "--time", "100"], "--max-disks: 396 runs (1 seeds x 4 planners x 99 disk counts)"),
    ],
)
def test_bad_arguments_give_one_clear_line(tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str) -> None:
    scenarios = [] if {"--scenarios", "--demo", "--scaling"} & set(extra) else ["--scenarios", "empty"]
    code = main(["bench", *scenarios, "--out", str(tmp_path / "out"), "--quiet", *extra])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("motionlab bench: error:")
    assert message in err
    assert not (tmp_path / "out" / "results.jsonl").exists()


BENCH = ["-m", "motionlab.scenarios.cli", "bench", "--scenarios", "empty", "--planners", "prmstar", "--seeds", "6", "--time", "0.4", "--jobs", "1", "--quiet"]


def _start(out: Path) -> subprocess.Popen[bytes]:
    return subprocess.Popen([sys.executable, *BENCH, "--out", str(out)], start_new_session=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def _wait_for_rows(path: Path, rows: int, process: subprocess.Popen[bytes], timeout: float = 60.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if path.exists() and path.read_text().count("\n") >= rows:
            return
        assert process.poll() is None, "the benchmark finished before it could be interrupted"
        time.sleep(0.02)
    raise AssertionError(f"no {rows} rows in {path} after {timeout} s")


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT], ids=["kill", "ctrl-c"])
def test_interrupted_benchmark_keeps_complete_rows_and_resumes(tmp_path: Path, sig: signal.Signals) -> None:
    jsonl = tmp_path / "results.jsonl"
    first = _start(tmp_path)
    _wait_for_rows(jsonl, 2, first)
    os.killpg(first.pid, sig)  # the whole process group, workers included, as a terminal's Ctrl-C does
    code = first.wait(timeout=30)
    assert code == (-signal.SIGKILL if sig == signal.SIGKILL else 130)
    text = jsonl.read_text()
    assert text.endswith("\n")
    survivors = {row["key"]: row for row in map(json.loads, text.splitlines())}
    assert 2 <= len(survivors) < 6
    csv_keys = {line.split(",")[0] for line in (tmp_path / "results.csv").read_text().splitlines()[1:]}
    assert csv_keys <= set(survivors)
    # kill -9 can land between a run's two writes and cut its CSV row; a Ctrl-C there waits for both
    assert len(csv_keys) >= len(survivors) - (1 if sig == signal.SIGKILL else 0)

    second = subprocess.run([sys.executable, *BENCH, "--out", str(tmp_path)], capture_output=True, text=True, timeout=120)
    assert second.returncode == 0, second.stderr
    records = read_records(jsonl)
    assert len(records) == 6 and sorted(r.seed for r in records.values()) == [1, 2, 3, 4, 5, 6]
    for key, row in survivors.items():  # finished runs were skipped, not rerun
        assert records[key].worker_time_s == row["worker_time_s"]
    assert (tmp_path / "results.csv").read_text().count("\n") == 7
    assert re.search(rf"^wrote report +{re.escape(str(tmp_path / 'report.md'))}$", second.stdout, re.MULTILINE)


def _unused_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def test_an_unreachable_dask_scheduler_leaves_no_out_directory(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """It was refused after --out was made, leaving a lock file and a header-only results.csv: by the command and the library."""
    address = f"tcp://127.0.0.1:{_unused_port()}"
    out = tmp_path / "out"
    code = main(["bench", "--dask", address, "--scenarios", "empty", "--planners", "rrt", "--seeds", "1", "--time", "0.2", "--out", str(out)])
    assert code == 2
    assert f"--dask: cannot connect to a Dask scheduler at '{address}'" in capsys.readouterr().err
    assert not out.exists()
    with pytest.raises(InputError, match=f"^--dask: cannot connect to a Dask scheduler at '{re.escape(address)}'"):
        run_benchmark([builtin_scenario("empty")], ["rrt"], seeds=1, time_limit=0.2, out=out, dask=address)
    assert not out.exists()


@pytest.mark.parametrize("scaling", [False, True], ids=["sweep", "scaling"])
def test_bench_prints_every_file_it_wrote(tmp_path: Path, capsys: pytest.CaptureFixture[str], scaling: bool) -> None:
    """It printed the report, rows, database and logs, but not the plots and pages beside them."""
    out = tmp_path / "out"
    work = ["--scaling", "--max-disks", "3"] if scaling else ["--scenarios", "empty", "barrier"]
    assert main(["bench", *work, "--planners", "rrtconnect", "--seeds", "1", "--time", "0.2", "--jobs", "1", "--quiet", "--out", str(out)]) == 0
    printed = {Path(line.split()[-1]) for line in capsys.readouterr().out.splitlines() if line.startswith("wrote ")}
    on_disk = {path for path in out.iterdir() if not path.name.startswith(".")}  # the lock file is not an output
    assert printed == on_disk
    assert scaling == (out / "scaling.png" in printed)


EXTRAS = {
    "dask": ("distributed", ["--planners", "rrt", "--dask", "local"], "--dask"),
    "peers": ("klampt", ["--planners", "rrt", "klampt:prm"], "--planners"),
}
"""Extra -> (the module it installs, bench options that need it, the flag the error names)."""


@pytest.mark.parametrize("extra", sorted(EXTRAS))
def test_an_option_without_its_extra_is_one_line_naming_the_install(tmp_path: Path, extra: str) -> None:
    module, options, flag = EXTRAS[extra]
    code = (
        "import sys\n"
        f"sys.modules[{module!r}] = None  # import fails as if motionlab[{extra}] were not installed\n"
        "from motionlab.scenarios.cli import main\n"
        "sys.exit(main(sys.argv[1:]))\n"
    )
    argv = ["bench", "--scenarios", "empty", *options, "--seeds", "1", "--time", "0.1", "--out", str(tmp_path)]
    completed = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, timeout=120)
    assert completed.returncode == 2
    assert completed.stderr.count("\n") == 1 and completed.stderr.startswith(f"motionlab bench: error: {flag}:")
    assert f"pip install 'motionlab[{extra}]'" in completed.stderr
    assert not (tmp_path / "results.jsonl").exists()


ONE_DISK = 'name = "x"\nworkspace = [0.0, 0.0, 1.0, 1.0]\n[robot]\nkind = "disks"\nradii = [0.1]\nstart = [[0.2, 0.2]]\ngoal = [[{g}, {g}]]\n'


def test_the_cli_refuses_two_problems_under_one_name_and_a_changed_budget(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    one, other = tmp_path / "one.toml", tmp_path / "other.toml"
    one.write_text(ONE_DISK.format(g=0.8))
    other.write_text(ONE_DISK.format(g=0.7))  # another problem, the same name
    out = tmp_path / "out"
    base = ["bench", "--planners", "rrtconnect", "--seeds", "1", "--out", str(out), "--quiet"]
    assert main([*base, "--scenarios", str(one), str(other), "--time", "0.2"]) == 2
    assert "--scenarios: two different problems are both named 'x'" in capsys.readouterr().err
    assert main([*base, "--scenarios", str(one), "--time", "0.2"]) == 0
    capsys.readouterr()
    assert main([*base, "--scenarios", str(other), "--time", "0.2"]) == 2  # the file under that name changed
    assert "--out: it holds results of a different problem also named 'x'" in capsys.readouterr().err
    assert main([*base, "--scenarios", str(one), "--time", "0.4"]) == 2
    assert "--time: the output directory holds rrtconnect runs on 'x' with a 0.2 s budget, and this sweep's is 0.4 s" in capsys.readouterr().err
    assert len(read_records(out / "results.jsonl")) == 1
