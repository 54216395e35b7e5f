"""No colliding path is ever reported solved, on walls and gaps within ±1e-6 of what the disks need.

Hypothesis draws one or two disks that must cross a vertical wall, either
solid and as thin as 1e-6, or with one gap whose width is the largest
diameter plus δ, |δ| ≤ 1e-6. Each problem is planned through the library's
``plan`` and through ``motionlab plan --json`` on a TOML file, with exact
and with discrete edge checks. The oracle is independent of motionlab's
kernels: shapely's distance from each disk's swept segment to each
obstacle, and the closed-form closest approach of every pair of disks along
each straight edge.
"""

from __future__ import annotations

import contextlib
import io
import json
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Point, box

from motionlab import plan
from motionlab.geometry.shapes import Rectangle
from motionlab.planning.ompl.options import PlanOptions
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet
from motionlab.scenarios.cli import main as motionlab_main
from motionlab.scenarios.problems.toml_format import scenario_to_toml

PENETRATION = 1e-9
"""Overlap (workspace units) the oracle counts as a collision: far below every gap margin drawn here."""
WALL_X = 0.5


@st.composite
def thin_problems(draw: st.DrawFn) -> Scenario:
    """A wall at x = 0.5 that one or two disks must cross, solid or with one gap of the largest diameter ± 1e-6."""
    count = draw(st.integers(1, 2))
    radii = np.array(draw(st.lists(st.floats(0.002, 0.06), min_size=count, max_size=count)))
    thickness = draw(st.sampled_from([1e-6, 1e-4, 1e-3, 0.02]))
    low, high = WALL_X - thickness / 2, WALL_X + thickness / 2
    if draw(st.booleans()):
        obstacles: tuple[Rectangle, ...] = (Rectangle(low, 0.0, high, 1.0),)
    else:
        gap = 2 * radii.max() + draw(st.floats(-1e-6, 1e-6))
        centre = draw(st.floats(0.2, 0.8))
        obstacles = (Rectangle(low, 0.0, high, centre - gap / 2), Rectangle(low, centre + gap / 2, high, 1.0))
    rows = np.linspace(0.25, 0.75, count) if count > 1 else np.array([0.5])
    start = np.column_stack([np.full(count, 0.2), rows]).ravel()
    goal = np.column_stack([np.full(count, 0.8), rows[::-1]]).ravel()
    names = tuple(f"wall{k}" for k in range(len(obstacles)))
    return Scenario("thin", Rectangle(0.0, 0.0, 1.0, 1.0), DiskFleet(radii), obstacles, names, start, goal)


def _closest_approach(a0: np.ndarray, a1: np.ndarray, b0: np.ndarray, b1: np.ndarray) -> float:
    """Smallest distance between two points moving linearly from a0 to a1 and b0 to b1 over the same time."""
    d0, dd = a0 - b0, (a1 - b1) - (a0 - b0)
    t = 0.0 if dd @ dd == 0.0 else float(np.clip(-(d0 @ dd) / (dd @ dd), 0.0, 1.0))
    return float(np.linalg.norm(d0 + t * dd))


def collisions(scenario: Scenario, path: np.ndarray) -> list[str]:
    """Every collision the independent oracle finds along ``path`` ((k, 2N) waypoints, straight edges)."""
    radii = scenario.robot.radii
    walls = [box(o.xmin, o.ymin, o.xmax, o.ymax) for o in scenario.obstacles]
    found = []
    for k, (a, b) in enumerate(zip(path[:-1], path[1:])):
        ends = a.reshape(-1, 2), b.reshape(-1, 2)
        for i, r in enumerate(radii):
            moves = bool(np.any(ends[0][i] != ends[1][i]))
            swept = LineString([ends[0][i], ends[1][i]]) if moves else Point(ends[0][i])
            for name, wall in zip(scenario.obstacle_names, walls):
                distance = wall.distance(swept)
                if distance < r - PENETRATION:
                    found.append(f"edge {k}: disk {i} into {name} by {r - distance:.3g}")
            for end in (ends[0][i], ends[1][i]):
                if np.any(end < r - PENETRATION) or np.any(end > 1.0 - r + PENETRATION):
                    found.append(f"edge {k}: disk {i} leaves the workspace")
            for j in range(i):
                gap = _closest_approach(ends[0][i], ends[1][i], ends[0][j], ends[1][j])
                if gap < r + radii[j] - PENETRATION:
                    found.append(f"edge {k}: disks {j} and {i} overlap by {r + radii[j] - gap:.3g}")
    return found


MODES = st.sampled_from([("exact", 0.01), ("discrete", 0.01), ("discrete", 0.3)])
SETTINGS = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(problem=thin_problems(), planner=st.sampled_from(["rrtconnect", "prm", "rrt"]), mode=MODES)
def test_the_library_never_reports_a_colliding_path_solved(problem: Scenario, planner: str, mode: tuple[str, float]) -> None:
    motion, resolution = mode
    result = plan(problem, planner, time_limit=0.3, options=PlanOptions(motion_check=motion, resolution=resolution))
    if result.solved:
        assert result.verified and collisions(problem, result.path) == []
    if len(result.unverified_path):
        assert not result.solved and result.first_collision is not None
        # A refused path collides by the oracle, or grazes within the oracle's own tolerance: a disk rolling
        # exactly through a gap of its diameter has a rounding-level depth (1e-17) that the exact check refuses.
        grazes = result.first_collision.depth <= PENETRATION
        assert grazes or collisions(problem, result.unverified_path), "a path the exact check refused is collision-free to the oracle"


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(problem=thin_problems(), mode=MODES)
def test_motionlab_plan_never_reports_a_colliding_path_solved(problem: Scenario, mode: tuple[str, float]) -> None:
    motion, resolution = mode
    with tempfile.TemporaryDirectory() as directory:
        scenario_file = Path(directory) / "thin.toml"
        scenario_file.write_text(scenario_to_toml(problem), encoding="utf-8")
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            step = ["--resolution", str(resolution)] if motion == "discrete" else []  # the exact check has no step
            status = motionlab_main(["plan", "--scenario", str(scenario_file), "--time", "0.3", "--motion", motion, *step, "--json"])
    reply = json.loads(printed.getvalue())
    assert status == (0 if reply["solved"] else 1)
    if reply["solved"]:
        assert collisions(problem, np.array(reply["path"])) == []


def test_the_oracle_sees_a_1e6_wall_crossed_and_passes_a_gap_with_1e7_to_spare() -> None:
    radius = np.array([0.05])
    wall = Scenario("wall", Rectangle(0.0, 0.0, 1.0, 1.0), DiskFleet(radius), (Rectangle(0.5 - 5e-7, 0.0, 0.5 + 5e-7, 1.0),), ("wall",),
                    np.array([0.2, 0.5]), np.array([0.8, 0.5]))
    assert collisions(wall, np.array([wall.start, wall.goal])) == ["edge 0: disk 0 into wall by 0.05"]
    gap = 0.1 + 2e-7
    gapped = Scenario("gap", wall.workspace, wall.robot, (Rectangle(0.45, 0.0, 0.55, 0.5 - gap / 2), Rectangle(0.45, 0.5 + gap / 2, 0.55, 1.0)),
                      ("low", "high"), wall.start, wall.goal)
    assert collisions(gapped, np.array([gapped.start, gapped.goal])) == []
    assert len(collisions(gapped, np.array([gapped.start, [0.5, 0.5 + 2e-7], gapped.goal]))) == 2


def test_a_discrete_check_that_jumps_a_thin_wall_is_caught_and_reported_unsolved() -> None:
    wall = Scenario("wall", Rectangle(0.0, 0.0, 1.0, 1.0), DiskFleet(np.array([0.002])), (Rectangle(0.5 - 5e-4, 0.0, 0.5 + 5e-4, 1.0),), ("wall",),
                    np.array([0.2, 0.5]), np.array([0.8, 0.5]))
    result = plan(wall, "rrtconnect", time_limit=0.5, options=PlanOptions(motion_check="discrete", resolution=0.3))
    assert not result.solved and not result.verified
    assert result.first_collision is not None and "wall" in result.first_collision.what
    assert collisions(wall, result.unverified_path)
