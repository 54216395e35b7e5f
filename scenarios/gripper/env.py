"""Gripper environment files: the robot's base and link lengths, then obstacle boxes.

Format (plain text, whitespace-separated numbers, one record per line)::

    # orientation: degrees                      <- optional header: degrees or radians
    # comment lines and blank lines are ignored; so is anything after '#'
    robot_x robot_y length_j12 length_j23 0     <- first record: the robot
    x y extent_x extent_y orientation           <- every later record: one obstacle box

Extents are half-widths; the orientation is counter-clockwise from the world
x axis. Its unit is explicit when the caller passes one (the CLI's
``--degrees``) or the file has the header line ``# orientation: degrees``
(or ``radians``) before its first record; otherwise it is radians, and every
orientation with |angle| > 2 pi gets a warning naming its line, since such a
file most likely meant degrees. Numbers are plain decimals within +-1e6 (not
``nan`` or ``inf``). Errors name the file, the line and what was expected.

The sample files are built in by name (``BUILTIN_ENVS``: ``empty``,
``one_box``, ``cluttered``, ``disconnected``); ``resolve_gripper_env`` takes
a name or a path.
"""

from __future__ import annotations

import logging
import math
import re
from pathlib import Path
from typing import Literal

import numpy as np

from motionlab.geometry.errors import GripperEnvError, InputError
from motionlab.geometry.validation import bounded_float, decimal_number, meaningful_length
from motionlab.planning.gripper.grid import GripperEnv
from motionlab.robots.gripper import PALM_WIDTH, Gripper
from motionlab.scenarios.problems.input_file import input_path, input_text, read_input_text

DATA_DIR = Path(__file__).resolve().parent / "data"
"""Where the sample environment files ``gripper_*.env`` live."""

logger = logging.getLogger(__name__)

OrientationUnit = Literal["radians", "degrees"]

BUILTIN_ENVS = {path.stem.removeprefix("gripper_"): path for path in sorted(DATA_DIR.glob("gripper_*.env"))}
"""Built-in environment name -> its file: ``empty``, ``one_box``, ``cluttered``, ``disconnected``."""

UNIT_HEADER = re.compile(r"#\s*orientation\s*:\s*([^\s#]+)\s*(#.*)?$", re.IGNORECASE)
"""The header line that declares the orientation unit, ``# orientation: degrees`` (or ``radians``), maybe with a comment after it."""

MAX_OBSTACLES = 10_000
"""Most obstacle records a file may hold: refused before any number is parsed. The grid's cost grows
with resolution x obstacles (``grid.cspace_cost``); course environments hold tens."""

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
            value = bounded_float(decimal_number(token, f"column '{column}'"), f"column '{column}'")
        except InputError as error:
            raise GripperEnvError(f"{where}: {error}") from None
        if column in _POSITIVE and value <= 0.0:
            raise GripperEnvError(f"{where}: column '{column}': expected a positive number, got {token!r}")
        if column in _POSITIVE:
            try:
                meaningful_length(value, f"column '{column}'", PALM_WIDTH, "the palm's width")
            except InputError as error:
                raise GripperEnvError(f"{where}: {error}") from None
        if column == "0" and value != 0.0:
            raise GripperEnvError(f"{where}: column 5: expected 0 on the robot line, got {token!r}")
        values.append(value)
    return values


def _declared_unit(lines: list[str], source: str) -> tuple[OrientationUnit, int] | None:
    """The unit the header line declares, with its line number; the header must come before the first record, once."""
    headers: list[tuple[str, int]] = []
    first_record = None
    for number, line in enumerate(lines, start=1):
        match = UNIT_HEADER.match(line.strip())
        if match:
            headers.append((match.group(1), number))
            if first_record is not None:
                raise GripperEnvError(f"{source}:{number}: orientation header: expected it before the first record (line {first_record})")
        elif first_record is None and line.split("#", 1)[0].strip():
            first_record = number
    if not headers:
        return None
    if len(headers) > 1:
        raise GripperEnvError(f"{source}:{headers[1][1]}: orientation header: expected one, already given on line {headers[0][1]}")
    unit, number = headers[0][0].lower(), headers[0][1]
    if unit not in ("radians", "degrees"):
        raise GripperEnvError(f"{source}:{number}: orientation unit: expected 'degrees' or 'radians', got {headers[0][0]!r}")
    return unit, number  # type: ignore[return-value]


def _orientation_unit(lines: list[str], source: str, unit: OrientationUnit | None) -> OrientationUnit | None:
    """The explicit unit: the caller's, else the header's; None when neither says."""
    if unit is not None and unit not in ("radians", "degrees"):
        raise InputError(f"orientation unit: expected 'radians' or 'degrees', got {unit!r}")
    declared = _declared_unit(lines, source)
    if declared is not None and unit is not None and declared[0] != unit:
        raise GripperEnvError(
            f"{source}:{declared[1]}: orientation unit: the file says {declared[0]} but {unit} was asked for"
        )
    return unit if unit is not None else (None if declared is None else declared[0])


def parse_gripper_env(text: str, source: str = "<string>", unit: OrientationUnit | None = None) -> GripperEnv:
    """Parse the text of an environment file; ``source`` names it in errors.

    Parameters
    ----------
    text
        The file's contents.
    source
        The file name used in errors and warnings.
    unit
        Orientation unit, ``"radians"`` or ``"degrees"``; None takes the file's
        header line, else radians with a warning for every |angle| > 2 pi.

    Returns
    -------
    GripperEnv
        Obstacle orientations in radians.

    Raises
    ------
    GripperEnvError
        On a wrong column count, a non-number, NaN/inf, a non-positive length or
        extent, a file without a robot line, more than ``MAX_OBSTACLES`` obstacles,
        or a header that is unknown, repeated, after the first record or
        contradicts ``unit``; the message is ``source:line: ...``. Naming ``text`` if it is not a string.
    """
    lines = input_text(text, "environment file", GripperEnvError).splitlines()
    explicit = _orientation_unit(lines, source, unit)
    records = []
    for number, line in enumerate(lines, start=1):
        tokens = line.split("#", 1)[0].split()
        if tokens:
            records.append((number, tokens))
    if not records:
        raise GripperEnvError(
            f"{source}: empty file: expected a first line '{' '.join(ROBOT_COLUMNS)}'"
        )
    if len(records) - 1 > MAX_OBSTACLES:
        raise GripperEnvError(f"{source}: {len(records) - 1:,} obstacle records: expected at most {MAX_OBSTACLES:,}")
    robot_line, robot_tokens = records[0]
    x, y, length_12, length_23, _ = _parse_record(robot_tokens, ROBOT_COLUMNS, f"{source}:{robot_line}")
    rows = [_parse_record(tokens, OBSTACLE_COLUMNS, f"{source}:{n}") for n, tokens in records[1:]]
    for (number, _), row in zip(records[1:], rows):
        if explicit is None and abs(row[4]) > 2.0 * math.pi:
            logger.warning(
                "%s:%d: orientation %g has |angle| > 2 pi and the file declares no unit, so it is read as radians; "
                "if it means degrees, add the header line '# orientation: degrees' or pass --degrees",
                source, number, row[4],
            )
        if explicit == "degrees":
            row[4] = math.radians(row[4])
    names = tuple(f"obstacle {k} (line {n})" for k, (n, _) in enumerate(records[1:]))
    return GripperEnv(
        Gripper(x, y, length_12, length_23),
        np.array(rows, dtype=float).reshape(-1, 5),
        names,
        Path(source).stem,
    )


def load_gripper_env(path: str | Path, unit: OrientationUnit | None = None) -> GripperEnv:
    """Read an environment file; ``unit`` as in ``parse_gripper_env``.

    Raises
    ------
    FileNotFoundError
        If ``path`` does not exist (the message names it).
    GripperEnvError
        Naming ``path`` if it is neither a string nor a path; naming the file, if it is not a regular file
        of at most 16 MiB of UTF-8 text, or on malformed content (see ``parse_gripper_env``).
    """
    text = read_input_text(input_path(path, "environment file", GripperEnvError), "environment file", GripperEnvError)
    return parse_gripper_env(text, str(path), unit)


def sample_env_paths() -> list[Path]:
    """The sample environment files shipped in ``scenarios/gripper/data``, sorted by name."""
    return list(BUILTIN_ENVS.values())


def resolve_gripper_env(name_or_path: str | Path, unit: OrientationUnit | None = None) -> GripperEnv:
    """A built-in environment by name (``BUILTIN_ENVS``), else an environment file by path.

    Raises
    ------
    InputError
        If ``name_or_path`` is neither a string nor a path.
    FileNotFoundError
        If a path names no file, or a bare word is no built-in name (the message lists the names).
    GripperEnvError
        On malformed content (see ``parse_gripper_env``).
    """
    if not isinstance(name_or_path, (str, Path)):
        raise InputError(f"environment: expected a built-in name ({', '.join(BUILTIN_ENVS)}) or a file path, got {type(name_or_path).__name__}")
    text = str(name_or_path)
    if text in BUILTIN_ENVS:
        return load_gripper_env(BUILTIN_ENVS[text], unit)
    path = Path(name_or_path)
    if path.exists() or path.suffix or len(path.parts) > 1:  # a path, even a missing one: say which file is missing
        return load_gripper_env(path, unit)
    raise FileNotFoundError(
        f"{text}: neither a built-in environment ({', '.join(BUILTIN_ENVS)}) nor an environment file"
    )
