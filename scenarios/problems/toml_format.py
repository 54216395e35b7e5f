"""Load scenarios from TOML files (stdlib ``tomllib``).

Format (numbers are examples)::

    name = "example"
    workspace = [0.0, 0.0, 2.0, 1.0]      # xmin, ymin, xmax, ymax
    [robot]
    kind = "disks"
    radii = [0.1, 0.05]
    start = [[0.2, 0.2], [1.8, 0.8]]
    goal  = [[1.8, 0.2], [0.2, 0.8]]
    [[obstacles]]
    rect = [0.9, 0.0, 1.1, 0.4]           # xmin, ymin, xmax, ymax
    [[obstacles]]
    circle = [1.0, 0.8, 0.1]              # cx, cy, r
    [[obstacles]]
    box = [0.5, 0.5, 0.1, 0.05, 0.3]      # cx, cy, half-x, half-y, angle (rad)
    [[obstacles]]
    polygon = [[1.4, 0.4], [1.6, 0.4], [1.5, 0.6]]
    name = "wedge"                        # optional obstacle name

Every error names the file and the offending field, e.g.
``narrow.toml: obstacles[2].box: expected 5 numbers, got 4``.

Limits: the file is a regular file of at most 16 MiB
(``motionlab.scenarios.problems.input_file``); arrays and tables nest at
most ``MAX_NESTING`` deep; numbers are TOML integers or floats (never
strings or booleans), finite and within +-1e6 (``MAX_COORDINATE``); names
and descriptions are strings; at most ``MAX_OBSTACLES`` (10,000) obstacles.
"""

from __future__ import annotations

import json
import math
import re
import tomllib
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any


from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Pose2, Rectangle, Shape, meaningful_polygon
from motionlab.geometry.errors import InputError, ScenarioFileError
from motionlab.geometry.validation import above_floor, bounded_array, described, meaningful_length, short_repr
from motionlab.planning.problem import Scenario
from motionlab.scenarios.problems.input_file import input_path, read_input_text
from motionlab.scenarios.problems.robot_kinds import WORKSPACE, cspace_for, kind_of, parse_robot

MAX_NESTING = 4
"""Deepest nesting of arrays and tables below the top level a scenario file needs:
``obstacles`` (array) > obstacle (table) > ``polygon`` (array) > vertex (array)."""


def _numbers(value: Any, field: str, count: int) -> list[float]:
    """``value`` as a list of ``count`` numbers within ``MAX_COORDINATE``; a non-list is named for what it is."""
    if not isinstance(value, list):
        raise InputError(f"{field}: expected {count} numbers in a list, got {described(value)}")
    if len(value) != count:
        raise InputError(f"{field}: expected {count} numbers, got {len(value)}")
    return [float(v) for v in bounded_array(value, field, (count,))]


def _size(value: float, field: str, extent: float | None, quantity: str) -> float:
    """A size of a shape at least ``MIN_RELATIVE_SIZE`` of ``extent`` (the workspace's diagonal; None: ``MIN_SIZE``)."""
    return meaningful_length(value, field, extent, WORKSPACE, quantity)


def _circle(value: Any, field: str, extent: float | None) -> Shape:
    cx, cy, r = _numbers(value, field, 3)
    if r <= 0:
        raise InputError(f"{field}: expected a positive radius, got {r:g}")
    return Disk(_size(r, field, extent, "a radius"), Pose2(cx, cy))


def _rect(value: Any, field: str, extent: float | None) -> Rectangle:
    xmin, ymin, xmax, ymax = _numbers(value, field, 4)
    if not (xmin < xmax and ymin < ymax):
        raise InputError(f"{field}: expected xmin < xmax and ymin < ymax, got {value}")
    above_floor(min(xmax - xmin, ymax - ymin), field, extent, WORKSPACE, "a width and height")  # up to 2e6: only the floor applies
    return Rectangle(xmin, ymin, xmax, ymax)


def _box(value: Any, field: str, extent: float | None) -> Shape:
    cx, cy, hx, hy, angle = _numbers(value, field, 5)
    if hx <= 0 or hy <= 0:
        raise InputError(f"{field}: expected positive half-extents, got {hx:g}, {hy:g}")
    _size(min(hx, hy), field, extent, "half-extents")
    return OrientedBox(hx, hy, Pose2(cx, cy, angle))


def _polygon(value: Any, field: str, extent: float | None) -> Shape:
    vertices = bounded_array(value, field, (None, 2))
    try:
        polygon = ConvexPolygon(vertices)
    except InputError as error:
        raise InputError(f"{field}: {str(error).removeprefix('polygon: ')}") from None
    meaningful_polygon(polygon.local_vertices, field, extent, WORKSPACE)
    return polygon


OBSTACLE_KINDS: dict[str, Callable[[Any, str, float | None], Shape]] = {
    "rect": _rect,
    "circle": _circle,
    "box": _box,
    "polygon": _polygon,
}
"""Obstacle key in a ``[[obstacles]]`` table -> parser."""


MAX_OBSTACLES = 10_000
"""Most ``[[obstacles]]`` tables in one scenario file, as for a gripper environment. Measured: 10,000
obstacles load and check in ~1.7 s (a room file), 690,000 took 55 s; more are refused at load."""


_OBSTACLE_HEADER = re.compile(r"^[ \t]*\[\[[ \t]*obstacles[ \t]*\]\]", re.MULTILINE)
"""An ``[[obstacles]]`` table header line, counted before parsing."""

_INLINE_OBSTACLE = re.compile(r"""\{[ \t]*["']?(?:circle|rect|box|polygon|name)["']?[ \t]*=""")
"""The start of an inline obstacle table (``{circle = ...}``), counted before parsing."""


def parse_obstacles(tables: Any, field: str = "obstacles", extent: float | None = None) -> tuple[tuple[Shape, ...], tuple[str, ...]]:
    """Parse a list of at most ``MAX_OBSTACLES`` ``[[obstacles]]`` tables into shapes and unique names.

    Every size is at least ``smallest_size(extent)``; ``extent`` is the workspace's diagonal (None: unknown).
    """
    if not isinstance(tables, list):
        raise InputError(f"{field}: expected an array of tables ([[obstacles]]), got {described(tables)}")
    if len(tables) > MAX_OBSTACLES:
        raise InputError(f"{field}: {len(tables):,} obstacles: expected at most {MAX_OBSTACLES:,}")
    shapes, names = [], []
    for i, table in enumerate(tables):
        where = f"{field}[{i}]"
        if not isinstance(table, Mapping):
            raise InputError(f"{where}: expected a table, got {described(table)}")
        unknown = [key for key in table if key != "name" and key not in OBSTACLE_KINDS]
        if unknown:
            raise InputError(f"{where}: unknown keys {', '.join(unknown)}; expected one of {', '.join(OBSTACLE_KINDS)} and optionally name")
        kinds = [key for key in table if key != "name"]
        if len(kinds) != 1:
            raise InputError(
                f"{where}: expected exactly one obstacle kind out of {', '.join(OBSTACLE_KINDS)}, got {', '.join(kinds) or 'none'}"
            )
        kind = kinds[0]
        shapes.append(OBSTACLE_KINDS[kind](table[kind], f"{where}.{kind}", extent))
        names.append(_string(table.get("name", f"{kind}{i}"), f"{where}.name"))
    if len(set(names)) != len(names):
        raise InputError(f"{field}: obstacle names must be unique, got {names}")
    return tuple(shapes), tuple(names)


MAX_NAME_LENGTH = 100
"""Longest scenario name, in characters."""


def _string(value: Any, field: str) -> str:
    if not isinstance(value, str):
        raise InputError(f"{field}: expected a string, got {short_repr(value)}")
    return value


def require_nesting(data: Mapping[str, Any], limit: int = MAX_NESTING) -> None:
    """Raise naming a field of ``data`` whose arrays and tables nest deeper than ``limit`` (checked without recursion)."""
    stack: list[tuple[Any, str, int]] = [(value, key, 1) for key, value in data.items()]
    while stack:
        value, field, depth = stack.pop()
        if not isinstance(value, (list, Mapping)):
            continue
        if depth > limit:
            raise InputError(f"{field}: nested {depth} levels deep; a scenario file needs at most {limit}")
        items = value.items() if isinstance(value, Mapping) else enumerate(value)
        stack += [(item, f"{field}.{key}" if isinstance(value, Mapping) else f"{field}[{key}]", depth + 1) for key, item in items]


def scenario_from_dict(data: Mapping[str, Any], default_name: str) -> Scenario:
    """Build and validate a scenario from parsed TOML data (start/goal collisions included).

    ``data`` must be a table (a ``Mapping``) and ``default_name``, the name when ``data`` gives none, a string
    (a file's stem); anything else is an ``InputError`` naming the argument.
    """
    if not isinstance(data, Mapping):
        raise InputError(f"data: expected a table of scenario fields, got {described(data)}")
    _string(default_name, "default_name")
    unknown = set(data) - {"name", "workspace", "robot", "obstacles", "description"}
    if unknown:
        raise InputError(f"unknown top-level keys: {', '.join(sorted(map(str, unknown)))}")
    if "workspace" not in data:
        raise InputError("workspace: missing (expected [xmin, ymin, xmax, ymax])")
    require_nesting(data)
    name = _string(data.get("name", default_name), "name")
    if len(name) > MAX_NAME_LENGTH:  # it names report rows and output files
        raise InputError(f"name: expected at most {MAX_NAME_LENGTH} characters, got {len(name):,}")
    if not name.strip():  # an empty row label, and bench's files best_.html, logs/.log
        raise InputError(f"name: expected a name with at least one character that is not a space, got {name!r}")
    _string(data.get("description", ""), "description")
    workspace = _rect(data["workspace"], "workspace", None)
    extent = 2.0 * math.hypot(workspace.half_x, workspace.half_y)
    robot, start, goal = parse_robot(data.get("robot"), extent)
    obstacles, names = parse_obstacles(data.get("obstacles", []), extent=extent)
    scenario = Scenario(name, workspace, robot, obstacles, names, start, goal)
    cspace_for(scenario)
    return scenario


def load_scenario(path: str | Path) -> Scenario:
    """Load a scenario TOML file; every error names the file and the field.

    A ``path`` that is neither a string nor a path (``None``, a number) or is empty (which
    pathlib reads as ``.``, the current directory) is an ``InputError`` naming ``path``.
    """
    path = input_path(path, "scenario file", ScenarioFileError)
    text = read_input_text(path, "scenario file", ScenarioFileError)
    tables = len(_OBSTACLE_HEADER.findall(text)) + len(_INLINE_OBSTACLE.findall(text))  # before tomllib: ~35,000 tables/s
    if tables > MAX_OBSTACLES:
        raise ScenarioFileError(f"{path}: obstacles: {tables:,} obstacle tables: expected at most {MAX_OBSTACLES:,}")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ScenarioFileError(f"{path}: malformed TOML: {error}") from None
    except RecursionError:
        raise ScenarioFileError(
            f"{path}: arrays or tables nested too deeply to parse; a scenario file needs at most {MAX_NESTING} levels"
        ) from None
    try:
        return scenario_from_dict(data, default_name=path.stem)
    except InputError as error:
        raise ScenarioFileError(f"{path}: {error}") from None


def _obstacle_table(name: str, shape: Shape) -> dict[str, Any]:
    if isinstance(shape, Disk):
        return {"name": name, "circle": [shape.pose.x, shape.pose.y, shape.radius]}
    if isinstance(shape, Rectangle):
        return {"name": name, "rect": [shape.xmin, shape.ymin, shape.xmax, shape.ymax]}
    if isinstance(shape, OrientedBox):
        return {"name": name, "box": [shape.pose.x, shape.pose.y, shape.half_x, shape.half_y, shape.pose.theta]}
    return {"name": name, "polygon": shape.vertices().tolist()}


def scenario_to_dict(scenario: Scenario) -> dict[str, Any]:
    """A scenario in the file data model above (what ``scenario_from_dict`` reads), for kinds that have a writer."""
    write = kind_of(scenario).write
    if write is None:
        raise TypeError(f"scenario '{scenario.name}': only disk-fleet scenarios have a file writer")
    ws = scenario.workspace
    return {
        "name": scenario.name,
        "workspace": [ws.xmin, ws.ymin, ws.xmax, ws.ymax],
        "robot": write(scenario),
        "obstacles": [_obstacle_table(name, shape) for name, shape in zip(scenario.obstacle_names, scenario.obstacles)],
    }


def scenario_to_toml(scenario: Scenario) -> str:
    """Serialise a disk-fleet scenario to the TOML format above (JSON literals are valid TOML values here)."""
    data = scenario_to_dict(scenario)

    def assignments(table: Mapping[str, Any]) -> list[str]:
        return [f"{key} = {json.dumps(value)}" for key, value in table.items()]

    lines = assignments({"name": data["name"], "workspace": data["workspace"]}) + ["[robot]", *assignments(data["robot"])]
    for table in data["obstacles"]:
        lines += ["[[obstacles]]", *assignments(table)]
    return "\n".join(lines) + "\n"
