"""Gripper environment files: the sample files load, bad input names file, line and expectation."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from motionlab.geometry.errors import InputError
from motionlab.scenarios.gripper.env import (
    BUILTIN_ENVS,
    MAX_OBSTACLES,
    load_gripper_env,
    parse_gripper_env,
    resolve_gripper_env,
    sample_env_paths,
)

ROBOT_LINE = "0 0 2.0 1.5 0"


def test_sample_files_cover_the_required_cases() -> None:
    envs = {p.stem: load_gripper_env(p) for p in sample_env_paths()}
    assert {"gripper_empty", "gripper_one_box", "gripper_cluttered", "gripper_disconnected"} <= set(envs)
    assert len(envs["gripper_empty"].obstacles) == 0
    assert len(envs["gripper_one_box"].obstacles) == 1
    assert len(envs["gripper_cluttered"].obstacles) >= 8


def test_comments_blank_lines_and_values() -> None:
    text = "# header\n\n  1.5 -2 3 4 0   # robot\n# obstacle next\n\n1 2 0.5 0.25 0.7\n"
    env = parse_gripper_env(text, "cell.env")
    robot = env.robot
    assert (robot.base_x, robot.base_y, robot.length_12, robot.length_23) == (1.5, -2.0, 3.0, 4.0)
    np.testing.assert_array_equal(env.obstacles, [[1.0, 2.0, 0.5, 0.25, 0.7]])
    assert env.obstacle_names == ("obstacle 0 (line 6)",)
    assert env.name == "cell"


@pytest.mark.parametrize(
    ("text", "line", "expected"),
    [
        (f"{ROBOT_LINE}\n1 2 3 4\n", 2, "expected 5 numbers (x y extent_x extent_y orientation), got 4"),
        (f"{ROBOT_LINE}\n1 2 3 4 5 6\n", 2, "expected 5 numbers"),
        ("0 0 2 1.5\n", 1, "expected 5 numbers (robot_x robot_y length_j12 length_j23 0), got 4"),
        (f"# c\n{ROBOT_LINE}\n\n1 two 3 4 5\n", 4, "column 'y': expected a decimal number, got 'two'"),
        (f"{ROBOT_LINE}\n1 2 0 4 5\n", 2, "column 'extent_x': expected a positive number"),
        (f"{ROBOT_LINE}\n1 2 3 -4 5\n", 2, "column 'extent_y': expected a positive number"),
        ("0 0 -2 1.5 0\n", 1, "column 'length_j12': expected a positive number"),
        ("0 0 2 0 0\n", 1, "column 'length_j23': expected a positive number"),
        (f"{ROBOT_LINE}\n1 nan 3 4 5\n", 2, "column 'y': expected a finite number"),
        (f"{ROBOT_LINE}\n1 2 3 4 inf\n", 2, "column 'orientation': expected a finite number"),
        ("0 0 2 1.5 1\n", 1, "expected 0 on the robot line"),
    ],
)
def test_bad_lines_name_file_line_and_expectation(tmp_path: Path, text: str, line: int, expected: str) -> None:
    path = tmp_path / "bad.env"
    path.write_text(text)
    with pytest.raises(InputError) as error:
        load_gripper_env(path)
    message = str(error.value)
    assert message.startswith(f"{path}:{line}: ")
    assert expected in message


@pytest.mark.parametrize("text", ["", "\n\n", "# only a comment\n   # another\n"])
def test_empty_file_rejected(tmp_path: Path, text: str) -> None:
    path = tmp_path / "empty.env"
    path.write_text(text)
    with pytest.raises(InputError, match=rf"{path}: empty file: expected a first line 'robot_x robot_y"):
        load_gripper_env(path)


def test_missing_file_and_directory(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="nope.env: no such environment file"):
        load_gripper_env(tmp_path / "nope.env")
    with pytest.raises(InputError, match="is a directory, expected an environment file"):
        load_gripper_env(tmp_path)


def test_binary_file_rejected(tmp_path: Path) -> None:
    path = tmp_path / "blob.env"
    path.write_bytes(b"\xff\xfe\x00\x01")
    with pytest.raises(InputError, match=r"blob.env: not UTF-8 text \(byte 0 is 0xff\)"):
        load_gripper_env(path)



OBSTACLE_45 = f"{ROBOT_LINE}\n# x y extent_x extent_y orientation\n2 0 0.5 0.3 45\n"


@pytest.mark.parametrize(
    ("text", "unit"),
    [
        ("# orientation: degrees\n" + OBSTACLE_45, None),  # the header says degrees
        ("#Orientation:DEGREES\n" + OBSTACLE_45, None),  # case and spacing do not matter
        (OBSTACLE_45, "degrees"),  # the caller says degrees (the CLI's --degrees)
        ("# orientation: degrees\n" + OBSTACLE_45, "degrees"),  # both agree
    ],
)
def test_degrees_are_converted_to_radians(text: str, unit: str | None, caplog: pytest.LogCaptureFixture) -> None:
    env = parse_gripper_env(text, "deg.env", unit)
    assert env.obstacles[0, 4] == pytest.approx(np.pi / 4)
    assert not caplog.records


def test_large_angle_without_a_unit_warns_naming_the_line(caplog: pytest.LogCaptureFixture) -> None:
    text = f"{ROBOT_LINE}\n1 2 0.5 0.25 6.2\n\n3 2 0.5 0.25 -7\n2 0 0.5 0.3 45\n"
    env = parse_gripper_env(text, "cell.env")
    np.testing.assert_array_equal(env.obstacles[:, 4], [6.2, -7.0, 45.0])  # still read as radians
    warned = [r.getMessage() for r in caplog.records if r.levelname == "WARNING"]
    assert len(warned) == 2
    assert warned[0].startswith("cell.env:4: orientation -7 has |angle| > 2 pi")
    assert warned[1].startswith("cell.env:5: orientation 45 ") and "--degrees" in warned[1]


def test_an_explicit_radians_header_silences_the_warning(caplog: pytest.LogCaptureFixture) -> None:
    env = parse_gripper_env("# orientation: radians\n" + OBSTACLE_45, "rad.env")
    assert env.obstacles[0, 4] == 45.0 and not caplog.records


@pytest.mark.parametrize(
    ("text", "unit", "expected"),
    [
        ("# orientation: gradians\n" + OBSTACLE_45, None, "bad.env:1: orientation unit: expected 'degrees' or 'radians', got 'gradians'"),
        ("# c\n# orientation: radians\n" + OBSTACLE_45, "degrees", "bad.env:2: orientation unit: the file says radians but degrees was asked for"),
    ],
)
def test_bad_or_contradicting_unit_header(text: str, unit: str | None, expected: str) -> None:
    with pytest.raises(InputError) as error:
        parse_gripper_env(text, "bad.env", unit)
    assert str(error.value) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (f"{ROBOT_LINE}\n# orientation: degrees\n2 0 0.5 0.3 0.5\n", "late.env:2: orientation header: expected it before the first record (line 1)"),
        ("# orientation: degrees\n# orientation: radians\n" + OBSTACLE_45, "late.env:2: orientation header: expected one, already given on line 1"),
        ("# orientation: degrees\n# orientation: degrees\n" + OBSTACLE_45, "late.env:2: orientation header: expected one, already given on line 1"),
    ],
)
def test_a_unit_header_comes_once_before_the_first_record(text: str, expected: str) -> None:
    with pytest.raises(InputError) as error:
        parse_gripper_env(text, "late.env")
    assert str(error.value) == expected


def test_a_unit_header_may_carry_a_comment() -> None:
    env = parse_gripper_env("# orientation: degrees  # the CAD export's unit\n" + OBSTACLE_45, "note.env")
    assert env.obstacles[0, 4] == pytest.approx(np.pi / 4)


def test_a_byte_order_mark_is_not_part_of_the_first_number(tmp_path: Path) -> None:
    path = tmp_path / "bom.env"
    path.write_bytes(b"\xef\xbb\xbf" + OBSTACLE_45.encode())
    np.testing.assert_array_equal(load_gripper_env(path).obstacles, parse_gripper_env(OBSTACLE_45).obstacles)


def test_more_obstacles_than_the_cap_are_refused_before_parsing() -> None:
    text = ROBOT_LINE + "\n" + "5 5 0.1 0.1 zero\n" * (MAX_OBSTACLES + 1)  # not even numbers: never parsed
    with pytest.raises(InputError, match=rf"^many.env: {MAX_OBSTACLES + 1:,} obstacle records: expected at most {MAX_OBSTACLES:,}$"):
        parse_gripper_env(text, "many.env")


def test_builtin_names_and_paths_resolve(tmp_path: Path) -> None:
    assert set(BUILTIN_ENVS) == {"empty", "one_box", "cluttered", "disconnected"}
    by_name = resolve_gripper_env("one_box")
    by_path = load_gripper_env(BUILTIN_ENVS["one_box"])
    np.testing.assert_array_equal(by_name.obstacles, by_path.obstacles)
    assert by_name.name == "gripper_one_box"
    names = r"\(cluttered, disconnected, empty, one_box\)"
    with pytest.raises(FileNotFoundError, match=rf"^nope: neither a built-in environment {names} nor an environment file$"):
        resolve_gripper_env("nope")
    with pytest.raises(FileNotFoundError, match="no such environment file"):
        resolve_gripper_env(tmp_path / "missing.env")


@pytest.mark.parametrize("given", [5, None, ["one_box"]])
def test_an_environment_that_is_no_name_or_path_is_refused_by_name(given):
    with pytest.raises(InputError, match=r"^environment: expected a built-in name \(cluttered, .*\) or a file path, got "):
        resolve_gripper_env(given)


@pytest.mark.parametrize(("text", "shown"), [(None, "None"), (ROBOT_LINE.encode(), repr(ROBOT_LINE.encode()))])
def test_environment_text_that_is_no_string_is_named(text: object, shown: str) -> None:
    # AttributeError (None has no splitlines), TypeError (bytes split against a str pattern)
    with pytest.raises(InputError, match=rf"^text: expected the text of an environment file \(a string\), got {re.escape(shown)}$"):
        parse_gripper_env(text)  # type: ignore[arg-type]


@pytest.mark.parametrize(("path", "shown"), [(None, "None"), (3, "the number 3"), ("", "the string ''")])
def test_an_environment_path_that_is_no_path_is_named(path: object, shown: str) -> None:
    with pytest.raises(InputError, match=rf"^path: expected the path of an environment file, got {re.escape(shown)}$"):
        load_gripper_env(path)  # type: ignore[arg-type]
