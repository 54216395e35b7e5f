"""The highway is a ring in x: vehicles that touch across its seam (x = W is x = 0) collide too."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from motionlab.geometry.broadphase import SpatialGrid, all_pairs_collisions, fcl_manager_collisions
from motionlab.geometry.vehicles import Fleet
from motionlab.scenarios.traffic.simulation import CAR, TRUCK, HighwayOptions, ring_collisions, simulate_traffic


def ring_pairs_by_shapely(fleet: Fleet, poses: np.ndarray, width: float) -> set[tuple[int, int]]:
    """Oracle: shapely intersects between every vehicle and every other one, as placed and moved on by W."""
    polygons = [vertices[:count] for vertices, count in zip(fleet.polygons(poses), fleet.counts)]
    placed = [shapely.Polygon(p) for p in polygons]
    found = set()
    for shift in (0.0, width):
        left, right = shapely.STRtree([shapely.Polygon(p + [shift, 0.0]) for p in polygons]).query(placed, predicate="intersects")
        found |= {(min(i, j), max(i, j)) for i, j in zip(left.tolist(), right.tolist()) if i != j}
    return found


def test_two_cars_overlapping_across_the_seam_collide() -> None:
    fleet = Fleet.of([CAR], [0, 0])
    width = 50.0
    poses = np.array([[width - 1.0, 1.85, 0.0], [1.0, 1.85, 0.0]])  # 2 m apart on the ring, each 4.5 m long
    assert ring_pairs_by_shapely(fleet, poses, width) == {(0, 1)}
    pairs = ring_collisions(lambda p: all_pairs_collisions(fleet, p), all_pairs_collisions, fleet, poses, width)
    assert pairs.tolist() == [[0, 1]]


@pytest.mark.parametrize("width", [20.0, 40.0])  # 20 m is shorter than 4R: vehicles sit in both seam groups
@pytest.mark.parametrize("seed", range(4))
def test_every_method_finds_shapely_ring_pairs_on_random_short_rings(seed: int, width: float) -> None:
    rng = np.random.default_rng(seed)
    fleet = Fleet.of([CAR, TRUCK], rng.integers(0, 2, 24))
    assert 20.0 < 4.0 * fleet.circumradius < 40.0
    poses = np.column_stack([rng.uniform(0.0, width, 24), rng.uniform(0.0, 7.4, 24), rng.uniform(-0.3, 0.3, 24)])
    expected = ring_pairs_by_shapely(fleet, poses, width)
    grid = SpatialGrid.for_fleet(fleet, None)
    for planar, subset in (
        (lambda p: grid.collisions(fleet, p), grid.collisions),
        (lambda p: all_pairs_collisions(fleet, p), all_pairs_collisions),
        (lambda p: fcl_manager_collisions(fleet, p), fcl_manager_collisions),
    ):
        pairs = ring_collisions(planar, subset, fleet, poses, width)
        assert {tuple(pair) for pair in pairs.tolist()} == expected
        assert pairs.tolist() == sorted(pairs.tolist())


def test_a_simulated_run_counts_the_collisions_across_the_seam() -> None:
    options = HighwayOptions(careless_share=1.0, lane_change_rate=0.5, density=60.0)
    run = simulate_traffic(12, 200, seed=1, options=options, methods=("grid", "fcl", "all_pairs"))
    expected = [ring_pairs_by_shapely(run.fleet, step, run.width) for step in run.poses]
    across = [(i, j) for step, pairs in zip(run.poses, expected) for i, j in pairs if abs(step[i, 0] - step[j, 0]) > run.width / 2]
    assert across  # the run does have vehicles touching across the seam
    assert run.agree
    assert [{tuple(pair) for pair in pairs.tolist()} for pairs in run.pairs] == expected
