"""The world border is a wall: obstacles touching it merge with it, checked against shapely's free space.

The oracle is shapely's free space, the bounds minus the obstacles: the loops the robot
follows must bound exactly that area, along its boundary; Bug1 and Bug2 reach the goal
exactly when start and goal share a component (Bug A reaches it only then); and every
path stays inside the start's component, so it never runs along the border across an
obstacle that touches it.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import Rectangle
from motionlab.planning.bug import ALGORITHMS, BugObstacle, BugResult, BugWorld, run_bug
from motionlab.planning.bug.boundary import BoundaryGeometry
from tests.planning.bug.test_bug import assert_valid_path, goal_connected, shapely_obstacles

BOUNDS = Rectangle(0, 0, 20, 10)

U_BOTTOM = [[5, 0], [7, 0], [7, 5], [13, 5], [13, 0], [15, 0], [15, 7], [5, 7]]
"""The tester's U standing on the bottom border: the pocket [7, 13] x [0, 5] is closed off."""

WORLDS: dict[str, tuple[list[list[list[float]]], list[float], list[float]]] = {
    # walls spanning the world: unreachable
    "wall": ([[[9, 0], [11, 0], [11, 10], [9, 10]]], [2, 5], [18, 5]),
    "slanted wall": ([[[6, 0], [8, 0], [14, 10], [12, 10]]], [2, 5], [18, 5]),
    "wall across": ([[[0, 4], [20, 4], [20, 6], [0, 6]]], [10, 2], [10, 8]),
    "diamond touching top and bottom": ([[[10, 0], [13, 5], [10, 10], [7, 5]]], [2, 5], [18, 5]),
    "diamond, goal level with its tip": ([[[10, 0], [13, 5], [10, 10], [7, 5]]], [2, 5], [18, 9.5]),  # Bug1's closest point: the tip
    "two walls, goal between": ([[[5, 0], [6, 0], [6, 10], [5, 10]], [[14, 0], [15, 0], [15, 10], [14, 10]]], [2, 5], [10, 5]),
    # U pockets on each side, goal or start inside: unreachable
    "pocket bottom": ([U_BOTTOM], [2, 8], [10, 2]),
    "pocket bottom, start inside": ([U_BOTTOM], [10, 2], [2, 8]),
    "pocket top": ([[[x, 10 - y] for x, y in U_BOTTOM]], [2, 2], [10, 8]),
    "pocket left": ([[[y, x / 2] for x, y in U_BOTTOM]], [15, 8], [2, 5]),
    "pocket right": ([[[20 - y, x / 2] for x, y in U_BOTTOM]], [5, 8], [18, 5]),
    "pocket in a corner": ([[[0, 6], [6, 6], [6, 0], [7, 0], [7, 7], [0, 7]]], [15, 5], [3, 3]),
    # obstacles touching one side only: reachable around the other end
    "wall from the bottom": ([[[9, 0], [11, 0], [11, 7], [9, 7]]], [2, 5], [18, 5]),
    "wall from the top": ([[[9, 3], [11, 3], [11, 10], [9, 10]]], [2, 5], [18, 5]),
    "wall from the left": ([[[0, 4], [15, 4], [15, 6], [0, 6]]], [2, 2], [2, 8]),
    "wall from the right": ([[[5, 4], [20, 4], [20, 6], [5, 6]]], [18, 2], [18, 8]),
    "cup on the bottom, goal inside": ([[[5, 0], [15, 0], [15, 7], [13, 7], [13, 2], [7, 2], [7, 7], [5, 7]]], [2, 8], [10, 4]),
    "square in a corner": ([[[14, 5], [20, 5], [20, 10], [14, 10]]], [10, 8], [18, 2]),
    "triangle apex on the top": ([[[10, 10], [8, 2], [12, 2]]], [7, 9], [13, 9]),
    "triangle at a corner": ([[[0, 0], [6, 2], [2, 6]]], [4, 0.5], [1, 5]),
    "spanning wall with a gap": ([[[9, 0], [11, 0], [11, 4], [9, 4]], [[9, 6], [11, 6], [11, 10], [9, 10]]], [2, 8], [18, 8]),
}
"""Name -> (obstacle outer boundaries, start, goal) in ``BOUNDS``."""


def make_world(polygons: list, start: list[float], goal: list[float]) -> BugWorld:
    return BugWorld(BOUNDS, start, goal, tuple(BugObstacle(f"o{i}", polygon) for i, polygon in enumerate(polygons)))


def free_space(world: BugWorld) -> shapely.Geometry:
    b = world.bounds
    return shapely.box(b.xmin, b.ymin, b.xmax, b.ymax).difference(shapely.union_all(shapely_obstacles(world)))


def assert_in_start_component(world: BugWorld, result: BugResult) -> None:
    """The path lies in the closure of the free-space component that holds the start."""
    free = free_space(world)
    (component,) = [part for part in getattr(free, "geoms", [free]) if part.covers(shapely.Point(world.start))]
    path = result.path if len(result.path) > 1 else np.vstack([result.path, result.path])
    assert component.buffer(1e-9).covers(shapely.LineString(path)), f"{result.algorithm} leaves the start's component"


def assert_agrees_with_shapely(world: BugWorld, algorithm: str) -> None:
    result = run_bug(world, algorithm)
    connected = goal_connected(world)
    if algorithm == "bug_a":
        assert result.status in (("reached", "cycles") if connected else ("cycles",))
    else:
        assert result.status == ("reached" if connected else "unreachable")
    assert_valid_path(world, result)
    assert_in_start_component(world, result)


def assert_loops_bound_the_free_space(world: BugWorld) -> None:
    """The loops enclose shapely's free area (free space on their left: signed areas add up) along its boundary."""
    free = free_space(world)
    loops = BoundaryGeometry(world).loops
    signed = sum(0.5 * float(np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])) for v in loops)
    assert signed == pytest.approx(free.area, rel=1e-9)
    for loop in loops:
        assert free.boundary.buffer(1e-9).covers(shapely.LinearRing(loop))


@pytest.mark.parametrize("name", sorted(WORLDS))
def test_loops_bound_the_free_space(name: str) -> None:
    assert_loops_bound_the_free_space(make_world(*WORLDS[name]))


@pytest.mark.parametrize("name", sorted(WORLDS))
@pytest.mark.parametrize("algorithm", sorted(ALGORITHMS))
def test_touching_obstacles_against_shapely(name: str, algorithm: str) -> None:
    world = make_world(*WORLDS[name])
    assert_agrees_with_shapely(world, algorithm)


def test_the_hand_made_worlds_cover_both_verdicts() -> None:
    verdicts = {name: goal_connected(make_world(*spec)) for name, spec in WORLDS.items()}
    assert not verdicts["wall"] and not verdicts["pocket bottom"] and not verdicts["diamond touching top and bottom"]
    assert verdicts["wall from the bottom"] and verdicts["triangle apex on the top"] and verdicts["triangle at a corner"]


def side_changes(path: np.ndarray, x0: float) -> list[float]:
    """The heights y at which ``path`` passes from one side of the line x = x0 to the other."""
    heights, side, last = [], 0.0, path[0]
    for point in path:
        here = float(np.sign(point[0] - x0))
        if here != 0.0:
            if side != 0.0 and here != side:
                t = (x0 - last[0]) / (point[0] - last[0])  # 0 when the previous point is on the line
                heights.append(float(last[1] + t * (point[1] - last[1])))
            side = here
        last = point
    return heights


@pytest.mark.parametrize("algorithm", sorted(ALGORITHMS))
def test_nothing_slips_through_a_vertex_on_the_border(algorithm: str) -> None:
    # Hand oracle: the triangle's apex touches the top at (10, 10); between there and its base at y = 2
    # the line x = 10 is blocked, so every pass from one side to the other is at y <= 2.
    world = make_world(*WORLDS["triangle apex on the top"])
    result = run_bug(world, algorithm)
    assert result.status == ("cycles" if algorithm == "bug_a" else "reached")  # Bug A cycles on the left
    changes = side_changes(result.path, 10.0)
    assert all(y <= 2.0 + 1e-9 for y in changes)
    assert changes or result.status == "cycles"  # the goal lies on the other side


def side_shape(kind: str, rng: np.random.Generator, length: float, extent: float) -> np.ndarray:
    """A ``kind`` of obstacle standing on a side, as (k, 2) points (along the side, inward), within length x extent."""
    a = float(rng.uniform(3, length - 8))
    depth = float(rng.choice([rng.uniform(2, extent - 2), extent]))  # extent: it spans the world
    shapes = {
        "bar": [[a, 0], [a + 1.5, 0], [a + 1.5, depth], [a, depth]],
        "pocket": [[a, 0], [a + 1, 0], [a + 1, 4], [a + 4, 4], [a + 4, 0], [a + 5, 0], [a + 5, 5], [a, 5]],
        "triangle": [[a, 0], [a + 2, depth], [a - 2, depth]],
        "diamond": [[a, 0], [a + 2, extent / 2], [a, extent], [a - 2, extent / 2]],
    }
    return np.array(shapes[kind], dtype=float)


def random_border_world(seed: int) -> BugWorld:
    """Bars (some spanning the world), U pockets, triangles and diamonds standing on random sides of 30 x 20."""
    rng = np.random.default_rng(seed)
    width, height = 30.0, 20.0
    placed: list[np.ndarray] = []
    for _ in range(int(rng.integers(2, 6))):
        side = int(rng.integers(4))
        length, extent = (width, height) if side in (0, 2) else (height, width)
        u, v = side_shape(str(rng.choice(["bar", "pocket", "triangle", "diamond"])), rng, length, extent).T
        shape = np.column_stack([(u, v), (width - v, u), (u, height - v), (v, u)][side])  # bottom, right, top, left
        if all(shapely.Polygon(shape).distance(shapely.Polygon(other)) > 0.2 for other in placed):
            placed.append(shape)
    union = shapely.union_all([shapely.Polygon(shape) for shape in placed])
    while True:
        start, goal = rng.uniform(0.1, [width - 0.1, height - 0.1], (2, 2))
        if all(shapely.Point(p).distance(union) > 1e-3 for p in (start, goal)):
            obstacles = tuple(BugObstacle(f"o{i}", shape) for i, shape in enumerate(placed))
            return BugWorld(Rectangle(0, 0, width, height), start, goal, obstacles)


@pytest.mark.parametrize("seed", range(30))
@pytest.mark.parametrize("algorithm", sorted(ALGORITHMS))
def test_random_border_worlds_against_shapely(seed: int, algorithm: str) -> None:
    world = random_border_world(seed)
    assert_agrees_with_shapely(world, algorithm)


@pytest.mark.parametrize("seed", range(30))
def test_random_border_loops_bound_the_free_space(seed: int) -> None:
    assert_loops_bound_the_free_space(random_border_world(seed))


@pytest.mark.parametrize("point", [[0.0, 5.0], [20.0, 5.0], [10.0, 1e-12], [10.0, 10.0]])
def test_start_on_the_border_is_refused(point: list[float]) -> None:
    with pytest.raises(InputError, match=r"start: .* on the border of the bounds"):
        BugWorld(BOUNDS, point, [10.0, 5.0])
