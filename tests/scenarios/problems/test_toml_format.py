"""TOML scenario files: round trip, and one clear error naming the field for each bad input."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Rectangle
from motionlab.geometry.errors import InputError
from motionlab.scenarios.ddrive.room import load_ddrive_scenario
from motionlab.scenarios.disks.builtin import BUILDERS, builtin_scenario
from motionlab.scenarios.problems.json_format import scenario_from_json, scenario_to_json
from motionlab.scenarios.problems.catalog import resolve_scenario
from motionlab.scenarios.problems.toml_format import load_scenario, scenario_from_dict, scenario_to_dict, scenario_to_toml

EXAMPLE = """
name = "example"
workspace = [0.0, 0.0, 2.0, 1.0]
[robot]
kind = "disks"
radii = [0.1, 0.05]
start = [[0.2, 0.2], [1.8, 0.8]]
goal  = [[1.8, 0.2], [0.2, 0.8]]
[[obstacles]]
rect = [0.9, 0.0, 1.1, 0.4]
[[obstacles]]
circle = [1.0, 0.8, 0.1]
[[obstacles]]
box = [0.5, 0.5, 0.1, 0.05, 0.3]
[[obstacles]]
polygon = [[1.4, 0.4], [1.6, 0.4], [1.5, 0.6]]
name = "wedge"
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "scenario.toml"
    path.write_text(text)
    return path


def test_the_documented_example_loads(tmp_path: Path) -> None:
    scenario = load_scenario(write(tmp_path, EXAMPLE))
    assert scenario.name == "example"
    assert [type(s) for s in scenario.obstacles] == [Rectangle, Disk, OrientedBox, ConvexPolygon]
    assert scenario.obstacle_names == ("rect0", "circle1", "box2", "wedge")
    np.testing.assert_array_equal(scenario.start, [0.2, 0.2, 1.8, 0.8])


@pytest.mark.parametrize("name", list(BUILDERS))
def test_builtins_round_trip_through_toml(tmp_path: Path, name: str) -> None:
    original = builtin_scenario(name)
    loaded = load_scenario(write(tmp_path, scenario_to_toml(original)))
    np.testing.assert_array_equal(loaded.start, original.start)
    np.testing.assert_array_equal(loaded.goal, original.goal)
    assert loaded.obstacle_names == original.obstacle_names
    for a, b in zip(loaded.obstacles, original.obstacles):
        assert type(a) is type(b)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("radii = [0.1, 0.05]", "radii = [0.1, 0.0]", r"robot.radii\[1\]: expected a positive radius"),
        ("radii = [0.1, 0.05]", "radii = [0.1, -0.05]", r"robot.radii\[1\]: expected a positive radius"),
        ("radii = [0.1, 0.05]", "radii = [0.1, nan]", r"robot.radii: expected finite numbers, found NaN or inf \(nan at index 1\)"),
        ("workspace = [0.0, 0.0, 2.0, 1.0]", "workspace = [0.0, 0.0, inf, 1.0]", r"workspace: expected finite numbers, found NaN or inf \(inf at index 2\)"),
        ("circle = [1.0, 0.8, 0.1]", "circle = [1.0, 0.8, -0.1]", r"obstacles\[1\].circle: expected a positive radius"),
        ("box = [0.5, 0.5, 0.1, 0.05, 0.3]", "box = [0.5, 0.5, 0.1, 0.05]", r"obstacles\[2\].box: expected 5 numbers, got 4"),
        ("rect = [0.9, 0.0, 1.1, 0.4]", "slab = [0.9, 0.0, 1.1, 0.4]", r"obstacles\[0\]: unknown keys slab; expected one of rect, circle, box, polygon"),
        ("polygon = [[1.4, 0.4], [1.6, 0.4], [1.5, 0.6]]", "polygon = [[1.4, 0.4], [1.6, 0.4]]", r"obstacles\[3\].polygon: expected at least 3 vertices"),
        ("start = [[0.2, 0.2], [1.8, 0.8]]", "start = [[0.2, 0.2], [1.8, 0.8, 0.1]]", "start: expected 2 points of 2 coordinates"),
        ("start = [[0.2, 0.2], [1.8, 0.8]]", "start = [[0.2, 0.2]]", "start: expected 2 points of 2 coordinates"),
        ("goal  = [[1.8, 0.2], [0.2, 0.8]]", "goal  = [[1.8, 0.2], [2.5, 0.8]]", "goal is invalid: disk 1 at \\(2.5, 0.8\\) with radius 0.05 leaves the workspace"),
        ("start = [[0.2, 0.2], [1.8, 0.8]]", "start = [[0.2, 0.2], [0.3, 0.2]]", "start is invalid: disks 0 and 1 collide"),
        ("start = [[0.2, 0.2], [1.8, 0.8]]", "start = [[1.0, 0.2], [1.8, 0.8]]", "start is invalid: disk 0 at \\(1, 0.2\\) collides with obstacle 'rect0'"),
        ('kind = "disks"', 'kind = "arm"', "robot.kind: expected one of disks"),
        ("radii = [0.1, 0.05]", 'radii = "big"', "robot.radii: expected a list of numbers"),
        ('name = "example"', 'name = "example"\ncolour = "red"', "unknown top-level keys: colour"),
        ('name = "example"', f'name = "{"n" * 101}"', "name: expected at most 100 characters, got 101"),
        ('name = "example"', 'name = ""', "name: expected a name with at least one character that is not a space, got ''"),
        ('name = "example"', 'name = "  "', "name: expected a name with at least one character that is not a space, got '  '"),
        ("radii = [0.1, 0.05]", "radii = [0.1, 0.05]\nradius = 3", "robot: unknown keys radius; expected kind, radii, start, goal"),
        ("radii = [0.1, 0.05]", "radii = [true, 0.05]", "robot.radii: expected numbers, got a boolean"),
        ("circle = [1.0, 0.8, 0.1]", "circle = [1.0, 0.8, 0.1]\ncolour = 3", r"obstacles\[1\]: unknown keys colour"),
    ],
)
def test_bad_files_name_file_and_field(tmp_path: Path, old: str, new: str, message: str) -> None:
    assert old in EXAMPLE
    path = write(tmp_path, EXAMPLE.replace(old, new))
    with pytest.raises(InputError, match=message) as error:
        load_scenario(path)
    assert str(error.value).startswith(str(path))


def test_malformed_toml_names_the_file(tmp_path: Path) -> None:
    path = write(tmp_path, EXAMPLE.replace("radii = [0.1, 0.05]", "radii = [0.1, 0.05"))
    with pytest.raises(InputError, match="malformed TOML"):
        load_scenario(path)


def test_missing_file_is_a_file_not_found_error(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="no such scenario file"):
        load_scenario(tmp_path / "absent.toml")


def test_unreadable_files_name_the_file(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="is a directory, expected a scenario file"):
        load_scenario(tmp_path)
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(InputError, match=r"binary.toml: not UTF-8 text \(byte 0 is 0xff\)"):
        load_scenario(binary)


ROOM = (Path(__file__).resolve().parents[3] / "scenarios" / "ddrive" / "data" / "room.toml").read_text()


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("workspace = [0.0, 0.0, 2.0, 1.0]", 'workspace = ["0", "0", "2", "1"]', r"workspace: expected numbers, got \['0'"),
        ("workspace = [0.0, 0.0, 2.0, 1.0]", "workspace = [0.0, 0.0, 1e308, 1.0]", r"workspace: expected numbers within \+-1e6, got 1e\+308"),
        ("workspace = [0.0, 0.0, 2.0, 1.0]", "workspace = [0.0, false, 2.0, 1.0]", "workspace: expected numbers, got a boolean"),
        ("start = [[0.2, 0.2], [1.8, 0.8]]", 'start = [["0.2", "0.2"], [1.8, 0.8]]', "robot.start: expected 2 points"),
        ("radii = [0.1, 0.05]", "radii = [0.1, true]", "robot.radii: expected numbers, got a boolean"),
        ('kind = "disks"', 'kind = ["disks"]', r"robot.kind: expected one of disks, diff_drive, got \['disks'\]"),
        ('kind = "disks"', 'type = "disks"', r"scenario.toml: robot.kind: missing \(expected one of disks, diff_drive\)$"),
        ('name = "example"', "name = 7", "name: expected a string, got 7"),
        ('name = "wedge"', "name = 1.5", r"obstacles\[3\].name: expected a string, got 1.5"),
        ("circle = [1.0, 0.8, 0.1]", 'circle = [1.0, 0.8, "0.1"]', r"obstacles\[1\].circle: expected numbers"),
        ("polygon = [[1.4, 0.4], [1.6, 0.4], [1.5, 0.6]]", "polygon = [[[1.4, 0.4]], [1.6, 0.4], [1.5, 0.6]]",
         r"obstacles\[3\].polygon\[0\]\[0\]: nested 5 levels deep; a scenario file needs at most 4"),
    ],
)
def test_wrong_types_and_sizes_are_refused_naming_the_field(tmp_path: Path, old: str, new: str, message: str) -> None:
    assert old in EXAMPLE
    with pytest.raises(InputError, match=message):
        load_scenario(write(tmp_path, EXAMPLE.replace(old, new)))


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("wheel_radius = 0.2 ", 'wheel_radius = "0.2" ', "robot.wheel_radius: expected a number, got the string '0.2'"),
        ("wheel_base = 0.4 ", "wheel_base = true ", "robot.wheel_base: expected a number, got the boolean true"),
        ("start = [0.0, 0.0, 0.0]", 'start = [0.0, "0", 0.0]', r"robot.start: expected \[x, y, theta\]"),
        ("goal = [3.2, 1.3]", "goal = [3.2, 1e400]", r"robot.goal position: expected finite numbers"),
        ("goal = [3.2, 1.3]", "goal = [3.2, 1.3, nan]", r"robot.goal heading: expected a finite number, got nan; write goal = \[x, y\]"),
        ("goal = [3.2, 1.3]", "goal = [3.2, 1.3, inf]", r"robot.goal heading: expected a finite number, got inf"),
    ],
)
def test_room_files_are_as_strict(tmp_path: Path, old: str, new: str, message: str) -> None:
    assert old in ROOM
    with pytest.raises(InputError, match=message):
        load_scenario(write(tmp_path, ROOM.replace(old, new)))


def test_a_5000_deep_array_is_refused_without_recursion_error(tmp_path: Path) -> None:
    deep = EXAMPLE.replace("radii = [0.1, 0.05]", "radii = " + "[" * 5000 + "]" * 5000)
    with pytest.raises(InputError, match="scenario.toml: arrays or tables nested too deeply to parse"):
        load_scenario(write(tmp_path, deep))


def test_a_scenario_that_is_not_a_disk_fleet_is_refused_for_benchmarking_in_one_line() -> None:
    with pytest.raises(InputError, match=r"^scenario '.*': only disk-fleet scenarios can be benchmarked, got a DiffDrive robot$"):
        scenario_to_json(load_ddrive_scenario())


def test_more_obstacles_than_the_maximum_are_refused_at_load_naming_the_file(tmp_path: Path) -> None:
    from motionlab.scenarios.problems.toml_format import MAX_OBSTACLES, parse_obstacles

    many = EXAMPLE + "[[obstacles]]\ncircle = [1.9, 0.1, 0.01]\n" * (MAX_OBSTACLES + 1 - EXAMPLE.count("[[obstacles]]"))
    path = tmp_path / "many.toml"
    path.write_text(many)
    with pytest.raises(InputError, match=rf"many\.toml: obstacles: {MAX_OBSTACLES + 1:,} obstacle tables: expected at most {MAX_OBSTACLES:,}"):
        load_scenario(path)
    head, robot = EXAMPLE.split("[[obstacles]]")[0].split("[robot]")
    inline = head + "obstacles = [" + ",".join(["{circle = [1.9, 0.1, 0.01]}"] * (MAX_OBSTACLES + 1)) + "]\n[robot]" + robot
    path.write_text(inline)  # inline tables are counted before parsing too
    with pytest.raises(InputError, match=rf"many\.toml: obstacles: {MAX_OBSTACLES + 1:,} obstacle tables: expected at most {MAX_OBSTACLES:,}"):
        load_scenario(path)
    with pytest.raises(InputError, match=f"^obstacles: {MAX_OBSTACLES + 1:,} obstacles"):  # the library's entry point too
        parse_obstacles([{"circle": [0.5, 0.5, 0.1]}] * (MAX_OBSTACLES + 1))


def test_a_footprint_of_more_vertices_than_the_maximum_is_refused_naming_the_file_and_field(tmp_path: Path) -> None:
    from motionlab.scenarios.ddrive.room import ROOM_FILE
    from motionlab.scenarios.problems.robot_kinds import MAX_FOOTPRINT_VERTICES

    def room_with(count: int) -> Path:
        angles = 2 * np.pi * np.arange(count) / count
        circle = ", ".join(f"[{0.25 * np.cos(a):.6f}, {0.25 * np.sin(a):.6f}]" for a in angles)
        lines = [f"footprint = [{circle}]" if line.startswith("footprint =") else line for line in ROOM_FILE.read_text().splitlines()]
        path = tmp_path / f"fp_{count}.toml"
        path.write_text("\n".join(lines) + "\n")
        return path

    assert len(load_ddrive_scenario(room_with(MAX_FOOTPRINT_VERTICES)).robot.footprint) == MAX_FOOTPRINT_VERTICES
    with pytest.raises(InputError, match=rf"fp_101\.toml: robot\.footprint: 101 vertices: expected at most {MAX_FOOTPRINT_VERTICES}"):
        load_ddrive_scenario(room_with(MAX_FOOTPRINT_VERTICES + 1))


@pytest.mark.parametrize(("given", "shown"), [(123, "the number 123"), (None, "None"), ("", "the string ''")])
def test_a_path_that_is_no_path_is_refused_by_name(given: object, shown: str) -> None:
    """pathlib raised TypeError for 123 and None, and read '' as '.', reported as 'is a directory'."""
    with pytest.raises(InputError, match=rf"^path: expected the path of a scenario file, got {re.escape(shown)}$"):
        load_scenario(given)  # type: ignore[arg-type]


@pytest.mark.parametrize("given", [5, None])
def test_resolve_scenario_refuses_what_is_neither_a_name_nor_a_path(given: object) -> None:
    """An AttributeError ('int' object has no attribute 'strip') before."""
    with pytest.raises(InputError, match=rf"^scenario: expected a built-in name, a family problem \(FAMILY@SEED\) or a file, got {given}$"):
        resolve_scenario(given)  # type: ignore[arg-type]


def test_resolve_scenario_loads_a_path_object_as_a_file(tmp_path: Path) -> None:
    path = write(tmp_path, EXAMPLE)
    assert scenario_to_json(resolve_scenario(path)) == scenario_to_json(load_scenario(path))


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[]", r"^data: expected a table of scenario fields, got \[\]$"),  # AttributeError: no .get on a list
        ("null", r"^data: expected a table of scenario fields, got None$"),
        ("", r"^text: expected a JSON scenario, got malformed JSON \(Expecting value at line 1, column 1\)$"),  # JSONDecodeError
        (None, r"^text: expected the text of a JSON scenario \(a string\), got None$"),  # TypeError
        ("[" * 100_000, r"^text: expected a JSON scenario, got arrays or objects nested too deeply to parse$"),  # RecursionError
    ],
)
def test_scenario_json_that_is_no_scenario_object_is_named(text: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        scenario_from_json(text)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("data", "message"),
    [
        (None, r"^data: expected a table of scenario fields, got None$"),  # TypeError: iterating None
        ([["workspace", [0, 0, 1, 1]]], r"^data: expected a table of scenario fields, got \[\['workspace'"),
        ({1: 2}, r"^unknown top-level keys: 1$"),  # TypeError joining the int key
    ],
)
def test_scenario_data_that_is_no_table_is_named(data: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        scenario_from_dict(data, "x")  # type: ignore[arg-type]


def test_a_default_name_that_is_no_string_is_named() -> None:
    data = {"workspace": [0, 0, 1, 1], "robot": {"kind": "disks", "radii": [0.1], "start": [[0.2, 0.2]], "goal": [[0.8, 0.8]]}}
    assert scenario_from_dict(data, "x").name == "x"
    with pytest.raises(InputError, match=r"^default_name: expected a string, got 7$"):
        scenario_from_dict(data, 7)  # type: ignore[arg-type]


@pytest.mark.parametrize("write", [scenario_to_toml, scenario_to_json, scenario_to_dict])
@pytest.mark.parametrize(("given", "kind"), [("x", "str"), (None, "NoneType")])
def test_writing_something_that_is_no_scenario_is_named(write, given: object, kind: str) -> None:
    # AttributeError in robot_kinds.kind_of (no .robot)
    with pytest.raises(InputError, match=rf"^scenario: expected a Scenario, got {kind}$"):
        write(given)


def test_a_builtin_scenario_name_that_is_no_string_is_named() -> None:
    # TypeError: unhashable type 'list'
    with pytest.raises(InputError, match=r"^name: expected the name of a built-in scenario \(empty, narrow_passage, .*\), got \['empty'\]$"):
        builtin_scenario(["empty"])  # type: ignore[arg-type]
