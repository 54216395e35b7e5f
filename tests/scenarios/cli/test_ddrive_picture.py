"""``motionlab ddrive --out`` in rooms too large or too cluttered for the fixed C-obstacle picture grid: the run goes on."""

from __future__ import annotations

import json
from pathlib import Path

from motionlab.scenarios.ddrive.room import ROOM_FILE

ROOM = ROOM_FILE.read_text(encoding="utf-8")
OMPL = ["--planner", "rrtconnect", "--seed", "1", "--time", "5"]


def _room(tmp_path: Path, workspace: str, goal: str, extra: str = "") -> Path:
    text = ROOM.replace("workspace = [0.0, 0.0, 5.0, 3.0]", f"workspace = {workspace}").replace("goal = [3.2, 1.3]", f"goal = {goal}")
    path = tmp_path / "room.toml"
    path.write_text(text + extra, encoding="utf-8")
    return path


def test_a_large_room_gets_a_coarser_picture_not_a_refusal(cli, tmp_path: Path) -> None:
    """300 x 200: the fixed 0.1 grid needed ~80 GiB, so the run was refused (exit 2) before planning."""
    room = _room(tmp_path, "[0.0, 0.0, 300.0, 200.0]", "[250.0, 150.0]")
    completed = cli("ddrive", "--scenario", str(room), *OMPL, "--out", str(tmp_path / "out"))
    assert completed.returncode == 0, completed.stderr
    assert completed.stderr == ""
    assert {p.name for p in (tmp_path / "out").iterdir()} == {"result.json", "path.png", "cobstacles.png", "view.html"}
    assert json.loads((tmp_path / "out" / "result.json").read_text())["status"] == "solved"


def test_a_cluttered_room_skips_the_picture_with_one_warning(cli, tmp_path: Path) -> None:
    """600 pillars: even an 8 x 8 picture grid is over its budget, so the picture is skipped, the rest written."""
    pillars = "".join(
        f'\n[[obstacles]]\nname = "p{i}_{j}"\ncircle = [{5.0 + 1.2 * i:.1f}, {1.0 + 1.2 * j:.1f}, 0.05]\n' for i in range(30) for j in range(20)
    )
    room = _room(tmp_path, "[0.0, 0.0, 45.0, 30.0]", "[42.0, 27.0]", pillars)
    completed = cli("-q", "ddrive", "--scenario", str(room), *OMPL, "--out", str(tmp_path / "out"))
    assert completed.returncode == 0, completed.stderr
    lines = completed.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("WARNING motionlab.ddrive: no C-obstacle picture (cobstacles.png"), completed.stderr
    assert "605 obstacles" in lines[0]
    assert {p.name for p in (tmp_path / "out").iterdir()} == {"result.json", "path.png", "view.html"}
    assert "cobstacles" not in completed.stdout
