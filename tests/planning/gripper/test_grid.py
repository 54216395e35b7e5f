"""The chain-structured C-space grid against per-configuration python-fcl checks."""

from __future__ import annotations

import math

import fcl
import numpy as np
import pytest

from motionlab.geometry.fcl_shapes import to_fcl
from motionlab.geometry.obb import obb_overlap, shapes_from_boxes
from motionlab.geometry.errors import InputError
from motionlab.planning.gripper import grid as cspace_grid_module
from motionlab.geometry.budget import available_memory
from motionlab.planning.gripper.grid import (
    FREE, SELF, CSpaceGrid, GripperEnv, check_resolution, cspace_cost, cspace_grid, obstacle_cost, self_collision_map,
)
from motionlab.planning.gripper.fcl_oracle import FclGripperChecker
from motionlab.robots.gripper import GRIPPER_BOXES, Gripper
from motionlab.scenarios.gripper.env import load_gripper_env, sample_env_paths
from tests.conftest import traced_peak_bytes

ENVS = {path.stem: load_gripper_env(path) for path in sample_env_paths()}


def fcl_labels(checker: FclGripperChecker, grid: CSpaceGrid) -> np.ndarray:
    """Brute force: the fcl label of every grid configuration, one at a time."""
    a1, a2, a3 = grid.axes()
    return np.array([[[checker.label([x, y, z]) for z in a3] for y in a2] for x in a1])


def contested_pairs(env: GripperEnv, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per configuration, the checked box pair (robot box vs obstacle, or link 1 vs a gripper box)
    whose bounding circles overlap most: the pair closest to deciding the configuration."""
    boxes = env.robot.fk_batch(q)
    count = len(env.obstacles)
    others = np.concatenate([np.broadcast_to(env.obstacles, (len(q), count, 5)), boxes[:, GRIPPER_BOXES]], axis=1)
    firsts = np.concatenate([np.arange(5).repeat(count), np.zeros(3, dtype=int)])
    seconds = np.concatenate([np.tile(np.arange(count), 5), count + np.arange(3)])
    a, b = boxes[:, firsts], others[:, seconds]
    radius = np.hypot(a[..., 2], a[..., 3]) + np.hypot(b[..., 2], b[..., 3])
    gap = np.hypot(a[..., 0] - b[..., 0], a[..., 1] - b[..., 1]) - radius
    pick = np.argmin(gap, axis=1)
    rows = np.arange(len(q))
    return a[rows, pick], b[rows, pick]


def test_sat_agrees_with_fcl_on_1e5_random_configurations() -> None:
    rng = np.random.default_rng(2026)
    request = fcl.CollisionRequest()
    sat_all, oracle_all = [], []
    for env in ENVS.values():
        first, second = contested_pairs(env, rng.uniform(0.0, 2.0 * math.pi, (25_000, 3)))
        sat_all.append(obb_overlap(first, second))
        pairs = zip(shapes_from_boxes(first), shapes_from_boxes(second))
        oracle_all.append([fcl.collide(to_fcl(x), to_fcl(y), request, fcl.CollisionResult()) > 0 for x, y in pairs])
    sat, oracle = np.concatenate(sat_all), np.concatenate(oracle_all)
    assert len(sat) >= 100_000
    assert 0.1 < oracle.mean() < 0.9  # both outcomes well represented
    np.testing.assert_array_equal(sat, oracle)


@pytest.mark.parametrize("self_collision", [True, False])
@pytest.mark.parametrize("name", sorted(ENVS))
def test_grid_equals_brute_force_fcl_loop(name: str, self_collision: bool) -> None:
    env = ENVS[name]
    grid = cspace_grid(env, (12, 13, 14), self_collision=self_collision)
    checker = FclGripperChecker(env, self_collision=self_collision)
    np.testing.assert_array_equal(grid.labels, fcl_labels(checker, grid))
    free = [checker.is_free(q) for q in np.stack(np.meshgrid(*grid.axes(), indexing="ij"), axis=-1).reshape(-1, 3)]
    np.testing.assert_array_equal(grid.free.ravel(), free)


@pytest.mark.parametrize("seed", range(8))
def test_random_environments_label_like_fcl(seed: int) -> None:
    """Random robots and obstacles (continuous values, so no exact contact at grid points)."""
    rng = np.random.default_rng(seed)
    count = int(rng.integers(0, 5))
    rows = np.column_stack(
        [rng.uniform(-4, 4, (count, 2)), rng.uniform(0.05, 1.0, (count, 2)), rng.uniform(-3.2, 3.2, count)]
    )
    env = GripperEnv(Gripper(*rng.uniform(-0.5, 0.5, 2), *rng.uniform(0.3, 2.5, 2)), rows)
    grid = cspace_grid(env, (7, 6, 5))
    checker = FclGripperChecker(env)
    np.testing.assert_array_equal(grid.labels, fcl_labels(checker, grid))


def test_random_configurations_label_like_fcl() -> None:
    """Off-grid check of the broadphase: cells of a fine grid at random indices."""
    env = ENVS["gripper_cluttered"]
    grid = cspace_grid(env, (64, 48, 40))
    checker = FclGripperChecker(env)
    rng = np.random.default_rng(5)
    cells = rng.integers(0, (64, 48, 40), (1500, 3))
    q = 2 * math.pi * cells / np.array([64, 48, 40])
    expected = [checker.label(row) for row in q]
    np.testing.assert_array_equal(grid.labels[tuple(cells.T)], expected)


def test_no_obstacles_without_self_collision_is_all_free() -> None:
    grid = cspace_grid(ENVS["gripper_empty"], (30, 20, 10), self_collision=False)
    assert grid.free_fraction == 1.0
    assert np.all(grid.labels == FREE)


@pytest.mark.parametrize("name", sorted(ENVS))
def test_self_only_map_ignores_obstacles(name: str) -> None:
    env = ENVS[name]
    grid = cspace_grid(env.without_obstacles(), (12, 14, 16))
    expected = np.broadcast_to(self_collision_map(env.robot, (12, 14, 16)), (12, 14, 16))
    np.testing.assert_array_equal(grid.labels == SELF, expected)
    assert set(np.unique(grid.labels)) <= {FREE, SELF}
    assert 0.0 < grid.free_fraction < 1.0  # folding link 2 back drives the palm into link 1


def test_lowest_obstacle_index_wins_over_later_ones_and_self() -> None:
    robot = Gripper(0.0, 0.0, 2.0, 1.5)
    everywhere = [0.0, 0.0, 10.0, 10.0, 0.0]
    ring = [3.5, 0.0, 0.3, 0.3, 0.0]
    grid = cspace_grid(GripperEnv(robot, np.array([ring, everywhere])), 8)
    assert np.all(grid.labels[grid.labels != 0] == 1)  # obstacle 1 covers the whole workspace
    assert np.any(grid.labels == 0)


@pytest.mark.parametrize(
    ("resolution", "message"),
    [
        (0, "integer >= 2"),
        ((10, -5, 10), "n2: expected an integer >= 2"),
        ((10, 10, 2.5), "n3: expected an integer >= 2"),
        ((10, True, 10), "n2"),
        ((10, 10), "expected 3 values"),
        (8.0, r"resolution: expected an integer or 3 integers \(n1, n2, n3\), got 8.0"),
        ("64", "resolution: expected an integer or 3 integers"),
        ((100_000, 100_000, 100_000), "GiB available"),
    ],
)
def test_bad_resolution_refused_before_any_work(
    monkeypatch: pytest.MonkeyPatch, resolution: object, message: str
) -> None:
    def no_work(*args: object) -> None:
        raise AssertionError("collision work started before the resolution was checked")

    monkeypatch.setattr(cspace_grid_module, "overlap_unchecked", no_work)
    with pytest.raises(InputError, match=message):
        cspace_grid(ENVS["gripper_cluttered"], resolution)  # type: ignore[arg-type]


def test_bad_env_and_switch_rejected() -> None:
    with pytest.raises(InputError, match="expected a GripperEnv"):
        cspace_grid("gripper_empty.env", 8)  # type: ignore[arg-type]
    with pytest.raises(InputError, match="self_collision: expected True or False"):
        cspace_grid(ENVS["gripper_empty"], 8, self_collision="no")  # type: ignore[arg-type]


def test_a_progress_that_is_not_callable_is_refused_before_any_work(monkeypatch: pytest.MonkeyPatch) -> None:
    def no_work(*args: object) -> None:
        raise AssertionError("collision work started before progress was checked")

    monkeypatch.setattr(cspace_grid_module, "overlap_unchecked", no_work)
    with pytest.raises(InputError, match=r"^progress: expected None or a callable progress\(done, total\), got the number 5$"):
        cspace_grid(ENVS["gripper_cluttered"], 8, progress=5)  # type: ignore[arg-type]


def test_memory_estimate_uses_available_ram() -> None:
    side = round((2 * available_memory() / 128) ** (1 / 3)) + 1  # twice this machine's free RAM at 128 B per cell
    assert check_resolution((10, 10, 10)) == (10, 10, 10)  # 128 kB
    with pytest.raises(InputError, match=rf"resolution {side},{side},{side}: a grid of [\d,]+ cells needs ~[\d.,]+ GiB of memory"):
        check_resolution((side, side, side))
    with pytest.raises(InputError, match="of memory, more than the"):
        cspace_grid(ENVS["gripper_empty"], (side, side, 8 * side))  # refused before anything is allocated


def test_many_obstacles_are_refused_by_their_memory_before_any_work(monkeypatch: pytest.MonkeyPatch) -> None:
    def no_work(*args: object) -> None:
        raise AssertionError("collision work started before the obstacles' memory was checked")

    side = 64
    count = int(2 * available_memory() / (side * side * cspace_grid_module.BYTES_PER_LINK2_TEST)) + 1
    env = GripperEnv(Gripper(0.0, 0.0, 2.0, 1.5), np.broadcast_to([5.0, 5.0, 0.1, 0.1, 0.0], (count, 5)))
    monkeypatch.setattr(cspace_grid_module, "overlap_unchecked", no_work)
    with pytest.raises(InputError, match=rf"gripper: obstacles: {count:,} obstacles on a 64 x 64 x 8 grid needs ~[\d.,]+ GiB of memory"):
        cspace_grid(env, (side, side, 8))


@pytest.mark.parametrize(
    ("obstacles", "message"),
    [
        (np.ones((5, 4)), r"gripper: obstacles: expected an array of shape \(\.\.\., 5\), got shape \(5, 4\)"),
        ([[1.0, 1.0, 0.2, 1.0]], r"got shape \(1, 4\)"),
        ([2.0, 0.0, 0.5, 0.3, 0.1], r"gripper: obstacles: expected an array of shape \(K, 5\), one row \(cx, cy, half_x, half_y, angle\) per box, got shape \(5,\)"),
        ([["a", "b", "c", "d", "e"]], "gripper: obstacles: expected numbers"),
    ],
)
def test_obstacle_arrays_of_the_wrong_shape_are_refused(obstacles: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        GripperEnv(Gripper(0.0, 0.0, 2.0, 1.5), obstacles)  # type: ignore[arg-type]


def test_no_obstacles_may_be_an_empty_list() -> None:
    assert GripperEnv(Gripper(0.0, 0.0, 2.0, 1.5), []).obstacles.shape == (0, 5)  # type: ignore[arg-type]


def test_grid_points_are_at_2_pi_k_over_n() -> None:
    grid = cspace_grid(ENVS["gripper_one_box"], (4, 5, 6))
    for axis, n in zip(grid.axes(), (4, 5, 6)):
        np.testing.assert_allclose(axis, 2 * math.pi * np.arange(n) / n)


@pytest.mark.parametrize(("count", "side"), [(1, 24), (400, 24), (2000, 16)])
def test_grid_memory_estimate_with_obstacles_bounds_the_measured_peak(count: int, side: int) -> None:
    rng = np.random.default_rng(count)
    boxes = np.column_stack([rng.uniform(-2.5, 2.5, (count, 2)), np.full((count, 2), 0.01), rng.uniform(0.0, np.pi, count)])
    env = GripperEnv(Gripper(0.0, 0.0, 2.0, 1.5), boxes)
    resolution = (side, side, side)
    estimate = cspace_cost(resolution).memory_bytes + obstacle_cost(resolution, count).memory_bytes
    assert traced_peak_bytes(lambda: cspace_grid(env, resolution)) <= estimate  # ~57 bytes per (angle 1, angle 2, obstacle): the obstacle count dominates


def test_an_environment_without_a_gripper_is_refused_by_name() -> None:
    with pytest.raises(InputError, match="^cell: robot: expected a Gripper, got str"):
        GripperEnv("gripper", np.zeros((0, 5)), name="cell")  # type: ignore[arg-type]


@pytest.mark.parametrize("env", ["x", None, {"robot": None}])
def test_the_fcl_oracle_names_an_environment_that_is_not_one(env: object) -> None:
    with pytest.raises(InputError, match=rf"^env: expected a GripperEnv, got {type(env).__name__}$"):
        FclGripperChecker(env)  # type: ignore[arg-type]
