"""Gripper environment files: the robot's base and link lengths, then obstacle boxes.

Format (plain text, whitespace-separated numbers, one record per line)::

    # comment lines and blank lines are ignored; so is anything after '#'
    robot_x robot_y length_j12 length_j23 0     <- first record: the robot
    x y extent_x extent_y orientation           <- every later record: one obstacle box

Extents are half-widths and the orientation is in radians, counter-clockwise
from the world x axis. Errors name the file, the line and what was expected.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from motionlab.geometry.errors import GripperEnvError
from motionlab.planning.gripper.grid import GripperEnv
from motionlab.robots.gripper import Gripper

DATA_DIR = Path(__file__).resolve().parent / "data"
"""Where the sample environment files ``gripper_*.env`` live."""

ROBOT_COLUMNS = ("robot_x", "robot_y", "length_j12", "length_j23", "0")
OBSTACLE_COLUMNS = ("x", "y", "extent_x", "extent_y", "orientation")
_POSITIVE = {"length_j12", "length_j23", "extent_x", "extent_y"}


def _parse_record(tokens: list[str], columns: tuple[str, ...], where: str) -> list[float]:
    if len(tokens) != len(columns):
        raise GripperEnvError(
            f"{where}: expected {len(columns)} numbers ({' '.join(columns)}), got {len(tokens)}"
        )
    values = []
    for token, column in zip(tokens, columns):
        try:
            value = float(token)
        except ValueError:
            raise GripperEnvError(f"{where}: column '{column}': expected a number, got {token!r}") from None
        if not math.isfinite(value):
            raise GripperEnvError(f"{where}: column '{column}': expected a finite number, got {token!r}")
        if column in _POSITIVE and value <= 0.0:
            raise GripperEnvError(f"{where}: column '{column}': expected a positive number, got {token!r}")
        if column == "0" and value != 0.0:
            raise GripperEnvError(f"{where}: column 5: expected 0 on the robot line, got {token!r}")
        values.append(value)
    return values


def parse_gripper_env(text: str, source: str = "<string>") -> GripperEnv:
    """Parse the text of an environment file; ``source`` names it in errors.

    Raises
    ------
    GripperEnvError
        On a wrong column count, a non-number, NaN/inf, a non-positive length or
        extent, or a file without a robot line; the message is ``source:line: ...``.
    """
    records = []
    for number, line in enumerate(text.splitlines(), start=1):
        tokens = line.split("#", 1)[0].split()
        if tokens:
            records.append((number, tokens))
    if not records:
        raise GripperEnvError(
            f"{source}: empty file: expected a first line '{' '.join(ROBOT_COLUMNS)}'"
        )
    robot_line, robot_tokens = records[0]
    x, y, length_12, length_23, _ = _parse_record(robot_tokens, ROBOT_COLUMNS, f"{source}:{robot_line}")
    rows = [_parse_record(tokens, OBSTACLE_COLUMNS, f"{source}:{n}") for n, tokens in records[1:]]
    names = tuple(f"obstacle {k} (line {n})" for k, (n, _) in enumerate(records[1:]))
    return GripperEnv(
        Gripper(x, y, length_12, length_23),
        np.array(rows, dtype=float).reshape(-1, 5),
        names,
        Path(source).stem,
    )


def load_gripper_env(path: str | Path) -> GripperEnv:
    """Read an environment file.

    Raises
    ------
    FileNotFoundError
        If ``path`` does not exist (the message names it).
    GripperEnvError
        On malformed content (see ``parse_gripper_env``) or undecodable bytes.
    """
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such environment file")
    if path.is_dir():
        raise IsADirectoryError(f"{path}: is a directory, expected an environment file")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as error:
        raise GripperEnvError(f"{path}: expected UTF-8 text ({error.reason} at byte {error.start})") from None
    return parse_gripper_env(text, str(path))


def sample_env_paths() -> list[Path]:
    """The sample environment files shipped in ``scenarios/gripper/data``, sorted by name."""
    return sorted(DATA_DIR.glob("gripper_*.env"))
