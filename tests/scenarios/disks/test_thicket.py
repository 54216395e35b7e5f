"""The thicket family and its sequential witness: trees as promised, and a witness path that really is collision-free.

Independent oracle: shapely's exact distance from a segment to a point. A disk of radius r moving along a
segment misses a disk of radius s centred at c exactly when the segment keeps a distance of at least r + s
from c; it stays inside the unit square exactly when both ends do (the square is convex).
"""

from __future__ import annotations

import functools
import itertools

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Point

from motionlab.geometry.errors import InputError
from motionlab.planning.problem import Scenario
from motionlab.scenarios.disks.families import (
    FOREST_SPACING,
    PLACEMENT_MARGIN,
    THICKET_TRAVEL,
    THICKET_TREE_RADII,
    THICKET_TREES,
    WITNESS_CELL,
    family_scenario,
    thicket_problem,
)
from motionlab.scenarios.disks.witness import MAX_DISCS, sequential_witness

SEEDS = range(0, 6)


@functools.cache
def _thicket(seed: int, disks: int) -> tuple[Scenario, np.ndarray]:
    return thicket_problem(seed, disks)


def _trees(scenario: Scenario) -> np.ndarray:
    return np.array([(*shape.center, shape.radius) for shape in scenario.obstacles])


def _collisions(path: np.ndarray, radii: np.ndarray, trees: np.ndarray, cell: float = WITNESS_CELL) -> list[str]:
    """What each step of ``path`` (K, 2N) breaks of the witness's promises (module notes of ``witness``), by shapely's
    exact distances: one disk moves per step; it stays in the square; every step keeps a gap of (1 - 1/sqrt 2) ``cell``
    to the trees and the waiting disks; and every centre it passes, apart from its start and goal, keeps ``cell``."""
    found = []
    start, goal = path[0].reshape(-1, 2), path[-1].reshape(-1, 2)
    margin = (1.0 - 1.0 / np.sqrt(2.0)) * cell - 1e-12
    for k, centre in enumerate(start):
        if not (np.all(centre >= radii[k]) and np.all(centre <= 1.0 - radii[k])):
            found.append(f"disk {k} starts outside the square at {centre.tolist()}")
    for step, (before, after) in enumerate(zip(path[:-1], path[1:])):
        a, b = before.reshape(-1, 2), after.reshape(-1, 2)
        moving = np.flatnonzero(np.any(a != b, axis=1))
        if len(moving) != 1:
            found.append(f"step {step} moves disks {moving.tolist()}")
            continue
        k = int(moving[0])
        r = radii[k]
        if not (np.all(b[k] >= r) and np.all(b[k] <= 1.0 - r)):
            found.append(f"step {step}: disk {k} leaves the square at {b[k].tolist()}")
        passing = not (np.array_equal(b[k], goal[k]) or np.array_equal(b[k], start[k]))
        if passing and min(*(b[k] - r), *(1.0 - r - b[k])) < cell - 1e-12:
            found.append(f"step {step}: disk {k} passes {b[k].tolist()}, within a cell of a wall")
        segment = LineString([a[k], b[k]])
        waiting = [(*a[j], radii[j]) for j in range(len(radii)) if j != k]
        for x, y, s in [*trees, *waiting]:
            if shapely.distance(segment, Point(x, y)) - r - s < margin:
                found.append(f"step {step}: disk {k} comes within the margin of the disk of radius {s:.3f} at ({x:.3f}, {y:.3f})")
            if passing and np.hypot(b[k, 0] - x, b[k, 1] - y) - r - s < cell - 1e-12:
                found.append(f"step {step}: disk {k} passes {b[k].tolist()}, within a cell of the disk at ({x:.3f}, {y:.3f})")
    return found


@pytest.mark.parametrize("disks", [4, 5])
@pytest.mark.parametrize("seed", SEEDS)
def test_thicket_trees_starts_and_goals_are_as_promised(seed: int, disks: int) -> None:
    scenario = _thicket(seed, disks)[0]
    trees = _trees(scenario)
    assert len(trees) == THICKET_TREES
    assert np.all((trees[:, 2] >= THICKET_TREE_RADII[0]) & (trees[:, 2] <= THICKET_TREE_RADII[1]))
    assert np.all(trees[:, :2] - trees[:, 2:] >= 0.0) and np.all(trees[:, :2] + trees[:, 2:] <= 1.0)
    for (xi, yi, ri), (xj, yj, rj) in itertools.combinations(trees, 2):
        assert np.hypot(xi - xj, yi - yj) - ri - rj >= FOREST_SPACING - 1e-12
    radii = scenario.robot.radii
    starts, goals = scenario.start.reshape(-1, 2), scenario.goal.reshape(-1, 2)
    assert np.all(np.linalg.norm(goals - starts, axis=1) >= THICKET_TRAVEL)
    for centres in (starts, goals):
        for (i, p), (j, q) in itertools.combinations(enumerate(centres), 2):
            assert np.linalg.norm(p - q) >= radii[i] + radii[j] + PLACEMENT_MARGIN - 1e-12
        for k, p in enumerate(centres):
            assert np.min(np.hypot(trees[:, 0] - p[0], trees[:, 1] - p[1]) - trees[:, 2]) - radii[k] >= PLACEMENT_MARGIN - 1e-12
            assert min(*p, *(1.0 - p)) - radii[k] >= PLACEMENT_MARGIN - 1e-12


@pytest.mark.parametrize("disks", [4, 5])
@pytest.mark.parametrize("seed", SEEDS)
def test_the_thicket_witness_goes_from_start_to_goal_without_a_collision(seed: int, disks: int) -> None:
    scenario, witness = _thicket(seed, disks)
    assert witness.shape[1] == 2 * disks
    np.testing.assert_array_equal(witness[0], scenario.start)
    np.testing.assert_array_equal(witness[-1], scenario.goal)
    assert _collisions(witness, scenario.robot.radii, _trees(scenario)) == []


def test_some_thicket_goals_lie_where_another_disk_starts() -> None:
    """The point of the family: in some problems a disk cannot reach its goal until another one has moved."""
    blocked = 0
    for seed in range(12):
        scenario = _thicket(seed, 5)[0] if seed in SEEDS else family_scenario("thicket", seed, 5)
        radii, starts, goals = scenario.robot.radii, scenario.start.reshape(-1, 2), scenario.goal.reshape(-1, 2)
        blocked += any(
            np.linalg.norm(goals[i] - starts[j]) < radii[i] + radii[j] for i in range(5) for j in range(5) if i != j
        )
    assert blocked >= 3


def test_bad_thicket_arguments_are_refused_by_name() -> None:
    with pytest.raises(InputError, match="seed"):
        thicket_problem(-1)
    with pytest.raises(InputError, match="disks"):
        thicket_problem(0, 13)
    with pytest.raises(InputError, match=r"family: unknown family \['thicket'\]"):
        family_scenario(["thicket"], 0)  # type: ignore[arg-type]


def test_a_route_around_a_tree_keeps_clear_of_it() -> None:
    trees = np.array([[0.5, 0.5, 0.3]])
    radii = np.array([0.05])
    path = sequential_witness(radii, np.array([[0.1, 0.1]]), np.array([[0.9, 0.9]]), trees, [np.array([0])], WITNESS_CELL)
    assert path is not None
    assert _collisions(path, radii, trees) == []
    np.testing.assert_array_equal(path[[0, -1]], [[0.1, 0.1], [0.9, 0.9]])


def test_no_witness_when_a_goal_is_walled_in_or_every_order_is_blocked() -> None:
    ring = np.array([(0.5 + 0.16 * np.cos(a), 0.5 + 0.16 * np.sin(a), 0.06) for a in np.linspace(0, 2 * np.pi, 12, endpoint=False)])
    walled_in = sequential_witness(np.array([0.04]), np.array([[0.1, 0.1]]), np.array([[0.5, 0.5]]), ring, [np.array([0])], WITNESS_CELL)
    assert walled_in is None
    # Two disks that swap places: whichever moves first finds its goal taken. The witness is a sufficient test of
    # feasibility, not a necessary one.
    swap = sequential_witness(
        np.array([0.05, 0.05]), np.array([[0.2, 0.5], [0.8, 0.5]]), np.array([[0.8, 0.5], [0.2, 0.5]]),
        np.zeros((0, 3)), [np.array([0, 1]), np.array([1, 0])], WITNESS_CELL,
    )
    assert swap is None


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"radii": [[0.05]]}, r"radii: expected an array of shape \(N\)"),
        ({"starts": [[0.1, 1.2]]}, r"starts: expected centres inside the unit square, got \[0.1, 1.2\] at row 0"),
        ({"goals": [[0.9, 0.9], [0.1, 0.1]]}, r"goals: expected an array of shape \(1x2\)"),
        ({"trees": [[0.5, 0.5]]}, r"trees: expected an array of shape \(Nx3\)"),
        ({"cell": 1e-6}, r"cell: expected a cell side in \[0.001, 0.5\]"),
        ({"orders": [[1]]}, r"orders: expected each order to hold the disk indices 0..0 once each, got \[1\]"),
        ({"orders": [0]}, r"orders: expected each order to hold the disk indices 0..0 once each, got 0"),
        ({"orders": [[0.0]]}, r"orders: expected each order to hold the disk indices"),
        ({"orders": [[True]]}, r"orders: expected each order to hold the disk indices"),
        ({"orders": None}, r"orders: expected a list of orders"),
        ({"radii": [0.0]}, r"radii: expected positive radii, got 0.0 at row 0"),
        ({"radii": []}, r"radii: expected at least one disk"),
        ({"trees": [[0.5, 0.5, -0.1]]}, r"trees: expected positive radii, got -0.1 at row 0"),
        ({"trees": np.full((MAX_DISCS, 3), 0.5)}, rf"trees: expected at most {MAX_DISCS} trees and disks together"),
    ],
)
def test_bad_witness_arguments_are_refused_by_name(change: dict, message: str) -> None:
    arguments = {"radii": [0.05], "starts": [[0.1, 0.1]], "goals": [[0.9, 0.9]], "trees": [[0.5, 0.5, 0.1]], "orders": [[0]], "cell": WITNESS_CELL}
    if "radii" in change and len(change["radii"]) == 0:
        arguments.update(starts=np.zeros((0, 2)), goals=np.zeros((0, 2)), orders=[])
    with pytest.raises(InputError, match=message):
        sequential_witness(**{**arguments, **change})

