"""Every command treats ``--out DIR`` the same way: a missing directory is created, a file is a one-line error."""

from __future__ import annotations

from pathlib import Path

import pytest

from motionlab.scenarios.cli import main
from motionlab.scenarios.cli.output_dir import output_directory

COMMANDS = {
    "bug": (["bug", "--world", "enclosed", "--algorithm", "bug1"], "bug_enclosed_bug1.png"),
    "cobstacle": (["cobstacle", "polygon"], "cobstacle_polygon.png"),
    "ddrive": (["ddrive", "--res", "0.2", "--headings", "4"], "path.png"),
}


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_missing_nested_directory_is_created(capsys: pytest.CaptureFixture[str], tmp_path: Path, command: str) -> None:
    argv, written = COMMANDS[command]
    out = tmp_path / "new" / "nested"
    assert main([*argv, "--out", str(out)]) in (0, 1)  # ddrive exits 1 when unsolved; files are still written
    assert (out / written).stat().st_size > 1000


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_existing_file_is_a_one_line_error(capsys: pytest.CaptureFixture[str], tmp_path: Path, command: str) -> None:
    argv, _ = COMMANDS[command]
    blocker = tmp_path / "file.txt"
    blocker.write_text("not a directory", encoding="utf-8")
    assert main([*argv, "--out", str(blocker)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"--out: {blocker} exists and is not a directory" in err


def test_helper_returns_the_created_directory(tmp_path: Path) -> None:
    target = tmp_path / "a" / "b"
    assert output_directory(target) == target and target.is_dir()
    assert output_directory(target) == target  # an existing directory is fine
