"""The conventions every command shares: --version, -v/-q anywhere, exit statuses, where files go, the JSON
envelope, progress bars, and --help that loads no heavy module."""

from __future__ import annotations

import dataclasses
import fcntl
import importlib.metadata
import json
import logging
import os
import pty
import re
import struct
import subprocess
import sys
import termios
from pathlib import Path

import pytest

from motionlab.scenarios.cli import COMMANDS, main
from motionlab.geometry.errors import InputError
from motionlab.scenarios.cli.conventions import created
from motionlab.scenarios.output_files import checked_directory
from motionlab.scenarios.gripper.env import DATA_DIR

VERSION = importlib.metadata.version("motionlab")
DISCONNECTED = str(DATA_DIR / "gripper_disconnected.env")

HEAVY = ("ompl", "numba", "matplotlib", "meshcat", "trimesh", "scipy", "fcl", "skimage", "distributed", "tornado")
"""Modules that a command's work may need and its --help must not load."""


def _cli(cwd: Path, *args: str, stderr: int | None = subprocess.PIPE) -> subprocess.CompletedProcess[str]:
    """``motionlab ARGS`` in a fresh interpreter, run in ``cwd``."""
    return subprocess.run([sys.executable, "-m", "motionlab.scenarios.cli", *args], cwd=cwd, stdout=subprocess.PIPE, stderr=stderr, text=True, timeout=180)


def _files_under(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file())


def test_version_is_the_installed_distribution(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out == f"motionlab {VERSION}\n"


@pytest.mark.parametrize("command", [None, *COMMANDS, "cobstacle sampled"])
def test_help_loads_no_heavy_module(command: str | None) -> None:
    words = [] if command is None else command.split()
    code = (
        "import sys\n"
        "from motionlab.scenarios.cli import main\n"
        "try:\n"
        f"    main({[*words, '--help']!r})\n"
        "except SystemExit as stop:\n"
        "    assert stop.code == 0, stop.code\n"
        f"print(sorted(name for name in {HEAVY!r} if name in sys.modules))\n"
    )
    completed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.strip().splitlines()[-1] == "[]"


def test_help_texts_name_the_library_defaults(capsys: pytest.CaptureFixture[str]) -> None:
    # bench and plan write these values into their help without importing the modules that define them.
    from motionlab.planning.interop.klampt import KLAMPT_PLANNERS
    from motionlab.scenarios.benchmark.executors import LOCAL_CLUSTER
    from motionlab.scenarios.benchmark.runs import DEFAULT_CONFIGS, SHORTCUT_SUFFIX
    from motionlab.scenarios.benchmark.scaling import ScalingOptions
    from motionlab.scenarios.cli import bench
    from motionlab.scenarios.viewer.live_server import DEFAULT_PORT

    assert bench.HELP_DEFAULT_PLANNERS.split() == list(DEFAULT_CONFIGS)
    assert (bench.HELP_SHORTCUT_SUFFIX, bench.HELP_LOCAL_CLUSTER, bench.HELP_MAX_DISKS) == (SHORTCUT_SUFFIX, LOCAL_CLUSTER, ScalingOptions().max_disks)
    assert bench.HELP_KLAMPT_PLANNERS.split(", ") == list(KLAMPT_PLANNERS)
    with pytest.raises(SystemExit):
        main(["plan", "--help"])
    assert f"the live viewer's, {DEFAULT_PORT};" in " ".join(capsys.readouterr().out.split())


BUG_UNREACHABLE = ["bug", "--world", "enclosed", "--algorithm", "bug1"]


@pytest.mark.parametrize("where", ["before", "after"])
def test_verbose_before_or_after_the_command_logs_each_stage_with_its_timing(tmp_path: Path, where: str) -> None:
    args = ["-v", *BUG_UNREACHABLE] if where == "before" else [*BUG_UNREACHABLE, "-v"]
    completed = _cli(tmp_path, *args, "--json")
    assert completed.returncode == 1, completed.stderr
    assert re.search(r"^INFO motionlab\.bug: bug1: \d+\.\d{3} s$", completed.stderr, re.MULTILINE), completed.stderr


STAGED_RUNS = {
    "plan": ["plan", "--scenario", "empty", "--time", "1", "--json"],  # unseeded: one process may run one seeded plan
    "bench": ["bench", "--scenarios", "empty", "--planners", "rrt", "--seeds", "1", "--time", "0.2", "--jobs", "1"],
    "cspace": ["cspace", DISCONNECTED, "--res", "16", "--json"],
    "ddrive": ["ddrive", "--res", "0.2", "--out", "ddrive"],
    "bug": ["bug", "--world", "trap", "--algorithm", "bug2", "--json"],
    "cobstacle disk": ["cobstacle", "disk", "--json"],
    "cobstacle polygon": ["cobstacle", "polygon", "--json"],
    "cobstacle sampled": ["cobstacle", "sampled", "--counts", "12", "10", "6", "--json"],
    "traffic": ["traffic", "--n", "30", "--steps", "3", "--json"],
}
"""A quick run of every command that does work; ``-v`` must log at least one timed stage of it."""

TIMED_STAGE = re.compile(r"^[^:]+: \d+\.\d{3} s$")


@pytest.mark.parametrize("run", sorted(STAGED_RUNS))
@pytest.mark.parametrize("verbose", [True, False], ids=["-v", "default"])
def test_verbose_logs_the_stages_of_every_command(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture,
                                                  capsys: pytest.CaptureFixture[str], run: str, verbose: bool) -> None:
    monkeypatch.chdir(tmp_path)
    args = STAGED_RUNS[run]
    assert main([*args, *(["-v"] if verbose else [])]) == 0, capsys.readouterr().err
    stages = [r.getMessage() for r in caplog.records if r.name == f"motionlab.{args[0]}" and r.levelno == logging.INFO]
    if verbose:
        assert stages and all(TIMED_STAGE.match(message) for message in stages), stages
    else:
        assert stages == []  # without -v the caller's level (WARNING) holds


def test_bench_without_out_writes_to_the_default_directory_and_names_the_files(tmp_path: Path) -> None:
    completed = _cli(tmp_path, *STAGED_RUNS["bench"])
    assert completed.returncode == 0, completed.stderr
    directory = tmp_path / "motionlab-out" / "bench"
    assert {"report.md", "results.csv", "results.jsonl", "benchmark.db"} <= set(_files_under(directory))
    assert {p.parts[0] for p in map(Path, _files_under(tmp_path))} == {"motionlab-out"}
    for kind, name in [("report", "report.md"), ("results", "results.csv"), ("rows", "results.jsonl"), ("database", "benchmark.db"), ("logs", "logs")]:
        assert re.search(rf"^wrote {kind} +motionlab-out/bench/{name}$", completed.stdout, re.MULTILINE), completed.stdout


ORIENTATION_IN_DEGREES = "0 0 1 1 0\n2 2 0.2 0.2 45\n"
"""A gripper environment whose obstacle orientation (45) reads as radians: a WARNING naming line 2."""


def test_quiet_keeps_warnings(tmp_path: Path) -> None:
    env = tmp_path / "degrees.env"
    env.write_text(ORIENTATION_IN_DEGREES, encoding="utf-8")
    quiet = _cli(tmp_path, "-q", "cspace", str(env), "--res", "8", "--json")
    assert quiet.returncode == 0 and "WARNING" in quiet.stderr and "degrees.env:2" in quiet.stderr


def test_main_gives_back_the_callers_log_level(capsys: pytest.CaptureFixture[str]) -> None:
    logger = logging.getLogger("motionlab")
    before = logger.level
    assert main(["-q", "data", "room"]) == 0 and main(["-v", "data", "room"]) == 0
    assert logger.level == before


def test_verbose_and_quiet_together_is_bad_input(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["-v", *BUG_UNREACHABLE, "-q"]) == 2
    assert capsys.readouterr().err == "motionlab bug: error: -v/-q: -v and -q contradict each other; give one\n"


@pytest.mark.parametrize(
    ("args", "status"),
    [
        (["bug", "--world", "trap", "--algorithm", "bug2"], 0),  # reached
        (BUG_UNREACHABLE, 1),  # unreachable
        (["bug", "--world", "trap", "--algorithm", "bug_a"], 1),  # cycles: no path found
        (["cspace", DISCONNECTED, "--res", "24", "--connect", "0,1,0.5", "0,-1,0.5"], 0),  # connected
        (["cspace", DISCONNECTED, "--res", "24", "--connect", "0,1,0.5", "3.14159,1,0.5"], 1),  # not connected
        (["cspace", DISCONNECTED, "--res", "24"], 0),  # nothing asked but the grid
        (["traffic", "--n", "30", "--steps", "3"], 0),  # the methods agree
        (["cobstacle", "polygon"], 0),
        (["scenarios"], 0),
        (["data", "room"], 0),
    ],
    ids=["bug-reached", "bug-unreachable", "bug-cycles", "cspace-connected", "cspace-apart", "cspace-grid", "traffic-agree", "cobstacle", "scenarios", "data"],
)
def test_exit_status_says_whether_the_result_was_found(capsys: pytest.CaptureFixture[str], args: list[str], status: int) -> None:
    assert main([*args, "--json"] if args[0] not in ("scenarios", "data") else args) == status
    assert "error" not in capsys.readouterr().err


def test_traffic_methods_that_disagree_exit_1(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    from motionlab.scenarios.traffic import simulation

    real = simulation.simulate_traffic
    monkeypatch.setattr(simulation, "simulate_traffic", lambda *a, **k: dataclasses.replace(real(*a, **k), agree=False))
    assert main(["traffic", "--n", "30", "--steps", "3", "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["agree"] is False


WRITERS = {
    "bug": (["bug", "--world", "trap", "--algorithm", "bug2"], {"bug_trap_bug2.png", "bug_trap_bug2.html"}),
    "cobstacle": (["cobstacle", "sampled", "--counts", "12", "10", "6"], {"cobstacle_sampled.png", "cobstacle_sampled.html"}),
    "traffic": (["traffic", "--n", "30", "--steps", "3", "--no-gif"], {"traffic.png", "traffic_grid.png", "traffic.html"}),
}
"""Commands whose job includes files: what they write."""


@pytest.mark.parametrize("command", sorted(WRITERS))
def test_json_without_out_writes_nothing(tmp_path: Path, command: str) -> None:
    args, _ = WRITERS[command]
    completed = _cli(tmp_path, *args, "--json")
    assert completed.returncode == 0, completed.stderr
    assert json.loads(completed.stdout)["files"] == {}
    assert _files_under(tmp_path) == []


@pytest.mark.parametrize("command", sorted(WRITERS))
def test_without_out_files_go_to_the_default_directory_and_are_named(tmp_path: Path, command: str) -> None:
    args, names = WRITERS[command]
    completed = _cli(tmp_path, *args)
    assert completed.returncode == 0, completed.stderr
    directory = tmp_path / "motionlab-out" / command
    assert set(_files_under(directory)) == names and _files_under(tmp_path) == sorted(f"motionlab-out/{command}/{n}" for n in names)
    for name in names:
        assert re.search(rf"^wrote \w+ +motionlab-out/{command}/{re.escape(name)}$", completed.stdout, re.MULTILINE), completed.stdout


@pytest.mark.parametrize("command", sorted(WRITERS))
def test_out_is_created_with_its_parents_and_gets_every_file(tmp_path: Path, command: str) -> None:
    args, names = WRITERS[command]
    out = tmp_path / "new" / "nested"
    completed = _cli(tmp_path, *args, "--out", str(out), "--json")
    assert completed.returncode == 0, completed.stderr
    assert set(_files_under(out)) == names
    assert {Path(p).name for p in json.loads(completed.stdout)["files"].values()} == names


@pytest.mark.parametrize(
    "args",
    [
        ["cspace", DISCONNECTED, "--res", "24", "--json"],
        ["ddrive", "--res", "0.2", "--json"],
        ["ddrive", "--res", "0.2"],
        ["plan", "--scenario", "empty", "--seed", "1", "--time", "1"],
    ],
    ids=["cspace", "ddrive-json", "ddrive", "plan"],
)
def test_commands_whose_files_are_optional_write_none_unasked(tmp_path: Path, args: list[str]) -> None:
    completed = _cli(tmp_path, *args)
    assert completed.returncode == 0, completed.stderr
    assert _files_under(tmp_path) == []


@pytest.mark.parametrize(
    "args",
    [
        ["cspace", DISCONNECTED, "--res", "120"],
        ["traffic", "--n", "300", "--steps", "50"],
        ["cobstacle", "sampled"],
        ["bug", "--world", "trap", "--algorithm", "bug1"],
        ["ddrive"],
        ["plan", "--scenario", "big_circle"],
        ["bench", "--scenarios", "empty", "--planners", "rrt", "--seeds", "1", "--time", "0.2"],
    ],
    ids=lambda args: args[0],
)
@pytest.mark.parametrize("problem", ["a file", "under a file"])
def test_a_bad_out_is_refused_before_any_work(tmp_path: Path, args: list[str], problem: str) -> None:
    blocker = tmp_path / "file.txt"
    blocker.write_text("not a directory", encoding="utf-8")
    out = blocker if problem == "a file" else blocker / "sub"
    completed = _cli(tmp_path, "-v", *args, "--out", str(out))
    assert completed.returncode == 2
    assert completed.stderr.count("\n") == 1 and completed.stderr.startswith(f"motionlab {args[0]}: error: --out: ")
    assert "INFO" not in completed.stderr  # no stage ran
    assert _files_under(tmp_path) == ["file.txt"]


def test_plan_view_naming_a_directory_is_refused_before_planning(tmp_path: Path) -> None:
    completed = _cli(tmp_path, "-v", "plan", "--scenario", "big_circle", "--view", str(tmp_path))
    assert completed.returncode == 2
    assert completed.stderr == f"motionlab plan: error: --view: {tmp_path} is a directory; expected a regular file there, or nothing\n"


def test_checked_directory_creates_nothing_and_created_makes_the_parents(tmp_path: Path) -> None:
    target = tmp_path / "a" / "b"
    assert checked_directory(target, "--out") == target and not (tmp_path / "a").exists()
    assert created(target) == target and target.is_dir()
    assert created(target) == target  # an existing directory is fine


@pytest.mark.parametrize("relative", [".", "out", "out/sub", ""])
def test_a_relative_output_directory_that_exists_or_not_is_accepted(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, relative: str) -> None:
    # the second run into the default ./motionlab-out/<command>/ (and `make demo`'s out/demo) crashed here
    monkeypatch.chdir(tmp_path)
    (tmp_path / "out").mkdir()
    before = sorted(tmp_path.rglob("*"))
    assert checked_directory(Path(relative), "--out") == Path(relative)
    assert sorted(tmp_path.rglob("*")) == before  # nothing left created


def test_a_name_too_long_for_the_file_system_is_refused_naming_the_flag_and_leaves_nothing(tmp_path: Path) -> None:
    target = tmp_path / "a" / "b" / ("L" * 300)
    with pytest.raises(InputError, match=r"^--out: cannot create .*: File name too long"):
        checked_directory(target, "--out")
    assert not (tmp_path / "a").exists()


def test_running_a_command_twice_into_its_default_directory_works(tmp_path: Path) -> None:
    for _ in range(2):
        completed = _cli(tmp_path, "-q", "bug", "--world", "trap", "--algorithm", "bug1")
        assert completed.returncode == 0, completed.stderr
    assert (tmp_path / "motionlab-out" / "bug").is_dir()


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_a_help_text_mentions_json_only_where_the_command_has_it(capsys: pytest.CaptureFixture[str], command: str) -> None:
    with pytest.raises(SystemExit) as done:
        main([command, "--help"])
    assert done.value.code == 0
    text = capsys.readouterr().out
    usage = text.split("\n\n")[0]
    assert ("--json" in text) == ("[--json]" in usage), text


JSON_RUNS = {
    "plan": (["plan", "--scenario", "empty", "--seed", "2", "--time", "2"], {"scenario": "empty", "planner": "rrtconnect", "seed": 2, "time": 2.0, "resolution": None}),
    "cspace": (["cspace", DISCONNECTED, "--res", "20"], {"envfile": DISCONNECTED, "res": "20"}),
    "ddrive": (["ddrive", "--res", "0.2", "--seed", "3"], {"scenario": None, "res": 0.2, "planner": "grid", "seed": 3}),
    "bug": (["bug", "--world", "trap", "--algorithm", "bug1"], {"world": "trap", "algorithm": "bug1", "out": None}),
    "cobstacle": (["cobstacle", "sampled", "--counts", "12", "10", "6"], {"kind": "sampled", "counts": [12, 10, 6]}),
    "traffic": (["traffic", "--n", "30", "--steps", "3", "--seed", "5"], {"n": 30, "steps": 3, "seed": 5, "d": None}),
}


@pytest.mark.parametrize("command", sorted(JSON_RUNS))
def test_every_json_output_carries_the_version_and_the_inputs(tmp_path: Path, command: str) -> None:
    args, echoed = JSON_RUNS[command]
    completed = _cli(tmp_path, *args, "--json")
    assert completed.returncode == 0, completed.stderr
    record = json.loads(completed.stdout)
    assert record["motionlab_version"] == VERSION and record["command"] == command
    assert {key: record["inputs"][key] for key in echoed} == echoed
    assert not {"json", "verbose", "quiet", "handler", "command"} & set(record["inputs"])


def test_a_saved_result_carries_the_same_envelope(tmp_path: Path) -> None:
    completed = _cli(tmp_path, "plan", "--scenario", "empty", "--seed", "4", "--time", "2", "--out", "run", "--json")
    assert completed.returncode == 0, completed.stderr
    assert json.loads((tmp_path / "run" / "result.json").read_text(encoding="utf-8")) == json.loads(completed.stdout)
    assert {"result.json", "view.html"} == set(_files_under(tmp_path / "run"))


def _stderr_on_a_terminal(cwd: Path, *args: str) -> str:
    """Run ``motionlab ARGS`` with stderr on a pseudo-terminal and return what it drew there."""
    leader, follower = pty.openpty()
    fcntl.ioctl(follower, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))  # 24 rows, 100 columns
    try:
        process = subprocess.Popen([sys.executable, "-m", "motionlab.scenarios.cli", *args], cwd=cwd, stdout=subprocess.DEVNULL, stderr=follower)
        os.close(follower)
        chunks = []
        while True:
            try:
                chunk = os.read(leader, 4096)
            except OSError:  # the child closed the terminal
                break
            if not chunk:
                break
            chunks.append(chunk)
        assert process.wait(timeout=120) == 0
    finally:
        os.close(leader)
    return b"".join(chunks).decode("utf-8", errors="replace")


SLICES = ["cobstacle", "sampled", "--counts", "12", "10", "7", "--json"]


def test_progress_bar_on_a_terminal(tmp_path: Path) -> None:
    drawn = _stderr_on_a_terminal(tmp_path, *SLICES)
    assert re.search(r"sampled grid: 100%\|.*\| 7/7", drawn), drawn


@pytest.mark.parametrize("where", ["before", "after"])
def test_quiet_before_or_after_the_command_draws_no_progress_bar(tmp_path: Path, where: str) -> None:
    assert "%|" not in _stderr_on_a_terminal(tmp_path, *(["-q", *SLICES] if where == "before" else [*SLICES, "-q"]))


def test_no_progress_bar_off_a_terminal(tmp_path: Path) -> None:
    piped = _cli(tmp_path, *SLICES)
    assert piped.returncode == 0 and piped.stderr == ""


BAD_FILES = {
    "a missing field": ('name = "x"\n[robot]\nkind = "disks"\n', "workspace: missing (expected [xmin, ymin, xmax, ymax])"),
    "an unknown robot": ('name = "x"\nworkspace = [0, 0, 1, 1]\n[robot]\nkind = "wheels"\n', "robot.kind: expected one of disks, diff_drive, got 'wheels'"),
    "a boolean radius": (
        'name = "x"\nworkspace = [0, 0, 1, 1]\n[robot]\nkind = "disks"\nradii = [true]\nstart = [[0.5, 0.5]]\ngoal = [[0.5, 0.5]]\n',
        "robot.radii",
    ),
    "malformed TOML": ("robot = [\n", "malformed TOML"),
}


def _refusal_loads_nothing_heavy(words: list[str], message: str) -> None:
    """``motionlab WORDS`` exits 2, its error line starting with ``message``, having imported none of the ``HEAVY`` modules."""
    code = (
        "import sys\n"
        "from motionlab.scenarios.cli import main\n"
        f"rc = main({words!r})\n"
        f"print('rc', rc, sorted(name for name in {HEAVY!r} if name in sys.modules))\n"
    )
    completed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.strip().splitlines()[-1] == "rc 2 []"
    assert completed.stderr.startswith(f"motionlab {words[0]}: error: {message}")


@pytest.mark.parametrize("command", ["plan --scenario", "bench --seeds 1 --time 0.1 --scenarios", "ddrive --scenario"])
@pytest.mark.parametrize("case", BAD_FILES)
def test_a_bad_scenario_file_is_refused_before_heavy_modules_load(tmp_path: Path, command: str, case: str) -> None:
    """The file is read before OMPL, numba, fcl and the plotting are imported: they took 2.4 s (plan), about 3 s
    (bench) and 0.8 s (ddrive) before a typo was named."""
    text, message = BAD_FILES[case]
    path = tmp_path / "bad.toml"
    path.write_text(text)
    _refusal_loads_nothing_heavy([*command.split(), str(path)], f"{path}: {message}")


def test_a_bad_bug_world_is_refused_before_the_plotting_loads(tmp_path: Path) -> None:
    """matplotlib and trimesh (for the figure and the page) took 1.5 s to import before the typo was named."""
    path = tmp_path / "bad.world"
    path.write_text("bounds 0 0 10 10\nstrat 1 1\n")
    _refusal_loads_nothing_heavy(["bug", "--algorithm", "bug1", "--world", str(path)], "bad.world:2: unknown keyword 'strat'")


def test_a_bad_gripper_environment_is_refused_before_scipy_loads(tmp_path: Path) -> None:
    """scipy.ndimage (for the components) was imported before the file was read."""
    path = tmp_path / "bad.env"
    path.write_text("1 2 3\n")
    _refusal_loads_nothing_heavy(["cspace", str(path)], f"{path}:1: expected 5 numbers")
