"""docs/answers.md: every number it states is recomputed here with the project's code, and every picture exists."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from motionlab.geometry.broadphase import SpatialGrid, naive_segment_tests
from motionlab.geometry.minkowski import DiskMinkowskiSum
from motionlab.geometry.polygons import polygons_collide
from motionlab.geometry.vehicles import Fleet
from motionlab.planning.bug import run_bug
from motionlab.planning.cobstacles.grid import validated_obstacles
from motionlab.planning.cobstacles.pr_arm import pr_cobstacle
from motionlab.planning.cobstacles.rotating_disk import extrusion_mismatch
from motionlab.robots.pr_arm import PRArm
from motionlab.scenarios.bug.worlds import builtin_world
from motionlab.scenarios.cobstacle import examples
from motionlab.scenarios.traffic.simulation import CAR, TRUCK

DOCS = Path(__file__).resolve().parents[1] / "docs"
ANSWERS = (DOCS / "answers.md").read_text(encoding="utf-8")
FLEET = Fleet.of([CAR, TRUCK], np.array([0, 1]))
GRID = SpatialGrid.for_fleet(FLEET)


def _states(text: str) -> None:
    assert text in " ".join(ANSWERS.split()), f"docs/answers.md no longer says {text!r}"


def test_segment_test_count_of_a_car_and_a_truck():
    result = polygons_collide(CAR.local_vertices, TRUCK.local_vertices + [20.0, 0.0])
    assert (len(CAR.local_vertices), len(TRUCK.local_vertices)) == (6, 4)
    _states(f"makes **{result.segment_tests} segment tests** and {result.containment_tests} containment tests")


def test_traffic_numbers():
    _states(f"**R = {GRID.circumradius:.3f} m** (the truck) and **r = {GRID.inradius:g} m** (the car)")
    _states(f"For 300 cars (m = 6) that is **{naive_segment_tests([6] * 300):,} segment tests**")
    _states(f"for 255 cars and 45 trucks (15 % trucks, as simulated) **{naive_segment_tests([6] * 255 + [4] * 45):,}**")
    _states(f"at most **{GRID.max_vehicles(100.0, 14.0)} vehicles**")
    bound = GRID.inradius * math.sqrt(2.0)
    assert SpatialGrid(GRID.circumradius, GRID.inradius, 0.999 * bound).single_occupancy
    assert not SpatialGrid(GRID.circumradius, GRID.inradius, bound).single_occupancy
    _states(f"**d < r√2 = {bound:.3f} m**")
    _states(f"**d ≥ 2R = {2 * GRID.circumradius:.3f} m**")
    assert GRID.spacing == 2 * GRID.circumradius and GRID.cells_checked == 9
    counts = {d: SpatialGrid(GRID.circumradius, GRID.inradius, d).cells_checked for d in (4.0, 1.26, 1.0)}
    _states(f"d = 2R gives **9** cells, d = 4 m gives **{counts[4.0]}**, d = 1.26 m (just below r√2) gives "
            f"**{counts[1.26]}**, and d = 1 m gives **{counts[1.0]}**")


def test_bug_numbers():
    trap = builtin_world("trap")
    bug_a, bug1, bug2 = (run_bug(trap, a) for a in ("bug_a", "bug1", "bug2"))
    assert bug_a.status == "cycles" and bug1.status == bug2.status == "reached"
    _states(f"after {bug_a.hits} hits and {bug_a.length:.2f} units")
    _states(f"**reaches** the goal ({bug1.length:.1f} units;")
    distance = float(np.hypot(*(trap.goal - trap.start)))
    perimeter = sum(float(np.sum(np.linalg.norm(np.diff(np.vstack([o.outer, o.outer[:1]]), axis=0), axis=1))) for o in trap.obstacles)
    _states(f"|SG| + 1.5·Σ perimeters is {distance:g} + 1.5·{perimeter:g} = {distance + 1.5 * perimeter:g})")
    assert bug1.length <= distance + 1.5 * perimeter
    enclosed = run_bug(builtin_world("enclosed"), "bug1")
    assert enclosed.status == "unreachable"
    _states(f"where it walks {enclosed.length:.1f} units and stops")


def test_cobstacle_numbers():
    grown = DiskMinkowskiSum(examples.parse_polygon(examples.DISK_OBSTACLE, "o"), examples.DISK_RADIUS)
    grid = examples.rotating_disk_grid(grown, examples.ROTATING_DISK_COUNTS)
    nx, ny, nt = examples.ROTATING_DISK_COUNTS
    _states(f"**extrusion mismatch of {extrusion_mismatch(grid)}** cells")
    _states(f"{nx} x {ny} x {nt} grid")
    arm = PRArm()
    obstacles = list(validated_obstacles([examples.parse_polygon(o, "o") for o in examples.PR_OBSTACLES]))
    pr = pr_cobstacle(arm, obstacles, *examples.PR_COUNTS)
    assert (arm.x_min, arm.x_max, arm.bar_length) == (0.0, 25.0, 10.0)
    _states(f"cover **{100 * pr.fraction:.1f} %** of the {examples.PR_COUNTS[0]} x {examples.PR_COUNTS[1]} grid")


@pytest.mark.parametrize("picture", sorted(set(re.findall(r"\]\(([\w.]+\.png)\)", ANSWERS))))
def test_every_picture_exists(picture):
    assert (DOCS / picture).stat().st_size > 10_000
