"""Bug runs on many obstacles: exact box-prefiltered move tests, world-sized encounter bounds, the work estimate.

Oracles: shapely (interior membership, where a move first enters an obstacle, the
m-line's boundary points, connectivity) and hand counts on comb worlds.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from motionlab.geometry.errors import PlanningError
from motionlab.geometry.shapes import Rectangle
from motionlab.planning.bug import ALGORITHMS, BugObstacle, BugOptions, BugWorld, run_bug
from motionlab.planning.bug.boundary import BoundaryGeometry
from motionlab.planning.bug.cost import HIT_BOUNDS, bug_cost
from motionlab.scenarios.cli import main
from tests.planning.bug.test_bug import assert_valid_path, goal_connected, random_world, shapely_obstacles


def comb_world(teeth: int) -> BugWorld:
    """``teeth`` two-tooth combs in a row across the m-line y = 5, teeth pointing up.

    Bug2 and Bug A hit each tooth once (twice per comb): after the left tooth they
    leave from the gap between the teeth and hit the right one.
    """
    combs = []
    for i in range(teeth):
        x = 1.0 + 4.0 * i
        outer = [[x, 3], [x + 3, 3], [x + 3, 7], [x + 2, 7], [x + 2, 4], [x + 1, 4], [x + 1, 7], [x, 7]]
        combs.append(BugObstacle(f"c{i}", outer))
    return BugWorld(Rectangle(0, 0, 4.0 * teeth + 2, 10), [0.5, 5], [4.0 * teeth + 1.5, 5], tuple(combs))


def _interior_oracle(world: BugWorld, points: np.ndarray) -> np.ndarray:
    """Strictly inside an obstacle, farther than the tolerance from every boundary (shapely)."""
    union = shapely.union_all(shapely_obstacles(world))
    shapely_points = shapely.points(points)
    return shapely.covers(union, shapely_points) & (shapely.distance(union.boundary, shapely_points) > world.tolerance)


@pytest.mark.parametrize("seed", range(8))
def test_interior_tests_only_nearby_obstacles_and_matches_shapely(seed: int) -> None:
    world = random_world(seed, enclose_goal=seed % 2 == 1)
    geometry = BoundaryGeometry(world)
    rng = np.random.default_rng(seed)
    vertices = np.vstack([ring for o in world.obstacles for ring in o.rings()])
    near_boundary = vertices[rng.integers(0, len(vertices), 300)] + rng.normal(0.0, 1e-3, (300, 2))
    points = np.vstack([rng.uniform([0, 0], [20, 16], (700, 2)), near_boundary])
    expected = _interior_oracle(world, points)
    assert 0 < expected.sum() < len(points)
    np.testing.assert_array_equal(geometry.interior(points), expected)


def _first_entry_oracle(world: BugWorld, p: np.ndarray, q: np.ndarray) -> float | None:
    """Parameter where [p, q] first runs into an obstacle interior: shapely's pieces of the segment inside."""
    union = shapely.union_all(shapely_obstacles(world))
    pieces = shapely.get_parts(shapely.LineString([p, q]).intersection(union))
    starts = []
    for piece in pieces:
        coords = np.asarray(piece.coords) if piece.geom_type == "LineString" else np.zeros((1, 2))
        if len(coords) < 2 or piece.length <= 1e-9:
            continue  # a touch at a point
        middle = shapely.line_interpolate_point(piece, 0.5, normalized=True)
        if union.boundary.distance(middle) > world.tolerance:  # inside, not sliding along an edge
            starts.append(min(float(np.dot(c - p, q - p) / np.dot(q - p, q - p)) for c in coords))
    return min(starts) if starts else None


@pytest.mark.parametrize("seed", range(8))
def test_first_entry_matches_shapely_on_long_moves(seed: int) -> None:
    world = random_world(seed, enclose_goal=False)
    geometry = BoundaryGeometry(world)
    rng = np.random.default_rng(100 + seed)
    union = shapely.union_all(shapely_obstacles(world))
    free = [p for p in rng.uniform([0.1, 0.1], [19.9, 15.9], (400, 2)) if union.distance(shapely.Point(p)) > 1e-3]
    entered = 0
    for p, q in zip(free[0::2], free[1::2]):
        expected, got = _first_entry_oracle(world, p, q), geometry.first_entry(p, q)
        assert (got is None) == (expected is None)
        if expected is not None:
            entered += 1
            assert got == pytest.approx(expected, abs=1e-9)
    assert entered > 10


@pytest.mark.parametrize("seed", range(10))
@pytest.mark.parametrize("algorithm", sorted(ALGORITHMS))
def test_runs_stay_within_their_hit_bound(seed: int, algorithm: str) -> None:
    world = random_world(seed, enclose_goal=seed % 3 == 0)
    result = run_bug(world, algorithm)
    assert result.hits <= HIT_BOUNDS[algorithm](BoundaryGeometry(world))
    assert_valid_path(world, result)


@pytest.mark.parametrize("seed", range(10))
def test_bug2_hit_bound_counts_the_m_line_points_shapely_finds(seed: int) -> None:
    world = random_world(seed, enclose_goal=False)  # general position: the m-line crosses edges at points
    m_line = shapely.LineString([world.start, world.goal])
    crossings = [part for part in shapely.get_parts(m_line.intersection(shapely.union_all(shapely_obstacles(world)).boundary))
                 if not part.is_empty]
    assert all(part.geom_type == "Point" for part in crossings)
    assert HIT_BOUNDS["bug2"](BoundaryGeometry(world)) == len(crossings) + 1


def test_bug1_hit_bound_counts_the_loops() -> None:
    world = random_world(3, enclose_goal=True)  # no obstacle touches the border: one loop per ring
    assert HIT_BOUNDS["bug1"](BoundaryGeometry(world)) == sum(len(o.rings()) for o in world.obstacles) + 1


@pytest.mark.parametrize("algorithm", ["bug_a", "bug2"])
def test_combs_take_two_hits_each_and_the_default_bound_follows_the_world(algorithm: str) -> None:
    world = comb_world(40)
    assert goal_connected(world)
    result = run_bug(world, algorithm)
    assert result.status == "reached" and result.hits == 80  # hand count: one per tooth
    assert_valid_path(world, result)
    with pytest.raises(PlanningError, match="max_hits = 40"):
        run_bug(world, algorithm, BugOptions(max_hits=40))


def test_the_estimate_names_the_encounter_bound() -> None:
    world = comb_world(40)
    cost = bug_cost(world, "bug2", "--world")
    bound = HIT_BOUNDS["bug2"](BoundaryGeometry(world))
    assert bound == 161  # hand count: 4 tooth edges of each comb cross y = 5, plus one
    assert cost.field == "--world" and cost.work_s > 0.0
    assert cost.what == f"bug2 on 40 polygons (320 edges, up to {bound} obstacle encounters)"


def test_a_run_over_the_work_limit_is_refused_up_front_unless_forced(capsys, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("motionlab.planning.bug.cost.MOVE_TEST_S", 3600.0)  # every move test an hour
    assert main(["bug", "--world", "maze", "--algorithm", "bug2", "--json"]) == 2
    [line] = capsys.readouterr().err.strip().splitlines()
    assert line.startswith("motionlab bug: error: --world: bug2 on ")
    assert "over the limit of 1.0 h of one core; pass --force to run it anyway" in line
    assert main(["bug", "--world", "maze", "--algorithm", "bug2", "--json", "--force"]) == 0


@pytest.mark.parametrize("algorithm", sorted(ALGORITHMS))
@pytest.mark.parametrize(("start", "goal"), [([12, 12], [18, 18]), ([1, 1], [12, 12]), ([15, 15], [1, 1])])
def test_islands_in_a_hole_run_as_shapely_connects_them(algorithm: str, start: list[float], goal: list[float]) -> None:
    ring = BugObstacle("ring", [[10, 10], [20, 10], [20, 20], [10, 20]], ([[11, 11], [19, 11], [19, 19], [11, 19]],))
    island = BugObstacle("island", [[14, 14], [16, 14], [16, 16], [14, 16]], ([[14.5, 14.5], [15.5, 14.5], [15.5, 15.5], [14.5, 15.5]],))
    world = BugWorld(Rectangle(0, 0, 30, 30), start, goal, (ring, island))
    result = run_bug(world, algorithm)
    assert_valid_path(world, result)
    if algorithm != "bug_a":
        assert (result.status == "reached") == goal_connected(world)


def test_the_estimate_and_the_run_build_the_boundary_geometry_once(monkeypatch: pytest.MonkeyPatch) -> None:
    """``motionlab bug`` estimates, then runs: the geometry (seconds at 10,000 polygons) was built for each."""
    from motionlab.planning.bug import boundary, run_bug
    from motionlab.planning.bug.cost import bug_cost
    from motionlab.scenarios.bug.worlds import builtin_world

    built = []
    original = boundary.BoundaryGeometry.__init__

    def counted(self: boundary.BoundaryGeometry, world: object) -> None:
        built.append(world)
        original(self, world)

    monkeypatch.setattr(boundary.BoundaryGeometry, "__init__", counted)
    world = builtin_world("maze")
    bug_cost(world, "bug2")
    assert run_bug(world, "bug2").status == "reached"
    assert built == [world]
