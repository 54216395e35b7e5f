"""Through the CLI: a number where a list is expected, and a size too small to mean anything, exit 2 naming the field."""

from __future__ import annotations

from pathlib import Path

import pytest

from motionlab.scenarios.cli import main
from motionlab.scenarios.ddrive.room import ROOM_FILE

ROOM = ROOM_FILE.read_text(encoding="utf-8")


@pytest.mark.parametrize(
    ("command", "old", "new", "message"),
    [
        ("plan", "workspace = [0.0, 0.0, 5.0, 3.0]", "workspace = 7", "workspace: expected 4 numbers in a list, got the number 7"),
        ("ddrive", "workspace = [0.0, 0.0, 5.0, 3.0]", "workspace = 7", "workspace: expected 4 numbers in a list, got the number 7"),
        ("ddrive", "wheel_radius = 0.2", "wheel_radius = 1e-300",
         "robot.wheel_radius: expected a length of at least 7.82e-08 (1e-07 of the footprint's diagonal 0.781025), got 1e-300"),
        ("ddrive", "wheel_base = 0.4", "wheel_base = 1e-300",
         "robot.wheel_base: expected a length of at least 7.82e-08 (1e-07 of the footprint's diagonal 0.781025), got 1e-300"),
    ],
)
def test_one_line_exit_2_naming_the_field(capsys: pytest.CaptureFixture[str], tmp_path: Path, command: str, old: str, new: str, message: str) -> None:
    assert old in ROOM
    path = tmp_path / "room.toml"
    path.write_text(ROOM.replace(old, new, 1), encoding="utf-8")
    assert main([command, "--scenario", str(path), "--json"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"motionlab {command}: error: {path}: {message}"
