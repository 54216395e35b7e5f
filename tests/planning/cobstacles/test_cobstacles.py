"""Grid C-obstacles (PR arm, sampled polygonal robot, rotating disk) against shapely and python-fcl."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from motionlab.geometry.fcl_shapes import fcl_collide
from motionlab.geometry.minkowski import DiskMinkowskiSum
from motionlab.geometry.polygons import points_in_padded_polygons
from motionlab.geometry.segments import segments_collide_kernel
from motionlab.geometry.shapes import ConvexPolygon, Pose2
from motionlab.geometry.errors import InputError
from motionlab.planning.cobstacles.rotating_disk import extrusion_mismatch, rotating_disk_cobstacle
from motionlab.planning.cobstacles.pr_arm import pr_cobstacle
from motionlab.planning.cobstacles.sampled import place_polygon, sampled_cobstacle
from motionlab.robots.pr_arm import PRArm

OBSTACLES = [
    np.array([[5.0, 3.0], [9.0, 3.0], [9.0, 7.0], [5.0, 7.0]]),
    np.array([[14.0, -7.0], [21.0, -7.0], [21.0, -2.0], [17.5, -4.5], [14.0, -2.0]]),  # non-convex
    np.array([[20.0, 4.0], [23.0, 6.0], [20.0, 8.0]]),
]


def test_pr_cobstacle_matches_shapely_on_every_cell() -> None:
    arm = PRArm()
    grid = pr_cobstacle(arm, OBSTACLES, x_count=101, theta_count=120)
    q = grid.configurations()[:, ::-1]  # (theta, x) -> (x, theta)
    joint, tip = arm.bar_segments(q)
    bars = shapely.linestrings(np.stack([joint, tip], axis=1))
    shrunk, grown = np.zeros(len(q), dtype=bool), np.zeros(len(q), dtype=bool)
    for polygon in OBSTACLES:
        shrunk |= shapely.intersects(bars, shapely.Polygon(polygon).buffer(-1e-9))
        grown |= shapely.intersects(bars, shapely.Polygon(polygon).buffer(1e-9))
    clear = shrunk == grown  # leave out bars that only graze a boundary (within 1e-9)
    assert clear.mean() > 0.99
    np.testing.assert_array_equal(grid.occupied.ravel()[clear], shrunk[clear])
    assert 0.05 < grid.fraction < 0.6


def test_pr_cobstacle_by_hand() -> None:
    # One square [5, 9] x [3, 7] above the rail: the bar pointing straight up from x hits it iff 5 <= x <= 9.
    grid = pr_cobstacle(PRArm(), OBSTACLES[:1], x_count=26, theta_count=4)
    up = int(np.argmin(np.abs(grid.values[0] - np.pi / 2)))
    np.testing.assert_array_equal(grid.occupied[up], (grid.values[1] >= 5) & (grid.values[1] <= 9))
    down = int(np.argmin(np.abs(grid.values[0] + np.pi / 2)))
    assert not grid.occupied[down].any()


def test_bar_inside_a_polygon_counts() -> None:
    big = np.array([[-5.0, -20.0], [40.0, -20.0], [40.0, 20.0], [-5.0, 20.0]])
    assert pr_cobstacle(PRArm(), [big], x_count=5, theta_count=8).occupied.all()


ROBOT_L = np.array([[-1.0, -0.5], [1.5, -0.5], [1.5, 0.5], [0.0, 0.5], [0.0, 1.5], [-1.0, 1.5]])  # non-convex


def test_sampled_cobstacle_matches_shapely() -> None:
    grid = sampled_cobstacle(ROBOT_L, OBSTACLES, (0.0, 25.0), (-9.0, 10.0), counts=(30, 25, 12))
    oracle = np.zeros(grid.occupied.shape, dtype=bool)
    obstacles = [shapely.Polygon(o) for o in OBSTACLES]
    y, x = np.meshgrid(grid.values[1], grid.values[2], indexing="ij")
    for i, theta in enumerate(grid.values[0]):
        robots = shapely.polygons(place_polygon(ROBOT_L, x.ravel(), y.ravel(), float(theta)))
        hit = np.zeros(x.size, dtype=bool)
        for obstacle in obstacles:
            hit |= shapely.intersects(robots, obstacle)
        oracle[i] = hit.reshape(x.shape)
    np.testing.assert_array_equal(grid.occupied, oracle)


TOUCHING_ROBOT = np.array([[-1.0, -0.5], [1.0, -0.5], [1.0, 0.5], [-1.0, 0.5]])
"""Axis-aligned with integer-and-half corners: on the half-unit grid below, many placements touch an obstacle exactly."""


@pytest.mark.parametrize(
    ("robot", "counts"),
    [(TOUCHING_ROBOT, (51, 41, 4)), (ROBOT_L, (51, 41, 4)), (ROBOT_L, (37, 29, 24))],
    ids=["touching-rectangle", "touching-L", "L-24-headings"],
)
def test_sampled_prefilter_gives_the_exact_cells(robot: np.ndarray, counts: tuple[int, int, int]) -> None:
    # Half-unit steps over integer obstacles at headings -pi, -pi/2, 0, pi/2: edges touch edges and
    # vertices touch vertices exactly, where a filter that is not conservative would drop a cell.
    args = (robot, OBSTACLES, (0.0, 25.0), (-10.0, 10.0), counts)
    filtered, exact = sampled_cobstacle(*args), sampled_cobstacle(*args, prefilter=False)
    np.testing.assert_array_equal(filtered.occupied, exact.occupied)
    assert 0.05 < filtered.fraction < 0.6


@pytest.mark.parametrize("seed", range(4))
def test_sampled_prefilter_gives_the_exact_cells_on_random_polygons(seed: int) -> None:
    rng = np.random.default_rng(seed)
    star = lambda centre, size, k: centre + size * rng.uniform(0.4, 1.0, (k, 1)) * np.column_stack(  # noqa: E731
        [np.cos(np.linspace(0, 2 * np.pi, k, endpoint=False)), np.sin(np.linspace(0, 2 * np.pi, k, endpoint=False))]
    )
    robot = star(np.zeros(2), 1.5, 7)
    obstacles = [star(rng.uniform(0, 10, 2), rng.uniform(0.5, 2.0), int(rng.integers(3, 8))) for _ in range(3)]
    args = (robot, obstacles, (-2.0, 12.0), (-2.0, 12.0), (40, 40, 16))
    np.testing.assert_array_equal(sampled_cobstacle(*args).occupied, sampled_cobstacle(*args, prefilter=False).occupied)


def test_sampled_progress_reports_every_slice() -> None:
    reports: list[tuple[int, int]] = []
    sampled_cobstacle(ROBOT_L, OBSTACLES, (0.0, 25.0), (-9.0, 10.0), counts=(10, 10, 5), progress=lambda done, total: reports.append((done, total)))
    assert reports == [(k, 5) for k in range(1, 6)]


def test_pr_prefilter_gives_the_exact_cells() -> None:
    # The exact test at every cell, written out: the bar meets an edge, or its joint is inside.
    arm = PRArm()
    grid = pr_cobstacle(arm, OBSTACLES, x_count=101, theta_count=72)  # x steps of 0.25 and headings of 5 degrees touch corners
    joint, tip = arm.bar_segments(grid.configurations()[:, ::-1])
    exact = np.zeros(len(joint), dtype=bool)
    for polygon in OBSTACLES:
        exact |= segments_collide_kernel(joint[:, None], tip[:, None], polygon[None], np.roll(polygon, -1, axis=0)[None]).any(axis=1)
        exact |= points_in_padded_polygons(joint, polygon, np.asarray(len(polygon)))
    np.testing.assert_array_equal(grid.occupied.ravel(), exact)


def test_rotating_disk_prefilter_gives_the_exact_cells() -> None:
    grown = DiskMinkowskiSum(OBSTACLES[1], 1.5)
    grid = rotating_disk_cobstacle(grown, (8.0, 28.0), (-12.0, 2.0), counts=(81, 57, 6), center=(0.5, 0.0))
    for theta, occupied in zip(grid.values[0], grid.occupied):
        y, x = np.meshgrid(grid.values[1], grid.values[2], indexing="ij")
        centres = np.column_stack([x.ravel(), y.ravel()]) + np.array([0.5 * np.cos(theta), 0.5 * np.sin(theta)])
        np.testing.assert_array_equal(occupied.ravel(), grown.contains(centres))


def test_sampled_cobstacle_matches_fcl_for_convex_shapes() -> None:
    robot = np.array([[-1.0, -0.4], [1.0, -0.4], [1.2, 0.4], [-0.8, 0.4]])
    obstacles = [OBSTACLES[0], OBSTACLES[2]]
    grid = sampled_cobstacle(robot, obstacles, (2.0, 25.0), (0.0, 10.0), counts=(12, 10, 6))
    rng = np.random.default_rng(0)
    cells = grid.configurations()
    for theta, y, x in cells[rng.choice(len(cells), 150, replace=False)]:
        placed = ConvexPolygon(robot, Pose2(x, y, theta))
        expected = any(fcl_collide(placed, ConvexPolygon(o)) for o in obstacles)
        index = (np.searchsorted(grid.values[0], theta), np.searchsorted(grid.values[1], y), np.searchsorted(grid.values[2], x))
        assert grid.occupied[index] == expected


def test_rotating_disk_cobstacle_is_the_2d_one_extruded() -> None:
    grown = DiskMinkowskiSum(OBSTACLES[1], 1.5)
    grid = rotating_disk_cobstacle(grown, (10.0, 25.0), (-10.0, 0.0), counts=(40, 30, 16))
    assert extrusion_mismatch(grid) == 0
    y, x = np.meshgrid(grid.values[1], grid.values[2], indexing="ij")
    oracle = shapely.distance(shapely.Polygon(OBSTACLES[1]), shapely.points(x.ravel(), y.ravel())) <= 1.5
    np.testing.assert_array_equal(grid.occupied[0].ravel(), oracle)


def test_off_centre_disk_is_not_an_extrusion() -> None:
    grown = DiskMinkowskiSum(OBSTACLES[0], 1.0)
    grid = rotating_disk_cobstacle(grown, (0.0, 14.0), (-2.0, 12.0), counts=(30, 30, 8), center=(2.0, 0.0))
    assert extrusion_mismatch(grid) > 0
    theta = grid.values[0][3]
    y, x = np.meshgrid(grid.values[1], grid.values[2], indexing="ij")
    centres = np.column_stack([x.ravel() + 2 * np.cos(theta), y.ravel() + 2 * np.sin(theta)])
    oracle = shapely.distance(shapely.Polygon(OBSTACLES[0]), shapely.points(centres)) <= 1.0
    np.testing.assert_array_equal(grid.occupied[3].ravel(), oracle)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: pr_cobstacle(PRArm(), [np.array([[0.0, 0.0], [1.0, 1.0]])]), r"obstacles\[0\]: expected at least 3"),
        (lambda: pr_cobstacle(PRArm(), []), "at least one polygon"),
        (lambda: pr_cobstacle(PRArm(), OBSTACLES, x_count=1), "x.count"),
        (lambda: sampled_cobstacle(np.array([[0, 0], [2, 2], [2, 0], [0, 2.0]]), OBSTACLES, (0, 1), (0, 1)), "robot: not simple"),
        (lambda: sampled_cobstacle(ROBOT_L, OBSTACLES, (1, 0), (0, 1)), "^x_range: expected low < high"),
        (lambda: sampled_cobstacle(ROBOT_L, [np.array([[0, 0], [np.nan, 1], [1, 0.0]])], (0, 1), (0, 1)), "finite"),
        (lambda: rotating_disk_cobstacle(DiskMinkowskiSum(OBSTACLES[0], 1.0), (0, 1), (0, 1), center=(np.nan, 0)), "center"),
    ],
)
def test_bad_input(call: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        call()  # type: ignore[operator]


GROWN = DiskMinkowskiSum(OBSTACLES[0], 1.0)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: rotating_disk_cobstacle(GROWN, (0, 1, 2), (0, 1)), r"^x_range: expected an array of shape \(2\), got shape \(3,\)$"),
        (lambda: rotating_disk_cobstacle(GROWN, (0, 1), "ab"), r"^y_range: expected numbers, got 'ab'$"),
        (lambda: rotating_disk_cobstacle(GROWN, (0, 1), (0, np.inf)), "^y_range: expected finite numbers"),
        (lambda: sampled_cobstacle(ROBOT_L, OBSTACLES, None, (0, 1)), "^x_range: expected numbers, got None$"),
        (lambda: sampled_cobstacle(ROBOT_L, OBSTACLES, (0, 1), (2, 2)), "^y_range: expected low < high, got 2.0 and 2.0$"),
        (lambda: sampled_cobstacle(ROBOT_L, None, (0, 1), (0, 1)), "^obstacles: expected a sequence of polygons, got None$"),
        (lambda: pr_cobstacle(PRArm(), None), "^obstacles: expected a sequence of polygons, got None$"),
        (lambda: pr_cobstacle(PRArm(), OBSTACLES[0]), "^obstacles: expected a sequence of polygons"),  # one polygon, not a list of them
        (lambda: rotating_disk_cobstacle(GROWN, (0, 1), (0, 1), (10, 10)), r"^counts: expected \(n_x, n_y, n_theta\), got \(10, 10\)$"),
        (lambda: sampled_cobstacle(ROBOT_L, OBSTACLES, (0, 1), (0, 1), None), r"^counts: expected \(n_x, n_y, n_theta\), got None$"),
        (lambda: sampled_cobstacle(ROBOT_L, OBSTACLES, (0, 1), (0, 1), (10, 1, 4)), r"^counts\[1\]: expected an integer >= 2, got 1$"),
        (lambda: pr_cobstacle(PRArm(), OBSTACLES, theta_count=2.5), "^theta_count: expected a positive integer, got the number 2.5$"),
    ],
)
def test_bad_ranges_counts_and_obstacle_lists_name_the_argument(call: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        call()  # type: ignore[operator]


@pytest.mark.parametrize(
    "call",
    [
        lambda: rotating_disk_cobstacle(GROWN, (0, 1), (0, 1), (4, 4, 2), progress=5),
        lambda: sampled_cobstacle(ROBOT_L, OBSTACLES, (0, 1), (0, 1), (4, 4, 2), progress=5),
        lambda: pr_cobstacle(PRArm(), OBSTACLES, 4, 2, progress=5),
    ],
    ids=["rotating-disk", "sampled", "pr"],
)
def test_a_progress_that_is_not_callable_is_refused_naming_it(call: object) -> None:
    with pytest.raises(InputError, match=r"^progress: expected None or a callable progress\(done, total\), got the number 5$"):
        call()  # type: ignore[operator]


def test_coordinates_beyond_the_bound_are_refused_not_answered_wrongly() -> None:
    """A robot of 1e200 covers the whole window, but the kernels' cross products overflowed and a slice came back empty."""
    robot = np.array([[-1.0, -0.4], [1.0, -0.4], [1.0, 0.4], [-1.0, 0.4]])
    obstacle = np.array([[3.0, 3.0], [6.0, 3.5], [5.0, 6.0], [2.5, 5.0]])
    with pytest.raises(InputError, match=r"^robot: expected numbers within \+-1e6, got -1e\+200$"):
        sampled_cobstacle(robot * 1e200, [obstacle], (0, 8), (0, 8), (10, 10, 4))
    with pytest.raises(InputError, match=r"^obstacles\[1\]: expected numbers within \+-1e6"):
        sampled_cobstacle(robot, [obstacle, obstacle * 1e200], (0, 8), (0, 8), (10, 10, 4))
    with pytest.raises(InputError, match=r"^obstacles\[0\]: expected numbers within \+-1e6"):
        pr_cobstacle(PRArm(), [obstacle * 1e7])
    grid = sampled_cobstacle(robot * 1e5, [obstacle], (0, 8), (0, 8), (10, 10, 4))  # within the bound: covers the window
    assert grid.occupied.all()
