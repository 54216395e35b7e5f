"""``.world`` files: the built-in worlds load, and every malformed item is named by file, line and field."""

from __future__ import annotations

import re

import numpy as np
import pytest

from motionlab.geometry.errors import InputError
from motionlab.scenarios.bug.worlds import WORLDS, WorldFileError, builtin_world, load_world, parse_world

HEADER = "bounds 0 0 20 10\nstart 1 5\ngoal 19 5\n"


@pytest.mark.parametrize("name", sorted(WORLDS))
def test_builtin_worlds_load(name: str) -> None:
    world = builtin_world(name)
    assert len(world.obstacles) >= 1
    assert np.all(world.bounds.contains(np.vstack([world.start, world.goal])))


def test_parse_by_hand() -> None:
    world = parse_world(HEADER + "polygon ring 10 1 18 1 18 9 10 9  # comment\nhole ring 12 3 16 3 16 7 12 7\n")
    (ring,) = world.obstacles
    assert ring.name == "ring" and len(ring.holes) == 1
    np.testing.assert_allclose(world.goal, [19, 5])
    np.testing.assert_allclose(ring.outer, [[10, 1], [18, 1], [18, 9], [10, 9]])  # counter-clockwise already


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("bounds 0 0 20 10\nstart 1 5\n", "w.world: goal: missing"),
        ("bounds 0 0 20\nstart 1 5\ngoal 19 5\n", "w.world:1: bounds: expected 4 numbers, got 3"),
        ("bounds 0 0 20 10\nstart 1 nan\ngoal 19 5\n", "w.world:2: start: expected a finite number"),
        ("bounds 0 0 20 10\nstart 1 x\ngoal 19 5\n", "w.world:2: start: expected a decimal number, got .x."),
        (HEADER + "start 2 2\n", "w.world:4: start: already given on line 2"),
        (HEADER + "polygon a 5 5 6 6\n", "w.world:4: polygon 'a' outer boundary: expected at least 3 vertices"),
        (HEADER + "polygon a 5 5 6 6 7\n", "w.world:4: polygon 'a': expected x y pairs"),
        (HEADER + "polygon a 5 5 6 6 7 7\n", "w.world:4: polygon 'a' outer boundary: vertices enclose zero area"),
        (HEADER + "polygon a 2 2 4 4 4 2 2 4\n", "w.world:4: polygon 'a' outer boundary: not simple"),
        (HEADER + "polygon a 2 2 4 2 4 4\npolygon a 6 6 7 6 7 7\n", "w.world:5: polygon 'a': name already used on line 4"),
        (HEADER + "hole b 2 2 4 2 4 4\n", "w.world:4: hole 'b': no earlier polygon named 'b'"),
        (HEADER + "circle 1 2 3\n", "w.world:4: unknown keyword 'circle'"),
        (HEADER + "polygon a 0 0 4 0 4 8 0 8\n", "w.world:2: start: .* inside w.world:4: polygon 'a'"),
        (HEADER + "polygon a 2 2 6 2 6 6\npolygon b 5 3 8 3 8 8\n", "w.world:5: polygon 'b': overlaps or touches w.world:4"),
        ("bounds 5 0 1 10\nstart 1 5\ngoal 19 5\n", "w.world:1: bounds: .*xmin < xmax"),
    ],
)
def test_errors_name_file_line_and_field(text: str, message: str) -> None:
    with pytest.raises(WorldFileError, match=message):
        parse_world(text, "w.world")


def test_more_polygons_than_the_maximum_are_refused_naming_the_file() -> None:
    from motionlab.scenarios.bug.worlds import MAX_POLYGONS

    rows = "".join(f"polygon p{k} 1 1 1.01 1 1.01 1.01\n" for k in range(MAX_POLYGONS + 1))
    with pytest.raises(WorldFileError, match=rf"^many\.world: {MAX_POLYGONS + 1:,} polygons: expected at most {MAX_POLYGONS:,}$"):
        parse_world(HEADER + rows, "many.world")


def test_overlap_estimate_counts_one_exact_test_per_pair_of_overlapping_boxes() -> None:
    from motionlab.scenarios.bug.worlds import PAIR_CALL_S, world_costs

    square = np.array([[0.0, 0.0], [0.5, 0.0], [0.5, 0.5], [0.0, 0.5]])
    apart = [(square + [2.0 * i, 2.0 * j], []) for i in range(30) for j in range(30)]  # 900 disjoint boxes
    stacked = [(square + [0.0001 * k, 0.0], []) for k in range(900)]  # every box meets every other
    cheap, dear = world_costs(apart, "a.world")[1], world_costs(stacked, "b.world")[1]
    assert dear.work_s >= 900 * 899 / 2 * PAIR_CALL_S  # all pairs tested exactly: the estimate says so
    assert cheap.work_s < dear.work_s / 20  # a sweep along x sees only each column of 30


@pytest.mark.parametrize(("path", "shown"), [(None, "None"), (3, "the number 3"), ([], "[]"), ("", "the string ''")])
def test_a_world_path_that_is_no_path_is_named(path: object, shown: str) -> None:
    # pathlib's TypeError for None, 3 and []; "" read the current directory
    with pytest.raises(WorldFileError, match=rf"^path: expected the path of a world file, got {re.escape(shown)}$"):
        load_world(path)  # type: ignore[arg-type]


@pytest.mark.parametrize(("text", "shown"), [(None, "None"), (b"bounds 0 0 1 1", "b'bounds 0 0 1 1'")])
def test_world_text_that_is_no_string_is_named(text: object, shown: str) -> None:
    # AttributeError: no .splitlines on None; bytes split but failed later
    with pytest.raises(WorldFileError, match=rf"^text: expected the text of a world file \(a string\), got {re.escape(shown)}$"):
        parse_world(text)  # type: ignore[arg-type]


def test_a_builtin_world_name_that_is_no_string_is_named() -> None:
    with pytest.raises(InputError, match=r"^name: expected the name of a built-in world \(open, maze, trap, enclosed\), got \['open'\]$"):
        builtin_world(["open"])  # type: ignore[arg-type]
