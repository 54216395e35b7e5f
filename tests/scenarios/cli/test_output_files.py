"""Every file a command writes is checked before any work starts: anything but a regular file at its name is refused.

The oracle of which names must be checked is what each command really writes: a first run into an empty
``--out`` lists its files; then, for each of them, a directory, a FIFO or a symlink to a directory is put at
that name in a fresh ``--out``, and the command must refuse it up front (exit 2, one line naming ``--out`` and
the file) and leave the directory exactly as it was.
"""

from __future__ import annotations

import logging
import os
import signal
import socket
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from types import FrameType

import pytest

from motionlab.geometry.errors import InputError
from motionlab.scenarios.cli import main
from motionlab.scenarios.cli.conventions import checked_file, checked_outputs
from motionlab.scenarios.gripper.env import DATA_DIR

BENCH = ["bench", "--scenarios", "empty", "--planners", "rrt", "--seeds", "1", "--time", "0.2", "--jobs", "1"]

WRITERS = {
    "plan": ["plan", "--scenario", "empty", "--time", "1"],  # unseeded: OMPL takes one seed per process
    "ddrive": ["ddrive", "--res", "0.2"],
    "cspace": ["cspace", str(DATA_DIR / "gripper_disconnected.env"), "--res", "24"],
    "traffic": ["traffic", "--n", "30", "--steps", "3", "--no-gif"],
    "cobstacle": ["cobstacle", "sampled", "--counts", "12", "10", "6"],
    "bug": ["bug", "--world", "trap", "--algorithm", "bug2"],
    "bench": BENCH,
}
"""Every command that writes files, with its cheapest inputs (each run exits 0)."""


def _tree(root: Path) -> list[tuple[str, str]]:
    """Every path under ``root`` (symlinks not followed) with its content, or its kind if it is not a regular file."""
    def content(path: Path) -> str:
        if path.is_symlink():
            return f"-> {os.readlink(path)}"
        return path.read_text(encoding="utf-8", errors="replace") if path.is_file() else "directory" if path.is_dir() else "other"

    return sorted((str(path.relative_to(root)), content(path)) for path in root.rglob("*"))


class Hung(Exception):
    """A command still ran when its deadline passed."""


@contextmanager
def _deadline(seconds: int) -> Iterator[None]:
    """Fail instead of hanging: writing into a FIFO that nobody reads blocks for ever (SIGALRM after ``seconds``)."""
    def expire(signum: int, frame: FrameType | None) -> None:
        raise Hung(f"still running after {seconds} s (blocked on a FIFO?)")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def _files_under(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file())


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> Callable[[str], list[str]]:
    """A command's files (paths relative to ``--out``), as a real run into an empty ``--out`` writes them (run once)."""
    root = tmp_path_factory.mktemp("written")
    files: dict[str, list[str]] = {}

    def of(command: str) -> list[str]:
        if command not in files:
            assert main(["-q", *WRITERS[command], "--out", str(root / command)]) == 0
            files[command] = _files_under(root / command)
        return files[command]

    return of


def _directory(path: Path, elsewhere: Path) -> None:
    path.mkdir()


def _fifo(path: Path, elsewhere: Path) -> None:
    os.mkfifo(path)


def _symlink_to_directory(path: Path, elsewhere: Path) -> None:
    elsewhere.mkdir()
    path.symlink_to(elsewhere, target_is_directory=True)


BLOCKERS: dict[str, tuple[Callable[[Path, Path], None], str]] = {
    "directory": (_directory, "a directory"),
    "fifo": (_fifo, "a FIFO"),
    "symlink-to-directory": (_symlink_to_directory, "a directory"),
}
"""How to put a non-regular file at an output name, and how the error calls it."""


@pytest.mark.parametrize("blocker", sorted(BLOCKERS))
@pytest.mark.parametrize("command", sorted(WRITERS))
def test_a_non_regular_file_at_any_output_name_is_refused_before_any_work(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], caplog: pytest.LogCaptureFixture,
    written: Callable[[str], list[str]], command: str, blocker: str,
) -> None:
    make, kind = BLOCKERS[blocker]
    assert written(command)
    for number, name in enumerate(written(command)):
        out, elsewhere = tmp_path / f"out{number}", tmp_path / f"elsewhere{number}"
        (out / name).parent.mkdir(parents=True)
        make(out / name, elsewhere)
        before = _tree(out)
        caplog.clear()
        with _deadline(30):
            assert main(["-v", *WRITERS[command], "--out", str(out)]) == 2, name
        err = capsys.readouterr().err
        assert err == f"motionlab {command}: error: --out: {out / name} is {kind}; expected a regular file there, or nothing\n"
        assert _tree(out) == before  # nothing written, nothing removed
        assert not elsewhere.exists() or not any(elsewhere.iterdir())
        stages = [r.getMessage() for r in caplog.records if r.name.startswith("motionlab.") and r.levelno == logging.INFO]
        assert stages == [], name  # no stage of the work ran


@pytest.mark.parametrize("command", sorted(WRITERS))
def test_a_regular_file_at_every_output_name_is_overwritten(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], written: Callable[[str], list[str]], command: str
) -> None:
    names = written(command)
    stale = [name for name in names if name != "results.jsonl"]  # bench only appends to it: its old bytes stay
    for name in stale:
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text("stale", encoding="utf-8")
    assert main(["-q", *WRITERS[command], "--out", str(tmp_path)]) == 0, capsys.readouterr().err
    assert _files_under(tmp_path) == names
    assert [name for name in stale if (tmp_path / name).read_bytes() == b"stale"] == []


def test_a_file_where_bench_wants_its_log_directory_is_refused_before_any_work(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    out.mkdir()
    os.mkfifo(out / "logs")
    assert main([*BENCH, "--out", str(out)]) == 2
    assert capsys.readouterr().err == f"motionlab bench: error: --out: {out / 'logs'} exists and is not a directory\n"
    assert _tree(out) == [("logs", "other")]


@pytest.mark.parametrize("dask", [[], ["--dask", "tcp://127.0.0.1:9"]], ids=["no-dask", "remote-dask"])
@pytest.mark.parametrize("exists", [True, False], ids=["existing-out", "new-out"])
def test_a_dashboard_usage_error_leaves_the_directory_as_it_was(tmp_path: Path, capsys: pytest.CaptureFixture[str], dask: list[str], exists: bool) -> None:
    out = tmp_path / "out"
    if exists:
        out.mkdir()
        (out / "notes.txt").write_text("mine", encoding="utf-8")
    before = _tree(tmp_path)
    assert main([*BENCH, *dask, "--dask-dashboard", "--out", str(out)]) == 2
    assert capsys.readouterr().err.startswith("motionlab bench: error: --dask-dashboard: only with --dask local")
    assert _tree(tmp_path) == before  # no results.csv, no lock file, no directory


@pytest.mark.parametrize("blocker", ["fifo", "device"])
def test_plan_view_at_a_fifo_or_device_is_refused_before_planning(tmp_path: Path, capsys: pytest.CaptureFixture[str], blocker: str) -> None:
    view = tmp_path / "view.html"
    if blocker == "fifo":
        os.mkfifo(view)
    else:
        view.symlink_to("/dev/null")
    before = _tree(tmp_path)
    with _deadline(30):
        assert main(["plan", "--scenario", "empty", "--time", "1", "--view", str(view)]) == 2
    kind = "a FIFO" if blocker == "fifo" else "a character device"
    assert capsys.readouterr().err == f"motionlab plan: error: --view: {view} is {kind}; expected a regular file there, or nothing\n"
    assert _tree(tmp_path) == before


def test_plan_view_at_an_existing_regular_file_overwrites_it(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    view = tmp_path / "view.html"
    view.write_text("stale", encoding="utf-8")
    assert main(["-q", "plan", "--scenario", "empty", "--time", "1", "--view", str(view)]) == 0, capsys.readouterr().err
    page = view.read_text(encoding="utf-8")
    assert "stale" not in page and "<html" in page.lower()


def test_plan_view_into_missing_directories_creates_them(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # The up-front check finds that they can be created; the page used to fail after planning ("does not exist").
    view = tmp_path / "new" / "deeper" / "view.html"
    assert main(["-q", "plan", "--scenario", "empty", "--time", "1", "--view", str(view)]) == 0, capsys.readouterr().err
    assert "<html" in view.read_text(encoding="utf-8").lower()


def test_checked_outputs_names_each_kind_of_non_regular_file(tmp_path: Path) -> None:
    with socket.socket(socket.AF_UNIX) as server:
        server.bind(str(tmp_path / "socket"))
        os.mkfifo(tmp_path / "fifo")
        (tmp_path / "dir").mkdir()
        (tmp_path / "to-null").symlink_to("/dev/null")
        (tmp_path / "to-fifo").symlink_to(tmp_path / "fifo")
        (tmp_path / "loop").symlink_to(tmp_path / "loop")
        expected = {"socket": "is a socket", "fifo": "is a FIFO", "dir": "is a directory", "to-null": "is a character device",
                    "to-fifo": "is a FIFO", "loop": "cannot write"}
        for name, message in expected.items():
            with pytest.raises(InputError, match=rf"^--out: .*{message}"):
                checked_outputs(tmp_path, ["fine", name], "--out")


def test_checked_outputs_accepts_missing_regular_and_dangling_names(tmp_path: Path) -> None:
    (tmp_path / "regular").write_text("x", encoding="utf-8")
    (tmp_path / "dangling").symlink_to(tmp_path / "nowhere")
    before = _tree(tmp_path)
    assert checked_outputs(tmp_path, ["missing", "regular", "dangling", "sub/missing"], "--out") == tmp_path
    assert checked_outputs(tmp_path / "not-yet", ["a", "logs/b"], "--out") == tmp_path / "not-yet"
    assert _tree(tmp_path) == before


def test_checked_file_refuses_a_fifo_and_accepts_a_regular_file(tmp_path: Path) -> None:
    os.mkfifo(tmp_path / "fifo")
    (tmp_path / "page.html").write_text("x", encoding="utf-8")
    with pytest.raises(InputError, match=r"^--view: .*fifo is a FIFO; expected a regular file there, or nothing$"):
        checked_file(tmp_path / "fifo", "--view")
    assert checked_file(tmp_path / "page.html", "--view") == tmp_path / "page.html"
