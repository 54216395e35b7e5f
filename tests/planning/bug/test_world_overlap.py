"""The bug world's pairwise obstacle check: a bounding-box sweep, then the exact test, against all pairs."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from motionlab.geometry.errors import InputError
from motionlab.geometry.polygons import polygons_collide
from motionlab.geometry.shapes import Rectangle
from motionlab.planning.bug import BugObstacle, BugWorld
from motionlab.planning.bug import world as world_module
from motionlab.planning.bug.world import box_overlap_pairs, box_sweep_pairs


def random_quads(rng: np.random.Generator, count: int, extent: float) -> list[np.ndarray]:
    """Random convex quadrilaterals (jittered, rotated squares) in [0, extent]^2, many of them overlapping."""
    quads = []
    for _ in range(count):
        center = rng.uniform(1.0, extent - 1.0, 2)
        angle = rng.uniform(0.0, np.pi / 2)
        size = rng.uniform(0.05, 0.8)
        corners = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float) * size
        rotation = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
        quads.append(center + corners @ rotation.T)
    return quads


@pytest.mark.parametrize("seed", range(6))
def test_box_sweep_keeps_every_colliding_pair_of_the_all_pairs_check(seed: int) -> None:
    rng = np.random.default_rng(seed)
    polygons = random_quads(rng, 60, 10.0)
    lo = np.array([p.min(axis=0) for p in polygons])
    hi = np.array([p.max(axis=0) for p in polygons])
    swept = {tuple(sorted(pair)) for i, j in box_overlap_pairs(lo, hi) for pair in zip(i.tolist(), j.tolist())}
    all_pairs = {(j, i) for i in range(len(polygons)) for j in range(i)}
    colliding = {(j, i) for j, i in all_pairs if polygons_collide(polygons[i], polygons[j]).collides}
    boxes_meet = {
        (j, i) for j, i in all_pairs if np.all(lo[i] <= hi[j]) and np.all(lo[j] <= hi[i])
    }
    assert colliding <= swept  # nothing that collides is skipped
    assert swept == boxes_meet  # and exactly the pairs whose closed boxes meet are tested
    assert len(swept) <= box_sweep_pairs(lo, hi)  # the count the estimate uses bounds them
    assert colliding == {(j, i) for j, i in all_pairs if shapely.Polygon(polygons[i]).intersects(shapely.Polygon(polygons[j]))}


def test_box_sweep_counts_touching_boxes_and_works_in_small_blocks(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(world_module, "BOX_PAIR_BLOCK", 3)
    lo = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 2.0], [0.5, 0.5], [5.0, 5.0]])
    hi = lo + 1.0
    pairs = {tuple(sorted(p)) for i, j in box_overlap_pairs(lo, hi) for p in zip(i.tolist(), j.tolist())}
    assert pairs == {(0, 1), (0, 3), (1, 3)}  # 0 and 1 touch along x = 1; 2 touches none; 4 is far


@pytest.mark.parametrize("seed", range(6))
def test_world_refuses_exactly_when_the_all_pairs_check_finds_an_overlap(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    polygons = random_quads(rng, 25, 12.0)
    expected = None
    for i in range(len(polygons)):  # the old all-pairs order: first obstacle that meets an earlier one
        hits = [j for j in range(i) if polygons_collide(polygons[i], polygons[j]).collides]
        if hits:
            expected = f"polygon {i}: overlaps or touches polygon {hits[0]}"
            break
    obstacles = tuple(BugObstacle(str(i), p, label=f"polygon {i}") for i, p in enumerate(polygons))
    start, goal = np.array([0.2, 0.2]), np.array([11.8, 11.8])
    if expected is None:
        BugWorld(Rectangle(0.0, 0.0, 12.0, 12.0), start, goal, obstacles)
    else:
        with pytest.raises(InputError, match=expected):
            BugWorld(Rectangle(0.0, 0.0, 12.0, 12.0), start, goal, obstacles)


def test_a_grid_of_disjoint_obstacles_tests_only_neighbours(monkeypatch: pytest.MonkeyPatch) -> None:
    calls = []
    original = world_module.polygons_collide
    monkeypatch.setattr(world_module, "polygons_collide", lambda p, q, **kw: calls.append(1) or original(p, q, **kw))
    square = np.array([[0.0, 0.0], [0.5, 0.0], [0.5, 0.5], [0.0, 0.5]])
    obstacles = tuple(BugObstacle(f"b{i}_{j}", square + [1.0 + i, 1.0 + j]) for i in range(20) for j in range(20))
    BugWorld(Rectangle(0.0, 0.0, 22.0, 22.0), np.array([0.2, 0.2]), np.array([21.8, 21.8]), obstacles)
    assert len(calls) == 0  # 400 obstacles, 79,800 pairs, no two boxes meet


def test_holes_of_one_obstacle_are_checked_pairwise() -> None:
    outer = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    hole = np.array([[1.0, 1.0], [3.0, 1.0], [3.0, 3.0], [1.0, 3.0]])
    BugObstacle("ring", outer, (hole, hole + 4.0))
    with pytest.raises(InputError, match="hole 1: overlaps or touches hole 0"):
        BugObstacle("ring", outer, (hole, hole + 1.0))


RING = BugObstacle("ring", [[10, 10], [20, 10], [20, 20], [10, 20]], ([[11, 11], [19, 11], [19, 19], [11, 19]],))


@pytest.mark.parametrize("seed", range(4))
def test_an_island_in_a_hole_is_apart_from_the_ring_as_shapely_says(seed: int) -> None:
    """Islands strictly inside a ring's hole are accepted (they used to be refused as overlapping the ring,
    whose outer boundary contains them); islands touching or crossing the ring are refused."""
    rng = np.random.default_rng(seed)
    ring = shapely.Polygon(RING.outer, holes=list(RING.holes))
    outcomes = set()
    for n in range(40):
        x, y = rng.uniform(9.0, 19.5, 2)
        side = rng.choice([0.5, 1.0, 2.0])
        square = [[x, y], [x + side, y], [x + side, y + side], [x, y + side]]
        if n % 4 == 0:  # exactly on the hole's boundary: touching
            square = [[11.0, y], [11.0 + side, y], [11.0 + side, y + side], [11.0, y + side]]
        apart = not ring.intersects(shapely.Polygon(square))
        outcomes.add(apart)
        for obstacles in ((RING, BugObstacle("island", square)), (BugObstacle("island", square), RING)):
            if apart:
                BugWorld(Rectangle(0, 0, 30, 30), [1, 1], [29, 29], obstacles)
            else:
                with pytest.raises(InputError, match="overlaps or touches"):
                    BugWorld(Rectangle(0, 0, 30, 30), [1, 1], [29, 29], obstacles)
    assert outcomes == {True, False}


def test_an_island_larger_than_the_hole_overlaps_the_ring() -> None:
    ring = BugObstacle("ring", [[10, 10], [20, 10], [20, 20], [10, 20]], ([[14, 14], [16, 14], [16, 16], [14, 16]],))
    with pytest.raises(InputError, match="overlaps or touches"):
        BugWorld(Rectangle(0, 0, 30, 30), [1, 1], [29, 29], (ring, BugObstacle("island", [[12, 12], [18, 12], [18, 18], [12, 18]])))
