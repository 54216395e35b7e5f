"""Scenario and room files: a value of the wrong kind is named for what it is, not read as a count, and sizes
below ``MIN_RELATIVE_SIZE`` of the workspace's diagonal are refused naming the field and the smallest accepted value."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from motionlab.geometry.errors import ScenarioFileError
from motionlab.geometry.validation import MIN_RELATIVE_SIZE
from motionlab.scenarios.ddrive.room import ROOM_FILE, load_ddrive_scenario
from motionlab.scenarios.problems.toml_format import load_scenario

DISKS = """
workspace = [0.0, 0.0, 2.0, 1.0]
[robot]
kind = "disks"
radii = [0.1]
start = [[0.2, 0.2]]
goal = [[1.8, 0.8]]
[[obstacles]]
rect = [0.9, 0.0, 1.1, 0.4]
[[obstacles]]
circle = [1.0, 0.8, 0.1]
[[obstacles]]
box = [0.5, 0.5, 0.1, 0.05, 0.3]
[[obstacles]]
polygon = [[1.4, 0.4], [1.6, 0.4], [1.5, 0.6]]
"""
DISKS_DIAGONAL = math.hypot(2.0, 1.0)
ROOM = ROOM_FILE.read_text(encoding="utf-8")
ROOM_DIAGONAL = math.hypot(5.0, 3.0)


def _load(tmp_path: Path, text: str, old: str, new: str) -> str:
    assert old in text
    path = tmp_path / "s.toml"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    with pytest.raises(ScenarioFileError) as error:
        (load_ddrive_scenario if text is ROOM else load_scenario)(path)
    message = str(error.value)
    assert message.startswith(f"{path}: ")
    return message.removeprefix(f"{path}: ")


@pytest.mark.parametrize(
    ("text", "old", "new", "expected"),
    [
        (DISKS, "workspace = [0.0, 0.0, 2.0, 1.0]", "workspace = 7", "workspace: expected 4 numbers in a list, got the number 7"),
        (ROOM, "workspace = [0.0, 0.0, 5.0, 3.0]", "workspace = 7", "workspace: expected 4 numbers in a list, got the number 7"),
        (DISKS, "rect = [0.9, 0.0, 1.1, 0.4]", "rect = 4.5", "obstacles[0].rect: expected 4 numbers in a list, got the number 4.5"),
        (DISKS, "circle = [1.0, 0.8, 0.1]", 'circle = "3"', "obstacles[1].circle: expected 3 numbers in a list, got the string '3'"),
        (DISKS, "box = [0.5, 0.5, 0.1, 0.05, 0.3]", "box = {x = 5}", "obstacles[2].box: expected 5 numbers in a list, got a table {'x': 5}"),
        (DISKS, "box = [0.5, 0.5, 0.1, 0.05, 0.3]", "box = true", "obstacles[2].box: expected 5 numbers in a list, got the boolean true"),
        (DISKS, "start = [[0.2, 0.2]]", "start = 7", "robot.start: expected 1 points of 2 coordinates (2 numbers), got the number 7"),
        (ROOM, "start = [0.0, 0.0, 0.0]", "start = 3", "robot.start: expected [x, y, theta], got the number 3"),
        (ROOM, "goal = [3.2, 1.3]", "goal = 3", "robot.goal: expected [x, y, theta] or [x, y], got the number 3"),
    ],
)
def test_a_value_of_another_kind_is_named_for_what_it_is(tmp_path: Path, text: str, old: str, new: str, expected: str) -> None:
    assert _load(tmp_path, text, old, new) == expected


def _bound(message: str) -> float:
    return float(re.search(r"at least (\S+)", message).group(1))  # type: ignore[union-attr]


@pytest.mark.parametrize(
    ("text", "diagonal", "old", "new", "field"),
    [
        (DISKS, DISKS_DIAGONAL, "radii = [0.1]", "radii = [{}]", r"robot\.radii\[0\]: expected a radius"),
        (DISKS, DISKS_DIAGONAL, "circle = [1.0, 0.8, 0.1]", "circle = [1.0, 0.8, {}]", r"obstacles\[1\]\.circle: expected a radius"),
        (DISKS, DISKS_DIAGONAL, "box = [0.5, 0.5, 0.1, 0.05, 0.3]", "box = [0.5, 0.5, 0.1, {}, 0.3]", r"obstacles\[2\]\.box: expected half-extents"),
        (DISKS, DISKS_DIAGONAL, "rect = [0.9, 0.0, 1.1, 0.4]", "rect = [0.9, 0.0, 1.1, {}]", r"obstacles\[0\]\.rect: expected a width and height"),
        (DISKS, DISKS_DIAGONAL, "polygon = [[1.4, 0.4], [1.6, 0.4], [1.5, 0.6]]", "polygon = [[0.0, 0.0], [{0}, 0.0], [0.0, {0}]]",
         r"obstacles\[3\]\.polygon: expected a bounding-box diagonal"),
        (ROOM, ROOM_DIAGONAL, "footprint = [[-0.25, -0.25], [0.3, -0.25], [0.35, 0.0], [0.3, 0.25], [-0.25, 0.25]]",
         "footprint = [[-{0}, -{0}], [{0}, -{0}], [{0}, {0}], [-{0}, {0}]]", r"robot\.footprint: expected a bounding-box diagonal"),
    ],
)
def test_a_size_below_the_workspace_scale_is_refused_and_the_named_bound_loads(
    tmp_path: Path, text: str, diagonal: float, old: str, new: str, field: str
) -> None:
    message = _load(tmp_path, text, old, new.format("1e-9"))
    assert re.match(rf"{field} of at least \S+ \(1e-07 of the workspace's diagonal {diagonal:.6g}\), got ", message), message
    bound = _bound(message)
    assert MIN_RELATIVE_SIZE * diagonal <= bound <= 1.01 * MIN_RELATIVE_SIZE * diagonal


@pytest.mark.parametrize(("old", "new"), [("radii = [0.1]", "radii = [{}]"), ("circle = [1.0, 0.8, 0.1]", "circle = [1.0, 0.8, {}]")])
def test_the_named_bound_itself_loads(tmp_path: Path, old: str, new: str) -> None:
    bound = _bound(_load(tmp_path, DISKS, old, new.format("1e-300")))
    path = tmp_path / "ok.toml"
    path.write_text(DISKS.replace(old, new.format(repr(bound))).replace("start = [[0.2, 0.2]]", "start = [[0.2, 0.7]]"), encoding="utf-8")
    assert load_scenario(path).name == "ok"
