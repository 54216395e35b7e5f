"""Course-style families: reproducible, valid, with the promised gaps; infeasible twins are infeasible.

Independent oracle for connectivity: shapely. For one disk of radius r alone,
the free region of its centre is the unit square shrunk by r minus every
obstacle grown by r. A feasible crossing needs each disk's start and goal in
one connected piece of its free region; an infeasible twin has them in
different pieces for every disk, so not even one disk can cross.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import shapely
from shapely.geometry import Point, box

from motionlab.geometry.errors import InputError
from motionlab.geometry.shapes import Disk, Pose2, Rectangle
from motionlab.planning.problem import Scenario
from motionlab.scenarios.disks.families import (
    EVALUATION_SEEDS,
    FAMILIES,
    FOREST_BAND,
    FOREST_SLACK,
    FOREST_SPACING,
    FOREST_TREES,
    FOREST_TWIN_GAP,
    MAX_DISKS,
    PARKED_GAP,
    PARKED_MOVERS,
    PLACEMENT_MARGIN,
    RADIUS_RANGE,
    TUNING_SEEDS,
    family_name,
    family_scenario,
    parse_family_name,
)
from motionlab.scenarios.problems.catalog import resolve_scenario
from motionlab.scenarios.problems.robot_kinds import cspace_for
from motionlab.scenarios.problems.toml_format import load_scenario, scenario_to_toml

SEEDS = range(0, 12)
FEASIBLE = ["crossing-corridor", "crossing-circle", "crossing-doors", "crossing-zigzag", "crossing-forest", "crossing-open"]
TWINS = {
    "crossing-corridor-infeasible": "crossing-corridor",
    "crossing-circle-infeasible": "crossing-circle",
    "crossing-doors-infeasible": "crossing-doors",
    "crossing-zigzag-infeasible": "crossing-zigzag",
    "crossing-forest-infeasible": "crossing-forest",
}


def _free_region(scenario: Scenario, radius: float) -> shapely.Geometry:
    grown = []
    for shape in scenario.obstacles:
        if isinstance(shape, Disk):
            grown.append(Point(*shape.center).buffer(shape.radius + radius, quad_segs=256))
        else:
            assert isinstance(shape, Rectangle)
            grown.append(box(shape.xmin, shape.ymin, shape.xmax, shape.ymax).buffer(radius, quad_segs=64))
    region = box(radius, radius, 1.0 - radius, 1.0 - radius)
    return region.difference(shapely.union_all(grown)) if grown else region


def _same_piece(region: shapely.Geometry, a: np.ndarray, b: np.ndarray) -> bool:
    pieces = list(getattr(region, "geoms", [region]))
    holding = [i for i, piece in enumerate(pieces) if piece.covers(Point(*a))]
    return bool(holding) and any(pieces[i].covers(Point(*b)) for i in holding)


def _centres(scenario: Scenario, field: str) -> np.ndarray:
    return getattr(scenario, field).reshape(-1, 2)


@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_a_seed_always_gives_the_same_problem_and_seeds_differ(family: str) -> None:
    a, b, other = family_scenario(family, 7), family_scenario(family, 7), family_scenario(family, 8)
    assert a.name == family_name(family, 7) == f"{family}@7"
    np.testing.assert_array_equal(a.start, b.start)
    np.testing.assert_array_equal(a.goal, b.goal)
    np.testing.assert_array_equal(a.robot.radii, b.robot.radii)
    assert a.obstacles == b.obstacles
    assert not np.array_equal(a.start, other.start)


@pytest.mark.parametrize("family", FEASIBLE + sorted(TWINS))
@pytest.mark.parametrize("seed", SEEDS)
def test_problems_are_valid_and_every_disk_must_cross(family: str, seed: int) -> None:
    scenario = family_scenario(family, seed)
    cspace_for(scenario)  # raises if a start or goal collides
    radii = scenario.robot.radii
    assert np.all((radii >= RADIUS_RANGE[0]) & (radii <= RADIUS_RANGE[1]))
    starts, goals = _centres(scenario, "start"), _centres(scenario, "goal")
    crossing_axes = [axis for axis in (0, 1) if (np.all(starts[:, axis] < 0.5) and np.all(goals[:, axis] > 0.5))
                     or (np.all(starts[:, axis] > 0.5) and np.all(goals[:, axis] < 0.5))]
    assert crossing_axes, "starts must fill one half and goals the other"


def _gaps(scenario: Scenario, field: str) -> np.ndarray:
    """(N,) each disk's gap at ``field`` (start or goal) to the walls, the obstacles and the other disks there (shapely)."""
    centres, radii = _centres(scenario, field), scenario.robot.radii
    square = box(0.0, 0.0, 1.0, 1.0).exterior
    obstacles = [Point(*o.center).buffer(o.radius, quad_segs=256) if isinstance(o, Disk) else box(o.xmin, o.ymin, o.xmax, o.ymax)
                 for o in scenario.obstacles]
    gaps = []
    for k, (c, r) in enumerate(zip(centres, radii)):
        disk = Point(*c)
        others = [np.linalg.norm(c - centres[j]) - radii[j] for j in range(len(radii)) if j != k]
        gaps.append(min([square.distance(disk), *(o.distance(disk) for o in obstacles), *others]) - r)
    return np.array(gaps)


@pytest.mark.parametrize(("family", "seed", "disks"), [
    *((family, seed, 4) for family in FEASIBLE + sorted(TWINS) for seed in SEEDS),
    *((family, seed, MAX_DISKS) for family in ("crossing-zigzag", "crossing-zigzag-infeasible") for seed in (59, 1016, 1040)),
])
def test_starts_and_goals_keep_the_placement_margin(family: str, seed: int, disks: int) -> None:
    """Regression: the S-route's goals were drawn against the walls unreflected, 7-9 mm from the wall at 12 disks."""
    scenario = family_scenario(family, seed, disks)
    assert _gaps(scenario, "start").min() >= PLACEMENT_MARGIN - 1e-9
    assert _gaps(scenario, "goal").min() >= PLACEMENT_MARGIN - 1e-9


def _corridor(scenario: Scenario) -> tuple[float, float]:
    """(width, length) of the gap the two blocks leave, whatever the quarter turn."""
    a, b = scenario.obstacles
    assert isinstance(a, Rectangle) and isinstance(b, Rectangle)
    if np.isclose(a.ymin, b.ymin) and np.isclose(a.ymax, b.ymax):
        return abs(max(a.xmin, b.xmin) - min(a.xmax, b.xmax)), a.ymax - a.ymin
    return abs(max(a.ymin, b.ymin) - min(a.ymax, b.ymax)), a.xmax - a.xmin


@pytest.mark.parametrize("seed", SEEDS)
def test_corridor_width_and_length_are_in_the_promised_ranges(seed: int) -> None:
    scenario = family_scenario("crossing-corridor", seed)
    width, length = _corridor(scenario)
    d = np.sort(2.0 * scenario.robot.radii)[::-1]
    assert 1.1 * d[0] - 1e-12 <= width < d[0] + d[1]
    assert 0.15 <= length <= 0.5


@pytest.mark.parametrize("seed", SEEDS)
def test_circle_gaps_along_the_walls_are_in_the_promised_range(seed: int) -> None:
    scenario = family_scenario("crossing-circle", seed)
    (circle,) = scenario.obstacles
    assert isinstance(circle, Disk)
    gap = 0.5 - circle.radius
    d_max = 2.0 * scenario.robot.radii.max()
    assert 1.05 * d_max - 1e-12 <= gap <= 1.5 * d_max + 1e-12


def _doors(scenario: Scenario) -> tuple[list[tuple[float, float]], float]:
    """((start, end) of each door along the wall, wall thickness) of the three wall pieces, whatever the quarter turn."""
    pieces = scenario.obstacles
    assert len(pieces) == 3 and all(isinstance(p, Rectangle) for p in pieces)
    along_x = all(np.isclose(p.ymin, pieces[0].ymin) and np.isclose(p.ymax, pieces[0].ymax) for p in pieces)
    spans = sorted((p.xmin, p.xmax) if along_x else (p.ymin, p.ymax) for p in pieces)
    thickness = pieces[0].ymax - pieces[0].ymin if along_x else pieces[0].xmax - pieces[0].xmin
    assert spans[0][0] == 0.0 and spans[-1][1] == 1.0, "the wall runs from side to side"
    return [(spans[i][1], spans[i + 1][0]) for i in (0, 1)], thickness


@pytest.mark.parametrize("disks", [1, 4, MAX_DISKS])
@pytest.mark.parametrize("seed", SEEDS)
def test_doors_widths_places_and_wall_thickness_are_in_the_promised_ranges(seed: int, disks: int) -> None:
    scenario = family_scenario("crossing-doors", seed, disks)
    doors, thickness = _doors(scenario)
    d_max = 2.0 * scenario.robot.radii.max()
    assert all(1.05 * d_max - 1e-12 <= end - start <= 1.25 * d_max + 1e-12 for start, end in doors)
    assert 0.05 <= thickness <= 0.15
    first, second = sorted((start + end) / 2 for start, end in doors)  # a quarter turn may mirror them: same ranges
    assert 0.15 - 1e-12 <= first <= 0.35 + 1e-12 and 0.65 - 1e-12 <= second <= 0.85 + 1e-12
    twin = family_scenario("crossing-doors-infeasible", seed, disks)
    twin_doors, _ = _doors(twin)
    assert all(0.0 < end - start < 2.0 * twin.robot.radii.min() for start, end in twin_doors)
    np.testing.assert_array_equal(twin.start, scenario.start)


def _zigzag(scenario: Scenario) -> tuple[list[tuple[float, float, float]], float, float]:
    """((wall position, door start, door end) of each wall, thickness, channel height) of the S-route, whatever the quarter turn."""
    pieces = scenario.obstacles
    assert len(pieces) == 4 and all(isinstance(p, Rectangle) for p in pieces)
    along_x = np.isclose(pieces[0].xmin, 0.0) or np.isclose(pieces[0].xmax, 1.0)  # a wall piece touching a side wall
    across = [(p.ymin, p.ymax) if along_x else (p.xmin, p.xmax) for p in pieces]
    spans = [(p.xmin, p.xmax) if along_x else (p.ymin, p.ymax) for p in pieces]
    walls = []
    for band in sorted(set(across)):
        (a, b), (c, d) = sorted(span for span, other in zip(spans, across) if other == band)
        assert a == 0.0 and d == 1.0, "each wall runs from side to side"
        walls.append((band[0], b, c))
    (low0, high0), (low1, _) = sorted(set(across))
    return walls, high0 - low0, low1 - high0


@pytest.mark.parametrize("disks", [1, 4, MAX_DISKS])
@pytest.mark.parametrize("seed", SEEDS)
def test_zigzag_doors_are_at_opposite_ends_in_the_promised_ranges(seed: int, disks: int) -> None:
    scenario = family_scenario("crossing-zigzag", seed, disks)
    walls, thickness, channel = _zigzag(scenario)
    d_max = 2.0 * scenario.robot.radii.max()
    assert 0.03 <= thickness <= 0.06 and 1.3 * d_max - 1e-12 <= channel <= 2.2 * d_max + 1e-12
    assert all(1.1 * d_max - 1e-12 <= end - start <= 1.4 * d_max + 1e-12 for _, start, end in walls)
    (_, s0, e0), (_, s1, e1) = walls
    near_low = [start for start in (s0, s1) if start <= 0.2 + 1e-12]
    near_high = [end for end in (e0, e1) if end >= 0.8 - 1e-12]
    assert len(near_low) == 1 and len(near_high) == 1, "one door at each end: an S-route"
    assert all(0.05 - 1e-12 <= x <= 0.2 + 1e-12 for x in near_low) and all(0.8 - 1e-12 <= x <= 0.95 + 1e-12 for x in near_high)
    twin = family_scenario("crossing-zigzag-infeasible", seed, disks)
    twin_walls, _, _ = _zigzag(twin)
    assert all(0.0 < end - start < 2.0 * twin.robot.radii.min() for _, start, end in twin_walls)
    np.testing.assert_array_equal(twin.goal, scenario.goal)


def _band_axis(trees: list[Disk]) -> int:
    """The axis along which all ``trees`` lie whole inside ``FOREST_BAND`` (the forest may be turned by 90 degrees)."""
    axes = [axis for axis in (0, 1) if all(FOREST_BAND[0] - 1e-12 <= t.center[axis] - t.radius and t.center[axis] + t.radius <= FOREST_BAND[1] + 1e-12 for t in trees)]
    assert len(axes) == 1
    return axes[0]


def _across(scenario: Scenario, trees: list[Disk], radius: float, axis: int) -> bool:
    """Whether a disk of ``radius`` alone can get past ``trees`` from one side of the band across ``axis`` to the other (shapely).

    shapely's circles are polygons about 3e-6 inside the true circles here, which makes crossing that much
    easier: the callers leave 1e-5 of margin the other way.
    """
    a, b = np.full(2, 0.5), np.full(2, 0.5)
    a[axis], b[axis] = FOREST_BAND[0] / 2, (1.0 + FOREST_BAND[1]) / 2
    region = _free_region(replace(scenario, obstacles=tuple(trees), obstacle_names=tuple(f"t{k}" for k in range(len(trees)))), radius)
    assert region.covers(Point(*a)) and region.covers(Point(*b))  # the question is the band's, not a tree over a probe point
    return _same_piece(region, a, b)


def _forest_pair(seed: int, disks: int) -> tuple[Scenario, Scenario, list[Disk], list[Disk], float]:
    """A forest, its twin, its kept trees, every tree drawn (the twin's, shrunk back by its growth), and that growth."""
    twin, feasible = family_scenario("crossing-forest-infeasible", seed, disks), family_scenario("crossing-forest", seed, disks)
    np.testing.assert_array_equal(twin.robot.radii, feasible.robot.radii)
    kept = dict(zip(feasible.obstacle_names, feasible.obstacles))
    growths = [tree.radius - kept[name].radius for name, tree in zip(twin.obstacle_names, twin.obstacles) if name in kept]
    assert len(growths) == len(kept) and np.ptp(growths) < 1e-12, "the twin grows every kept tree alike"
    growth = float(np.mean(growths))
    drawn = {name: Disk(tree.radius - growth, tree.pose) for name, tree in zip(twin.obstacle_names, twin.obstacles)}
    assert all(np.array_equal(drawn[name].center, tree.center) and abs(drawn[name].radius - tree.radius) < 1e-12 for name, tree in kept.items())
    return feasible, twin, list(kept.values()), list(drawn.values()), growth


@pytest.mark.parametrize("disks", [1, 4, MAX_DISKS])
@pytest.mark.parametrize("seed", SEEDS)
def test_forest_trees_are_spaced_in_the_band_and_thinned_just_enough_for_the_largest_disk(seed: int, disks: int) -> None:
    scenario, _, kept, drawn, _ = _forest_pair(seed, disks)
    assert len(drawn) == FOREST_TREES and 1 <= len(kept) <= FOREST_TREES
    assert all(RADIUS_RANGE[0] - 1e-12 <= t.radius <= RADIUS_RANGE[1] + 1e-12 for t in drawn)
    axis = _band_axis(drawn)
    for i, a in enumerate(drawn):
        for b in drawn[:i]:
            assert np.linalg.norm(np.subtract(a.center, b.center)) - a.radius - b.radius >= FOREST_SPACING - 1e-12
    slack = FOREST_SLACK * float(scenario.robot.radii.max())
    assert _across(scenario, kept, slack - 1e-5, axis)
    left_out = [t for t in drawn if not any(np.array_equal(t.center, k.center) for k in kept)]
    assert all(not _across(scenario, [*kept, tree], slack + 1e-5, axis) for tree in left_out)  # each tree left out would block it


@pytest.mark.parametrize("disks", [1, 4, MAX_DISKS])
@pytest.mark.parametrize("seed", SEEDS)
def test_the_infeasible_forest_grows_every_tree_drawn_by_the_least_that_shuts_out_the_promised_disk(seed: int, disks: int) -> None:
    scenario, twin, _, drawn, growth = _forest_pair(seed, disks)
    axis, shut_out = _band_axis(drawn), FOREST_TWIN_GAP * float(scenario.robot.radii.min())
    assert growth >= 0.0
    assert not _across(scenario, list(twin.obstacles), shut_out + 1e-5, axis)
    if growth > 1e-4:  # any less growth lets that disk through
        assert _across(scenario, [Disk(t.radius - 1e-4, t.pose) for t in twin.obstacles], shut_out, axis)


@pytest.mark.parametrize("family", FEASIBLE)
@pytest.mark.parametrize("seed", SEEDS)
def test_each_disk_alone_can_reach_its_goal_in_a_feasible_family(family: str, seed: int) -> None:
    scenario = family_scenario(family, seed)
    for r, a, b in zip(scenario.robot.radii, _centres(scenario, "start"), _centres(scenario, "goal")):
        assert _same_piece(_free_region(scenario, float(r)), a, b)


def _parked_as_obstacles(scenario: Scenario, first: int = PARKED_MOVERS) -> Scenario:
    """The movers alone, with parked disks ``first`` onwards turned into obstacles where they stand."""
    parked = [Disk(float(r), Pose2(*c)) for r, c in zip(scenario.robot.radii[first:], _centres(scenario, "start")[first:])]
    names = scenario.obstacle_names + tuple(f"parked{k}" for k in range(len(parked)))
    return replace(scenario, obstacles=scenario.obstacles + tuple(parked), obstacle_names=names)


@pytest.mark.parametrize("family", ["crossing-corridor-parked", "crossing-corridor-blocked"])
@pytest.mark.parametrize("disks", [3, 4, 7])
@pytest.mark.parametrize("seed", SEEDS)
def test_parked_disks_stay_put_with_wide_gaps_and_each_mover_can_pass_them(family: str, seed: int, disks: int) -> None:
    scenario = family_scenario(family, seed, disks)
    cspace_for(scenario)  # raises if a start or goal collides
    starts, goals, radii = _centres(scenario, "start"), _centres(scenario, "goal"), scenario.robot.radii
    np.testing.assert_array_equal(starts[PARKED_MOVERS:], goals[PARKED_MOVERS:])
    assert np.all(np.linalg.norm(starts[:PARKED_MOVERS] - goals[:PARKED_MOVERS], axis=1) > 0.2)  # the movers cross
    width, _ = _corridor(scenario)
    d = np.sort(2.0 * radii[:PARKED_MOVERS])[::-1]
    assert 1.1 * d[0] - 1e-12 <= width < d[0] + d[1]  # sized for the movers, whatever the parked disks' radii
    gap = PARKED_GAP * d[0]
    others = [Point(*c).buffer(float(r), quad_segs=64) for r, c in zip(radii, starts)]
    others += [Point(*c).buffer(float(r), quad_segs=64) for r, c in zip(radii[:PARKED_MOVERS], goals[:PARKED_MOVERS])]
    others += [box(o.xmin, o.ymin, o.xmax, o.ymax) for o in scenario.obstacles] + [box(-1, -1, 2, 2).difference(box(0, 0, 1, 1))]
    free_parked = PARKED_MOVERS + int(FAMILIES[family].blocked)  # the blocker keeps no gap: it fills the corridor
    for k in range(free_parked, disks):
        assert all(others[k].distance(other) >= gap - 1e-9 for j, other in enumerate(others) if j != k)
    past_the_others = _parked_as_obstacles(scenario, free_parked)
    for r, a, b in zip(radii[:PARKED_MOVERS], starts, goals):
        assert _same_piece(_free_region(past_the_others, float(r)), a, b)


@pytest.mark.parametrize("seed", SEEDS)
def test_the_blocker_sits_in_the_corridor_and_no_mover_can_pass_it(seed: int) -> None:
    scenario = family_scenario("crossing-corridor-blocked", seed, 5)
    blocked = _parked_as_obstacles(scenario)
    starts, goals, radii = _centres(scenario, "start"), _centres(scenario, "goal"), scenario.robot.radii
    blocks = shapely.union_all([box(o.xmin, o.ymin, o.xmax, o.ymax) for o in scenario.obstacles])
    corridor = blocks.envelope.difference(blocks)
    np.testing.assert_allclose(starts[PARKED_MOVERS], corridor.centroid.coords[0], atol=1e-12)  # it may stick out of a short one
    for r, a, b in zip(radii[:PARKED_MOVERS], starts, goals):
        assert not _same_piece(_free_region(blocked, float(r)), a, b)  # it has to get out of the way


@pytest.mark.parametrize(("twin", "family"), sorted(TWINS.items()))
@pytest.mark.parametrize("seed", SEEDS)
def test_infeasible_twins_share_the_crossing_and_no_disk_can_cross(twin: str, family: str, seed: int) -> None:
    infeasible, feasible = family_scenario(twin, seed), family_scenario(family, seed)
    np.testing.assert_array_equal(infeasible.start, feasible.start)
    np.testing.assert_array_equal(infeasible.goal, feasible.goal)
    np.testing.assert_array_equal(infeasible.robot.radii, feasible.robot.radii)
    for r, a, b in zip(infeasible.robot.radii, _centres(infeasible, "start"), _centres(infeasible, "goal")):
        region = _free_region(infeasible, float(r))
        assert region.covers(Point(*a)) and region.covers(Point(*b))
        assert not _same_piece(region, a, b), f"disk of radius {r:g} can cross"


def test_names_resolve_like_built_in_scenarios_and_round_trip_through_toml(tmp_path) -> None:
    assert parse_family_name("crossing-circle:6@3") == ("crossing-circle", 3, 6)
    assert parse_family_name("crossing-circle@x") is None and parse_family_name("nonsense@1") is None
    scenario = resolve_scenario("crossing-circle:6@3")
    assert scenario.name == "crossing-circle:6@3" and scenario.robot.count == 6
    path = tmp_path / "saved.toml"
    path.write_text(scenario_to_toml(scenario), encoding="utf-8")
    loaded = load_scenario(path)
    np.testing.assert_allclose(loaded.start, scenario.start, rtol=0.0, atol=1e-15)
    np.testing.assert_allclose(loaded.goal, scenario.goal, rtol=0.0, atol=1e-15)
    np.testing.assert_allclose(loaded.robot.radii, scenario.robot.radii, rtol=0.0, atol=1e-15)


def test_tuning_and_evaluation_seeds_are_disjoint() -> None:
    assert not set(TUNING_SEEDS) & set(EVALUATION_SEEDS)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: family_scenario("crossing-maze", 1), "family: unknown family 'crossing-maze'"),
        (lambda: family_scenario("crossing-open", -1), "seed: expected an integer >= 0"),
        (lambda: family_scenario("crossing-open", 1, 0), "disks: expected a positive integer"),
        (lambda: family_scenario("crossing-open", 1, 13), "disks: expected at most 12"),
        (lambda: family_scenario("crossing-open", True), "seed: expected an integer >= 0"),
        (lambda: family_scenario("crossing-corridor-parked", 1, 2), "disks: expected more than 2 disks for crossing-corridor-parked"),
        (lambda: family_scenario("crossing-corridor-blocked", 1, 1), "disks: expected more than 2 disks for crossing-corridor-blocked"),
    ],
)
def test_bad_family_arguments_are_refused_by_name(call, message: str) -> None:
    with pytest.raises(InputError, match=message):
        call()


def test_a_seed_whose_disks_do_not_fit_is_refused_naming_the_scenario() -> None:
    # ten disks never fit the short wall bands beside the circle (module notes); they fit without it
    with pytest.raises(InputError, match=r"scenario: could not place 10 disks for crossing-circle:10@0 .*fewer disks"):
        family_scenario("crossing-circle", 0, 10)
    assert len(family_scenario("crossing-corridor", 0, 10).start) == 20


def test_a_problem_that_cannot_be_placed_is_named_once_when_resolved_by_name() -> None:
    with pytest.raises(InputError) as refused:
        resolve_scenario("crossing-circle:10@0")
    assert str(refused.value).startswith("scenario: could not place 10 disks for crossing-circle:10@0 in ")
    assert str(refused.value).count("crossing-circle:10@0") == 1
    with pytest.raises(InputError, match=r"^scenario: crossing-circle:0@0: disks: expected a positive integer, got 0$"):
        resolve_scenario("crossing-circle:0@0")  # a bad part of the name is still named with the whole name
