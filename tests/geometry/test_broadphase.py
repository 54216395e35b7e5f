"""Spatial-grid broadphase: identical pair sets to all-pairs, fcl's manager and shapely; bounds; bad input."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from motionlab.geometry.broadphase import (
    FclBroadphase,
    SpatialGrid,
    all_pairs_collisions,
    fcl_manager_collisions,
    naive_segment_tests,
)
from motionlab.geometry.polygons import polygons_collide
from motionlab.geometry.errors import InputError
from motionlab.geometry.vehicles import Fleet, VehicleShape

CAR = VehicleShape.rectangle(4.5, 1.8, "car")
TRUCK = VehicleShape.rectangle(12.0, 2.5, "truck")
ARROW = VehicleShape(np.array([[-2.0, -1.0], [2.5, -1.0], [3.0, 0.0], [2.5, 1.0], [-2.0, 1.0], [-1.0, 0.0]]), "arrow")


def _crowd(rng: np.random.Generator, n: int, shapes: list[VehicleShape], area: float) -> tuple[Fleet, np.ndarray]:
    fleet = Fleet.of(shapes, rng.integers(0, len(shapes), n))
    side = math.sqrt(area)
    poses = np.column_stack([rng.uniform(0, side, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    return fleet, poses


def _shapely_pairs(fleet: Fleet, poses: np.ndarray) -> set[tuple[int, int]]:
    polygons = fleet.polygons(poses)
    geometries = [shapely.Polygon(p[:c]) for p, c in zip(polygons, fleet.counts)]
    tree = shapely.STRtree(geometries)
    left, right = tree.query(geometries, predicate="intersects")
    return {(int(i), int(j)) for i, j in zip(left, right) if i < j}


@pytest.mark.parametrize("spacing", [None, 1.0, 2.7, 30.0])
@pytest.mark.parametrize("shapes", [[CAR], [CAR, TRUCK], [CAR, ARROW]], ids=["cars", "cars+trucks", "non-convex"])
def test_grid_matches_all_pairs_and_shapely(shapes, spacing) -> None:
    fleet, poses = _crowd(np.random.default_rng(5), 600, shapes, area=600 * 30.0)
    grid = SpatialGrid.for_fleet(fleet, spacing).collisions(fleet, poses)
    brute = all_pairs_collisions(fleet, poses)
    assert grid.as_set() == brute.as_set() == _shapely_pairs(fleet, poses)
    assert len(grid.pairs) > 50  # the crowd really collides
    assert grid.candidates < brute.candidates
    assert np.all(grid.pairs[:, 0] < grid.pairs[:, 1])
    np.testing.assert_array_equal(grid.pairs, np.unique(grid.pairs, axis=0))


@pytest.mark.parametrize("shapes", [[CAR], [CAR, TRUCK]], ids=["cars", "cars+trucks"])
def test_grid_matches_fcl_manager(shapes) -> None:
    fleet, poses = _crowd(np.random.default_rng(6), 800, shapes, area=800 * 40.0)
    grid = SpatialGrid.for_fleet(fleet).collisions(fleet, poses)
    assert grid.as_set() == fcl_manager_collisions(fleet, poses).as_set() == all_pairs_collisions(fleet, poses).as_set()


def test_fcl_broadphase_reuses_objects_across_steps() -> None:
    rng = np.random.default_rng(8)
    fleet, poses = _crowd(rng, 300, [CAR], area=300 * 30.0)
    manager = FclBroadphase(fleet)
    for _ in range(3):
        poses = poses + np.column_stack([rng.normal(0, 1.0, (300, 2)), rng.normal(0, 0.1, 300)])
        assert manager.collisions(poses).as_set() == _shapely_pairs(fleet, poses)


@settings(max_examples=80, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(-4.0, 1.2))
def test_candidates_are_exactly_the_pairs_in_cells_at_most_k_apart(seed, log_spacing) -> None:
    """Brute force over all pairs, for d from 1e-4 (k = 50,000) to 16 (k = 1)."""
    rng = np.random.default_rng(seed)
    centers = rng.uniform(-20, 20, (120, 2))
    grid = SpatialGrid(2.5, 0.9, 10.0**log_spacing)
    candidates = {tuple(p) for p in grid.candidate_pairs(centers).tolist()}
    i, j = np.triu_indices(len(centers), 1)
    cells = grid.cells(centers)
    near = np.abs(cells[i] - cells[j]).max(axis=1) <= grid.reach
    assert candidates == {(int(a), int(b)) for a, b in zip(i[near], j[near])}
    close = np.linalg.norm(centers[i] - centers[j], axis=1) <= 2 * grid.circumradius
    assert not np.any(close & ~near)  # every pair within 2R is a candidate


@pytest.mark.parametrize("spacing", [1e-3, 1e-4, 1e-6])
def test_tiny_spacings_find_the_pairs_shapely_finds(spacing) -> None:
    """A (2k+1)^2 neighbourhood of up to 6e14 cells is searched as 3 x 3 super-cells: it took hours cell by cell."""
    two = Fleet.of([VehicleShape.rectangle(4.0, 2.0)], [0, 0])
    assert SpatialGrid(5.0, 1.0, spacing).collisions(two, [[0, 0, 0], [3, 0, 0]]).as_set() == {(0, 1)}
    fleet, poses = _crowd(np.random.default_rng(9), 400, [CAR, TRUCK], area=400 * 30.0)
    grid = SpatialGrid.for_fleet(fleet, spacing)
    assert grid.collisions(fleet, poses).as_set() == _shapely_pairs(fleet, poses)
    assert len(grid.candidate_pairs(poses[:, :2])) < 10 * len(fleet)  # neighbours within ~2R only


def test_a_coarse_grid_gives_the_same_answer_in_small_blocks(monkeypatch) -> None:
    """With d = 1 km every pair is a candidate; blocks of ~1000 candidates bound the memory, not the answer."""
    from motionlab.geometry import broadphase

    fleet, poses = _crowd(np.random.default_rng(4), 300, [CAR, TRUCK], area=300 * 30.0)
    grid = SpatialGrid.for_fleet(fleet, 1000.0)
    whole = grid.collisions(fleet, poses)
    monkeypatch.setattr(broadphase, "PAIR_BLOCK", 1000)
    blocked = grid.collisions(fleet, poses)
    assert blocked.as_set() == whole.as_set() == _shapely_pairs(fleet, poses)
    assert blocked.candidates == whole.candidates == 300 * 299 // 2
    assert blocked.exact_tests == whole.exact_tests
    np.testing.assert_array_equal(grid.candidate_pairs(poses[:, :2]), np.column_stack(np.triu_indices(300, 1)))


def test_reach_and_cells_checked() -> None:
    assert SpatialGrid(2.0, 1.0).spacing == 4.0
    assert SpatialGrid(2.0, 1.0).cells_checked == 9
    assert SpatialGrid(2.0, 1.0, 1.0).cells_checked == (2 * 4 + 1) ** 2
    assert SpatialGrid(2.0, 1.0, 3.0).reach == 2
    np.testing.assert_array_equal(SpatialGrid(2.0, 1.0, 2.0).cells([[1.0, -1.0], [2.9, 3.0]]), [[1, 0], [1, 2]])


def test_single_occupancy_bound_holds_for_collision_free_cars() -> None:
    grid = SpatialGrid(CAR.circumradius, CAR.inradius, 0.99 * CAR.inradius * math.sqrt(2))
    assert grid.single_occupancy and not SpatialGrid(CAR.circumradius, CAR.inradius).single_occupancy
    rng = np.random.default_rng(2)
    fleet, poses = _crowd(rng, 3000, [CAR], area=3000 * 12.0)
    free = np.ones(len(fleet), dtype=bool)
    free[all_pairs_collisions(fleet, poses).pairs.ravel()] = False  # keep only vehicles that touch nothing
    _, per_cell = np.unique(grid.cells(poses[free, :2]), axis=0, return_counts=True)
    assert per_cell.max() == 1


def test_packing_bound_admits_bumper_to_bumper_lanes_and_matches_its_formula() -> None:
    grid = SpatialGrid(CAR.circumradius, CAR.inradius)
    width, height = 1000.0, 14.0
    bumper_to_bumper = math.floor(width / np.ptp(CAR.local_vertices[:, 0])) * math.floor(height / 1.8)
    assert bumper_to_bumper <= grid.max_vehicles(width, height)
    r = CAR.inradius
    assert grid.max_vehicles(width, height) == math.floor((width + 2 * r) * (height + 2 * r) / (math.pi * r * r))


def test_vehicle_radii_against_closed_forms() -> None:
    assert CAR.circumradius == pytest.approx(math.hypot(2.25, 0.9))
    assert CAR.inradius == pytest.approx(0.9)
    assert ARROW.inradius == pytest.approx(1.0)  # the notch at (-1, 0)
    assert ARROW.circumradius == pytest.approx(3.0)
    fleet = Fleet.of([CAR, TRUCK], [0, 1, 1])
    assert fleet.circumradius == TRUCK.circumradius and fleet.inradius == CAR.inradius
    np.testing.assert_array_equal(fleet.counts, [4, 4, 4])


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: SpatialGrid(1.0, 2.0), "smaller than inradius"),
        (lambda: SpatialGrid(2.0, 1.0, 0.0), r"spacing \(d\): expected a positive"),
        (lambda: SpatialGrid(2.0, 1.0, -3.0), r"spacing \(d\)"),
        (lambda: SpatialGrid(float("nan"), 1.0), "circumradius: expected a finite"),
        (lambda: VehicleShape(np.array([[0, 0], [1, 0]])), "at least 3 vertices"),
        (lambda: VehicleShape(np.array([[-1, -1], [1, 1], [1, -1], [-1, 1]])), "not simple"),
        (lambda: VehicleShape(np.array([[1, 1], [2, 1], [1, 2]])), "strictly inside"),
        (lambda: VehicleShape(np.column_stack([np.cos(np.arange(12) / 2), np.sin(np.arange(12) / 2)])), "at most 10"),
        (lambda: VehicleShape.rectangle(float("nan"), 2.0), "car.length"),
        (lambda: Fleet.of([CAR], [0, 1]), r"kinds: expected .* in \[0, 1\)"),
        (lambda: Fleet.of([CAR], [0]).polygons([[0.0, np.nan, 0.0]]), "poses: expected finite"),
        (lambda: Fleet.of([CAR], [0, 0]).polygons([[0.0, 0.0, 0.0]]), r"poses: expected an array of shape \(2x3\)"),
        (lambda: FclBroadphase(Fleet.of([ARROW], [0])), "needs convex vehicles"),
        (lambda: SpatialGrid(1.0, 0.5).collisions(Fleet.of([CAR], [0]), [[0, 0, 0]]), "circumradius"),
        (lambda: SpatialGrid(3.0, 0.5, 1e-9).cells([[1e3, 0.0]]), r"^grid.spacing \(d\): d = 1e-09 m is too fine .* use d >= 1.9e-06 m$"),
    ],
)
def test_bad_input_gets_a_clear_error(build, message) -> None:
    with pytest.raises(InputError, match=message):
        build()


def test_all_pairs_gives_the_same_answer_in_small_blocks(monkeypatch) -> None:
    from motionlab.geometry import broadphase

    fleet, poses = _crowd(np.random.default_rng(4), 300, [CAR, TRUCK], area=300 * 30.0)
    whole = all_pairs_collisions(fleet, poses)
    monkeypatch.setattr(broadphase, "PAIR_BLOCK", 1000)  # ~3 rows per block
    blocked = all_pairs_collisions(fleet, poses)
    np.testing.assert_array_equal(blocked.pairs, whole.pairs)
    assert blocked.candidates == whole.candidates == 300 * 299 // 2


def test_naive_segment_tests_counts_every_edge_pair_of_every_polygon_pair() -> None:
    """Oracle: sum polygons_collide's own segment_tests over all pairs of real vehicle polygons."""
    shapes = [VehicleShape.rectangle(4.5, 1.8), VehicleShape(np.array([[-2, -1], [2, -1], [2.5, 0], [2, 1], [-2, 1]]), "van")]
    kinds = np.array([0, 1, 1, 0, 1, 0, 0])
    fleet = Fleet.of(shapes, kinds)
    poses = np.column_stack([10.0 * np.arange(len(kinds)), np.zeros((len(kinds), 2))])
    polygons = [placed[:count] for placed, count in zip(fleet.polygons(poses), fleet.counts)]
    counted = sum(polygons_collide(p, q).segment_tests for p, q in itertools.combinations(polygons, 2))
    assert naive_segment_tests(fleet.counts) == counted == sum(a * b for a, b in itertools.combinations(fleet.counts, 2))
    assert naive_segment_tests([6] * 300) == 300 * 299 // 2 * 36


@pytest.mark.parametrize("bad", [[2, 4], [4.0, 4.0], [[4, 4]]])
def test_naive_segment_tests_rejects_non_polygon_counts(bad) -> None:
    with pytest.raises(InputError, match="vertex_counts: expected a list of integers >= 3"):
        naive_segment_tests(bad)


@pytest.mark.parametrize("fleet", ["x", None, [VehicleShape]])
def test_the_fcl_broadphase_names_a_fleet_that_is_not_one(fleet: object) -> None:
    with pytest.raises(InputError, match=rf"^fleet: expected a Fleet, got {type(fleet).__name__}$"):
        FclBroadphase(fleet)  # type: ignore[arg-type]
