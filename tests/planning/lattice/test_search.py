"""SE(2) lattice search: hand-known optimal costs, unreachable goals, swept vs sampled edges, bad input."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from motionlab.geometry.footprint_fcl import FclFootprint
from motionlab.geometry.footprint_kernels import FootprintKernel
from motionlab.geometry.shapes import Disk, Pose2, Rectangle
from motionlab.geometry.errors import InputError
from motionlab.scenarios.problems.robot_kinds import cspace_for
from motionlab.planning.lattice.wheel_commands import commands_are_free, dd_path_follow
from motionlab.planning.lattice import search as search_module
from motionlab.planning.lattice.connections import connect_to_goal
from motionlab.planning.lattice.search import LatticeOptions, lattice_cost, lattice_search
from motionlab.planning.problem import Scenario
from motionlab.robots.diff_drive import DiffDrive
from motionlab.scenarios.ddrive.room import load_ddrive_scenario
from tests.conftest import traced_peak_bytes

FOOTPRINT = np.array([[-0.25, -0.25], [0.3, -0.25], [0.35, 0.0], [0.3, 0.25], [-0.25, 0.25]])
ROBOT = DiffDrive(0.4, 0.2, FOOTPRINT)
TURN_45 = 0.2 * math.pi / 4  # wheel travel of a 45-degree spin, L / 2 * pi / 4


def _scenario(workspace, obstacles, start, goal, name="small") -> Scenario:
    names = tuple(f"o{i}" for i in range(len(obstacles)))
    return Scenario(name, workspace, ROBOT, tuple(obstacles), names, np.array(start, float), np.array(goal, float))


def _assert_collision_free(scenario: Scenario, path: np.ndarray) -> None:
    """Every vertex free by fcl and every edge free by fine sampling (the oracle the lattice does not use)."""
    oracle = FclFootprint(ROBOT.footprint, scenario.obstacles, scenario.obstacle_names)
    for a, b in zip(path[:-1], path[1:]):
        turn = math.remainder(b[2] - a[2], 2 * math.pi)
        for t in np.linspace(0.0, 1.0, 101):
            assert not oracle.collides(np.array([*(a[:2] + t * (b[:2] - a[:2])), a[2] + t * turn]))


@pytest.mark.parametrize("algorithm", ["astar", "dijkstra"])
@pytest.mark.parametrize(
    ("headings", "goal", "cost"),
    [
        (8, [0.5, 0.0], 0.5),  # five cells straight ahead
        (8, [0.3, 0.3], TURN_45 + 0.3 * math.sqrt(2)),  # one 45-degree turn, three diagonal cells
        (4, [0.3, 0.3], 2 * TURN_45 + 0.6),  # a 90-degree turn between two legs
        (8, [0.0, 0.0], 0.0),  # already there
    ],
)
def test_empty_room_optimal_costs(algorithm, headings, goal, cost):
    scenario = _scenario(Rectangle(0, 0, 1, 1), [], [0.0, 0.0, 0.0], goal)
    result = lattice_search(scenario, LatticeOptions(resolution=0.1, headings=headings, algorithm=algorithm))
    assert result.status == "solved"
    assert result.cost == pytest.approx(cost)
    assert cspace_for(scenario).path_length(result.path) == pytest.approx(cost)
    np.testing.assert_allclose(result.path[-1][:2], goal, atol=1e-12)


def _corridor(goal_x: float) -> Scenario:
    """A corridor too narrow to turn in: only the row y = 0.1 is free, heading 0."""
    walls = [Rectangle(0.0, 0.38, 2.0, 0.6), Rectangle(0.0, -0.4, 2.0, -0.18)]
    return _scenario(Rectangle(0, 0, 2, 0.2), walls, [1.0, 0.1, 0.0], [goal_x, 0.1])


@pytest.mark.parametrize("edge_check", ["sampled", "swept"])
def test_corridor_goal_behind_is_reached_backwards(edge_check):
    result = lattice_search(_corridor(0.5), LatticeOptions(resolution=0.1, edge_check=edge_check))
    assert result.status == "solved"
    assert result.cost == pytest.approx(0.5)
    np.testing.assert_allclose(result.path[:, 2], 0.0)
    np.testing.assert_allclose(result.path[:, 0], np.linspace(1.0, 0.5, 6))


def test_unreachable_goal_returns_the_closest_reachable_path():
    walls = [Rectangle(0.0, 0.38, 2.0, 0.6), Rectangle(0.0, -0.4, 2.0, -0.18), Rectangle(1.5, -0.4, 1.6, 0.6)]
    scenario = _scenario(Rectangle(0, 0, 2, 0.2), walls, [0.5, 0.1, 0.0], [1.9, 0.1])
    result = lattice_search(scenario, LatticeOptions(resolution=0.1))
    assert result.status == "unreachable"
    # The footprint's nose (0.35 ahead) stops the reference point at x = 1.1, short of the wall at x = 1.5.
    np.testing.assert_allclose(result.path[-1], [1.1, 0.1, 0.0], atol=1e-12)
    assert result.goal_error == pytest.approx(0.8)
    _assert_collision_free(scenario, result.path)


def test_swept_edges_catch_an_obstacle_the_samples_skip():
    """A tiny disk on the arc of the footprint's corner, between two of the ten samples of a 45-degree turn."""
    corner = FOOTPRINT[3]
    rho, phi = float(np.hypot(*corner)), float(np.arctan2(corner[1], corner[0]))
    angle = phi + math.radians(2.5)  # halfway between the samples at 0 and 5 degrees
    pebble = Disk(0.002, Pose2(1.0 + rho * math.cos(angle), 1.0 + rho * math.sin(angle)))
    scenario = _scenario(Rectangle(0, 0, 2, 2), [pebble], [1.0, 1.0, 0.0], [1.0, 1.0, math.pi / 4])
    space = cspace_for(scenario)
    sampled = lattice_search(scenario, LatticeOptions(resolution=0.1, edge_check="sampled"))
    swept = lattice_search(scenario, LatticeOptions(resolution=0.1, edge_check="swept"))
    through_pebble = np.array([[1.0, 1.0, 0.0], [1.0, 1.0, math.pi / 4]])
    assert not commands_are_free(space, through_pebble[0], dd_path_follow(through_pebble, ROBOT))
    # The 10 samples pass the direct 45-degree spin; the swept check of the path found refuses it, the
    # spin leaves the lattice and the search runs again.
    assert sampled.status == "solved" and sampled.repaired_edges == 1 and sampled.cost > TURN_45
    assert commands_are_free(space, sampled.path[0], dd_path_follow(sampled.path, ROBOT))
    assert swept.status == "solved" and swept.repaired_edges == 0 and swept.cost > TURN_45
    assert commands_are_free(space, swept.path[0], dd_path_follow(swept.path, ROBOT))


def test_repair_rounds_check_each_final_motion_once(monkeypatch: pytest.MonkeyPatch) -> None:
    """The pebble scenario searches twice; the final motions near the goal do not depend on the removed spin."""
    corner = FOOTPRINT[3]
    rho, phi = float(np.hypot(*corner)), float(np.arctan2(corner[1], corner[0]))
    angle = phi + math.radians(2.5)
    pebble = Disk(0.002, Pose2(1.0 + rho * math.cos(angle), 1.0 + rho * math.sin(angle)))
    scenario = _scenario(Rectangle(0, 0, 2, 2), [pebble], [1.0, 1.0, 0.0], [1.05, 1.0, math.pi / 4])
    options = LatticeOptions(resolution=0.1, edge_check="sampled")
    uncounted = lattice_search(scenario, options)
    checked: list[tuple[float, ...]] = []

    def counted(cspace, pose, goal):  # type: ignore[no-untyped-def]
        checked.append(tuple(pose))
        return connect_to_goal(cspace, pose, goal)

    monkeypatch.setattr(search_module, "connect_to_goal", counted)
    result = lattice_search(scenario, options)
    assert result.repaired_edges >= 1 and result.status == "solved"
    assert len(checked) == len(set(checked))  # no vertex's final motion checked twice
    np.testing.assert_array_equal(result.path, uncounted.path)  # and the same answer
    assert commands_are_free(cspace_for(scenario), result.path[0], dd_path_follow(result.path, ROBOT))


@pytest.mark.parametrize("resolution", [0.1, 0.05])
def test_room_astar_matches_dijkstra_with_fewer_expansions(resolution):
    room = load_ddrive_scenario()
    astar = lattice_search(room, LatticeOptions(resolution=resolution, algorithm="astar"))
    dijkstra = lattice_search(room, LatticeOptions(resolution=resolution, algorithm="dijkstra"))
    assert astar.status == dijkstra.status == "solved"
    assert astar.cost == pytest.approx(dijkstra.cost)
    assert astar.expansions < dijkstra.expansions
    assert astar.vertex_checks == astar.free.size
    space = cspace_for(room)
    assert all(space.is_motion_valid(a, b) for a, b in zip(astar.path[:-1], astar.path[1:]))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"resolution": 0.0}, "resolution: expected a positive"),
        ({"resolution": -0.1}, "resolution: expected a positive"),
        ({"resolution": float("inf")}, "resolution: expected a positive"),
        ({"headings": 6}, "headings: expected 4 or 8, got 6"),
        ({"headings": 8.0}, r"^headings: expected 4 or 8, got 8\.0$"),  # a float was taken for the count
        ({"algorithm": "bfs"}, "algorithm"),
        ({"edge_check": "exactish"}, "edge_check"),
        ({"edge_samples": 1}, "edge_samples"),
    ],
)
def test_bad_options_are_rejected(kwargs, message):
    with pytest.raises(InputError, match=message):
        LatticeOptions(**kwargs)


@pytest.mark.parametrize(("vertices", "extra_obstacles", "resolution"), [(5, 0, 0.25), (64, 0, 0.5), (5, 300, 0.5)])
def test_lattice_estimate_bounds_the_measured_peak_memory_with_footprint_and_obstacles(
    vertices: int, extra_obstacles: int, resolution: float
) -> None:
    room = load_ddrive_scenario()
    angles = 2 * np.pi * np.arange(vertices) / vertices
    robot = DiffDrive(room.robot.wheel_base, room.robot.wheel_radius, 0.25 * np.column_stack([np.cos(angles), np.sin(angles)]))
    rng = np.random.default_rng(vertices + extra_obstacles)
    disks = tuple(Disk(0.005, Pose2(float(x), float(y))) for x, y in rng.uniform([0.6, 0.6], [2.6, 2.2], (extra_obstacles, 2)))
    scenario = dataclasses.replace(
        room, robot=robot, obstacles=room.obstacles + disks, obstacle_names=room.obstacle_names + tuple(f"d{k}" for k in range(len(disks)))
    )
    options = LatticeOptions(resolution=resolution)
    cost = lattice_cost(scenario.workspace, options, "--res", len(scenario.obstacles), vertices)
    assert traced_peak_bytes(lambda: lattice_search(scenario, options)) <= cost.memory_bytes  # with 64 vertices and no vertex term the estimate was ~20x too small


def _round_robot_between_walls(vertices: int) -> Scenario:
    """A robot of radius 0.2 with ``vertices`` vertices, and a door 0.45 wide in a wall across a 3 x 2 room."""
    angles = 2 * math.pi * np.arange(vertices) / vertices
    robot = DiffDrive(0.4, 0.1, 0.2 * np.column_stack([np.cos(angles), np.sin(angles)]), 3.0)
    walls = (Rectangle(1.5, 0.0, 1.6, 0.7), Rectangle(1.5, 1.15, 1.6, 2.0))
    return Scenario("door", Rectangle(0, 0, 3, 2), robot, walls, ("low", "high"), np.array([0.5, 0.925, 0.0]), np.array([2.5, 0.925, np.nan]))


def test_swept_checks_of_a_many_vertex_footprint_run_in_bounded_batches():
    # One kernel call per heading used to project every edge's 48-point hull on its 1,128 pair axes at once
    # (1.2 GB here; a 100-vertex footprint ran out of memory in a 6 x 3 room).
    scenario = _round_robot_between_walls(24)
    options = LatticeOptions(resolution=0.2, headings=4, edge_check="swept")
    results = []
    peak = traced_peak_bytes(lambda: results.append(lattice_search(scenario, options)))
    assert peak < 200e6
    result = results[0]
    assert result.status == "solved"
    oracle = FclFootprint(scenario.robot.footprint, scenario.obstacles, scenario.obstacle_names)
    for a, b in zip(result.path[:-1], result.path[1:]):  # every edge of this path is a drive or a turn, sampled densely
        assert not any(oracle.collides(a + t * (b - a)) for t in np.linspace(0.0, 1.0, 200))


def test_the_swept_estimate_counts_every_projection_the_checks_make(monkeypatch: pytest.MonkeyPatch):
    # The oracle: the projections (point sets x axes x points) the kernel is actually asked for, counted per call.
    scenario = _round_robot_between_walls(12)
    options = LatticeOptions(resolution=0.25, headings=8, edge_check="swept")
    counted = [0]
    kernel_hull_hits = FootprintKernel.hull_hits

    def counting(self, points, axes):  # type: ignore[no-untyped-def]
        counted[0] += points.shape[0] * axes.shape[1] * points.shape[1]
        return kernel_hull_hits(self, points, axes)

    monkeypatch.setattr(FootprintKernel, "hull_hits", counting)
    lattice_search(scenario, options)
    swept = lattice_cost(scenario.workspace, options, obstacles=2, footprint_vertices=12).work_s
    sampled = lattice_cost(scenario.workspace, dataclasses.replace(options, edge_check="sampled"), obstacles=2, footprint_vertices=12).work_s
    assert (swept - sampled) / search_module.SWEPT_ELEMENT_S >= counted[0] > 0


@pytest.mark.parametrize("samples", [search_module.MAX_EDGE_SAMPLES + 1, 10**6])
def test_more_edge_samples_than_the_bound_are_refused_up_front(samples: int) -> None:
    # 10,000 samples ran for more than 15 s in the room, a million ran out of memory building the samples.
    with pytest.raises(InputError, match=r"^edge_samples: expected at most 1,000 configurations per edge"):
        LatticeOptions(edge_samples=samples)


def test_the_estimate_counts_edge_samples_and_names_them_when_they_dominate() -> None:
    room = load_ddrive_scenario()
    default = lattice_cost(room.workspace, LatticeOptions(), "--res")
    many = lattice_cost(room.workspace, LatticeOptions(edge_samples=search_module.MAX_EDGE_SAMPLES), "--res")
    assert default.field == "--res" and many.field == "edge_samples"
    assert many.work_s > 90 * default.work_s  # 2,001 poses per vertex against 21
    assert lattice_cost(room.workspace, LatticeOptions(edge_samples=1000, edge_check="swept")).work_s == lattice_cost(
        room.workspace, LatticeOptions(edge_check="swept")
    ).work_s  # swept edges take no samples


def test_sampled_edges_are_checked_in_batches_no_larger_than_the_vertex_check(monkeypatch: pytest.MonkeyPatch) -> None:
    # One kernel call per heading took every edge's samples at once: 300 samples per edge held 300 / 8 times the vertex check's poses.
    room = load_ddrive_scenario()
    options = LatticeOptions(resolution=0.5, edge_samples=300)
    rows: list[int] = []
    kernel_pose_hits = FootprintKernel.pose_hits

    def counting(self, poses):  # type: ignore[no-untyped-def]
        rows.append(len(np.asarray(poses).reshape(-1, 3)))
        return kernel_pose_hits(self, poses)

    monkeypatch.setattr(FootprintKernel, "pose_hits", counting)
    result = lattice_search(room, options)
    assert result.status == "solved"
    assert max(rows) == result.free.size  # the vertex check itself; no edge batch beyond it
