"""Bug A, Bug1 and Bug2 against shapely: statuses, connectivity oracle, paths outside obstacle interiors."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from motionlab.geometry.shapes import Rectangle
from motionlab.geometry.errors import InputError
from motionlab.planning.bug import ALGORITHMS, BugObstacle, BugOptions, BugResult, BugWorld, run_bug
from motionlab.scenarios.bug.worlds import WORLDS, builtin_world

EXPECTED = {
    "open": {"bug_a": "reached", "bug1": "reached", "bug2": "reached"},
    "maze": {"bug_a": "cycles", "bug1": "reached", "bug2": "reached"},
    "trap": {"bug_a": "cycles", "bug1": "reached", "bug2": "reached"},
    "enclosed": {"bug_a": "cycles", "bug1": "unreachable", "bug2": "unreachable"},
}


def shapely_obstacles(world: BugWorld) -> list[shapely.Polygon]:
    return [shapely.Polygon(o.outer, holes=list(o.holes)) for o in world.obstacles]


def goal_connected(world: BugWorld) -> bool:
    """Oracle: start and goal lie in the same connected component of free space."""
    b = world.bounds
    free = shapely.box(b.xmin, b.ymin, b.xmax, b.ymax).difference(shapely.union_all(shapely_obstacles(world)))
    parts = list(getattr(free, "geoms", [free]))
    start, goal = shapely.Point(world.start), shapely.Point(world.goal)
    return any(part.covers(start) and part.covers(goal) for part in parts)


def assert_valid_path(world: BugWorld, result: BugResult) -> None:
    path = result.path
    np.testing.assert_allclose(path[0], world.start)
    if result.status == "reached":
        np.testing.assert_allclose(path[-1], world.goal)
    line = shapely.LineString(path)
    assert result.length == pytest.approx(line.length, rel=1e-12)
    assert np.all(world.bounds.contains(path, margin=-1e-9))
    for polygon in shapely_obstacles(world):
        core = polygon.buffer(-1e-6)  # the interior, minus a hair for rounding
        assert not line.intersects(core), f"{result.algorithm} path crosses an obstacle interior"


@pytest.mark.parametrize("name", sorted(WORLDS))
@pytest.mark.parametrize("algorithm", sorted(ALGORITHMS))
def test_builtin_worlds(name: str, algorithm: str) -> None:
    world = builtin_world(name)
    result = run_bug(world, algorithm)
    assert result.status == EXPECTED[name][algorithm]
    assert_valid_path(world, result)
    if algorithm != "bug_a":
        assert (result.status == "reached") == goal_connected(world)


@pytest.mark.parametrize("name", ["maze", "trap", "enclosed"])
def test_bug_a_cycle_is_a_closed_loop_at_the_end_of_the_path(name: str) -> None:
    result = run_bug(builtin_world(name), "bug_a")
    assert result.status == "cycles" and result.cycle is not None
    np.testing.assert_allclose(result.cycle[0], result.cycle[-1], atol=1e-9)
    np.testing.assert_allclose(result.path[-len(result.cycle):], result.cycle)
    assert shapely.LineString(result.cycle).length > 0


def test_trap_bug_a_repeats_the_same_hit_point() -> None:
    # Hand-computed: from the lip (5, 8.5) toward the goal (18, 6) the ray meets the inner wall x = 10
    # at y = 8.5 - 5 * 2.5 / 13.
    result = run_bug(builtin_world("trap"), "bug_a")
    assert result.cycle is not None
    np.testing.assert_allclose(result.cycle[0], [10.0, 8.5 - 5 * 2.5 / 13], atol=1e-12)
    np.testing.assert_allclose(result.cycle[1:3], [[10.0, 8.5], [5.0, 8.5]])


def star_polygon(rng: np.random.Generator, center: np.ndarray, size: float) -> np.ndarray:
    """A random star-shaped (usually non-convex) simple polygon inside a disk of radius size / 2."""
    k = int(rng.integers(3, 10))
    angles = 2 * np.pi * (np.arange(k) + rng.uniform(0.0, 0.4, k)) / k  # angular gaps below pi: simple
    radius = rng.uniform(0.15, 0.48, k) * size
    return center + radius[:, None] * np.column_stack([np.cos(angles), np.sin(angles)])


def random_world(seed: int, enclose_goal: bool) -> BugWorld:
    """Random disjoint star polygons, one per cell of a 5 x 4 grid; optionally the goal in a ring's hole."""
    rng = np.random.default_rng(seed)
    cells = [(i, j) for i in range(5) for j in range(4) if rng.random() < 0.7]
    obstacles = [BugObstacle(f"o{n}", star_polygon(rng, np.array([i + 0.5, j + 0.5]) * 4.0, 4.0)) for n, (i, j) in enumerate(cells)]
    goal = None
    if enclose_goal:
        obstacles = [o for o in obstacles if not shapely.Polygon(o.outer).intersects(shapely.box(8, 0, 12, 16))]
        ring = BugObstacle("ring", [[8.2, 4.2], [11.8, 4.2], [11.8, 11.8], [8.2, 11.8]], ([[9, 5], [11, 5], [11, 11], [9, 11]],))
        obstacles.append(ring)
        goal = rng.uniform([9.2, 5.2], [10.8, 10.8])
    polygons = shapely.union_all([shapely.Polygon(o.outer, holes=list(o.holes)) for o in obstacles])
    while True:
        start, candidate = rng.uniform(0.1, [19.9, 15.9], (2, 2))
        goal_point = candidate if goal is None else goal
        outside_ring = not shapely.box(8, 4, 12, 12).covers(shapely.Point(start))
        if outside_ring and all(shapely.Point(p).distance(polygons) > 1e-3 for p in (start, goal_point)):
            return BugWorld(Rectangle(0, 0, 20, 16), start, goal_point, tuple(obstacles))


@pytest.mark.parametrize("seed", range(25))
@pytest.mark.parametrize("algorithm", ["bug1", "bug2"])
def test_complete_algorithms_reach_the_goal_in_random_worlds(seed: int, algorithm: str) -> None:
    world = random_world(seed, enclose_goal=False)
    result = run_bug(world, algorithm)
    assert goal_connected(world)
    assert result.status == "reached"
    assert_valid_path(world, result)


@pytest.mark.parametrize("seed", range(10))
@pytest.mark.parametrize("algorithm", sorted(ALGORITHMS))
def test_enclosed_goal_is_reported_in_random_worlds(seed: int, algorithm: str) -> None:
    world = random_world(seed, enclose_goal=True)
    assert not goal_connected(world)
    result = run_bug(world, algorithm)
    assert result.status == ("cycles" if algorithm == "bug_a" else "unreachable")
    assert_valid_path(world, result)


@pytest.mark.parametrize("seed", range(25))
def test_bug_a_never_crosses_obstacles_in_random_worlds(seed: int) -> None:
    world = random_world(seed, enclose_goal=False)
    result = run_bug(world, "bug_a")
    assert result.status in ("reached", "cycles")
    assert_valid_path(world, result)


def test_bug1_path_length_bound() -> None:
    # Lumelsky & Stepanov 1987: Bug1 travels at most |start - goal| + 1.5 * (perimeters of the obstacles met).
    for name in ("open", "maze", "trap"):
        world = builtin_world(name)
        result = run_bug(world, "bug1")
        bound = np.linalg.norm(world.goal - world.start) + 1.5 * sum(p.length for p in shapely_obstacles(world))
        assert result.length <= bound


def test_unknown_algorithm_lists_the_valid_ones() -> None:
    with pytest.raises(InputError, match="bug_a, bug1, bug2"):
        run_bug(builtin_world("open"), "bug3")


@pytest.mark.parametrize("max_hits", [0, -1, 1.5, True])
def test_bad_options(max_hits: object) -> None:
    with pytest.raises(InputError, match="max_hits"):
        BugOptions(max_hits=max_hits)  # type: ignore[arg-type]


def test_max_hits_guard_raises() -> None:
    with pytest.raises(RuntimeError, match="max_hits"):
        run_bug(builtin_world("open"), "bug1", BugOptions(max_hits=1))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"start": [np.nan, 1.0]}, "start: expected finite"),
        ({"goal": [30.0, 1.0]}, "goal: .* outside the bounds"),
        ({"start": [5.0, 5.0]}, "start: .* inside obstacle 'box'"),
        ({"start": [4.0, 5.0]}, "start: .* on the boundary"),
        ({"obstacles": (BugObstacle("box", [[4, 4], [6, 4], [6, 6], [4, 6]]), BugObstacle("b2", [[5, 5], [7, 5], [7, 7]]))}, "overlaps"),
        ({"obstacles": (BugObstacle("far", [[4, 4], [26, 4], [6, 6]]),)}, "inside the bounds"),
    ],
)
def test_bad_worlds(kwargs: dict, message: str) -> None:
    base = {"bounds": Rectangle(0, 0, 20, 10), "start": [1.0, 1.0], "goal": [19.0, 9.0],
            "obstacles": (BugObstacle("box", [[4, 4], [6, 4], [6, 6], [4, 6]]),)}
    base.update(kwargs)
    with pytest.raises(InputError, match=message):
        BugWorld(**base)


@pytest.mark.parametrize(
    ("outer", "holes", "message"),
    [
        ([[0, 0], [1, 0]], (), "at least 3 vertices"),
        ([[0, 0], [1, 1], [2, 2]], (), "zero area"),
        ([[0, 0], [2, 2], [2, 0], [0, 2]], (), "not simple"),
        ([[0, 0], [np.nan, 0], [1, 1]], (), "finite"),
        ([[0, 0], [4, 0], [4, 4], [0, 4]], ([[3, 3], [5, 3], [5, 5]],), "hole 0: expected a hole strictly inside"),
        ([[0, 0], [4, 0], [4, 4], [0, 4]], ([[1, 1], [2, 1], [2, 2]], [[1.5, 1.2], [3, 1.2], [3, 3]]), "hole 1: overlaps"),
    ],
)
def test_bad_obstacles(outer: list, holes: tuple, message: str) -> None:
    with pytest.raises(InputError, match=message):
        BugObstacle("bad", outer, holes)


BOX = BugObstacle("box", [[11, 1], [19, 1], [19, 9], [11, 9]])


@pytest.mark.parametrize(
    ("call", "message"),
    [
        # TypeError (iterating one obstacle, or None) in BugWorld, (None holes) in BugObstacle, UFuncTypeError in covers
        (lambda: BugWorld(Rectangle(0, 0, 20, 10), [1, 5], [10, 5], BOX), r"^obstacles: expected a tuple of BugObstacle, got BugObstacle$"),
        (lambda: BugWorld(Rectangle(0, 0, 20, 10), [1, 5], [10, 5], None), r"^obstacles: expected a tuple of BugObstacle, got NoneType$"),
        (lambda: BugObstacle("r", [[0, 0], [4, 0], [4, 4]], None), r"^obstacle 'r' holes: expected a tuple of hole boundaries, got NoneType$"),
        (lambda: BugObstacle(None, [[0, 0], [4, 0], [4, 4]]), r"^name: expected the obstacle's name, a string, got NoneType$"),
        (lambda: BugObstacle(7, [[0, 0], [4, 0], [4, 4]]), r"^name: expected the obstacle's name, a string, got int$"),
        (lambda: BOX.covers("ab"), r"^points: expected numbers, got 'ab'$"),
        (lambda: BOX.covers([[12.0, 2.0, 0.0]]), r"^points: expected an array of shape \(\.\.\., 2\), got shape \(1, 3\)$"),
        (lambda: BOX.covers([np.nan, 2.0]), r"^points: expected finite numbers"),
        (lambda: run_bug(builtin_world("open"), ["bug1"]), r"^algorithm: expected the name of a bug algorithm \(bug_a, bug1, bug2\), got \['bug1'\]$"),  # unhashable
    ],
)
def test_arguments_of_the_wrong_kind_are_named(call, message: str) -> None:
    with pytest.raises(InputError, match=message):
        call()


def test_covers_takes_one_point_or_many() -> None:
    assert BOX.covers([12.0, 2.0]).tolist() == [True]
    assert BOX.covers(np.array([[12.0, 2.0], [1.0, 1.0], [11.0, 5.0]])).tolist() == [True, False, True]
