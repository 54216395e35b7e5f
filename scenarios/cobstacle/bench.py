"""Benchmark: vectorized grid C-obstacles vs per-configuration baselines, in one process.

Run with ``python -m motionlab.scenarios.cobstacle.bench``. Times, best of ``--repeats``:

- ``sampled``: ``sampled_cobstacle`` (one batched polygon-polygon pass per θ) against
  a per-pose loop over python-fcl (``fcl_collide`` of the placed robot and each obstacle);
- ``sampled prefilter``: ``motionlab cobstacle sampled --counts 200 150 90``'s grid (the
  default L-shaped robot and obstacles) with the bounding-box prefilter against the exact
  test at every cell (``prefilter=False``);
- ``pr``: ``pr_cobstacle`` (every bar against every edge at once) against a per-pose
  loop over ``segments_collide`` and ``point_in_polygon``;
- ``disk``: ``DiskMinkowskiSum.contains`` on many points in one call against
  ``polygon_distance`` called one point at a time.

Both sides of each row answer the same grid; the script checks they agree and
prints the speed-up.
"""

from __future__ import annotations

import argparse

import numpy as np

from motionlab.geometry.fcl_shapes import fcl_collide
from motionlab.geometry.minkowski import DiskMinkowskiSum, polygon_distance
from motionlab.geometry.polygons import point_in_polygon
from motionlab.geometry.segments import segments_collide
from motionlab.geometry.shapes import ConvexPolygon, Pose2
from motionlab.planning.cobstacles.pr_arm import pr_cobstacle
from motionlab.planning.cobstacles.sampled import sampled_cobstacle
from motionlab.robots.pr_arm import PRArm
from motionlab.scenarios.cobstacle.examples import SAMPLED_OBSTACLES, SAMPLED_ROBOT, parse_polygon, sampled_grid
from motionlab.scenarios.timing import best_time

OBSTACLES = [np.array([[2.0, 2.0], [5.0, 2.0], [5.0, 4.0], [2.0, 4.0]]), np.array([[7.0, 6.0], [10.0, 5.0], [9.0, 9.0]])]
ROBOT = np.array([[-1.0, -0.4], [1.0, -0.4], [1.2, 0.4], [-0.8, 0.4]])
PREFILTER_COUNTS = (200, 150, 90)
"""The sampled grid a user waited 56 s for before the prefilter."""

PR_OBSTACLES = [np.array([[5.0, 3.0], [9.0, 3.0], [9.0, 7.0], [5.0, 7.0]]), np.array([[14.0, -7.0], [21.0, -7.0], [17.5, -2.0]])]


def sampled_loop(counts: tuple[int, int, int]) -> np.ndarray:
    grid = sampled_cobstacle(ROBOT, OBSTACLES, (0.0, 12.0), (0.0, 11.0), counts)
    obstacles = [ConvexPolygon(o) for o in OBSTACLES]
    out = np.zeros(grid.occupied.shape, dtype=bool)
    for index in np.ndindex(*out.shape):
        theta, y, x = (grid.values[axis][i] for axis, i in enumerate(index))
        placed = ConvexPolygon(ROBOT, Pose2(x, y, theta))
        out[index] = any(fcl_collide(placed, o) for o in obstacles)
    return out


def pr_loop(arm: PRArm, counts: tuple[int, int]) -> np.ndarray:
    grid = pr_cobstacle(arm, PR_OBSTACLES, *counts)
    out = np.zeros(grid.occupied.shape, dtype=bool)
    for i, theta in enumerate(grid.values[0]):
        for j, x in enumerate(grid.values[1]):
            joint, tip = (p[0] for p in arm.bar_segments(np.array([x, theta])))
            out[i, j] = any(
                any(segments_collide(joint, tip, o[k], o[(k + 1) % len(o)]) for k in range(len(o)))
                or bool(point_in_polygon(joint, o))
                for o in PR_OBSTACLES
            )
    return out


def prefilter_row(repeats: int) -> tuple[str, int, float, float, bool]:
    """The sampled C-obstacle of the CLI's defaults at ``PREFILTER_COUNTS``: prefiltered (best of ``repeats``) vs exact everywhere (once)."""
    robot = parse_polygon(SAMPLED_ROBOT, "robot")
    obstacles = [parse_polygon(text, "obstacle") for text in SAMPLED_OBSTACLES]
    fast, grid = best_time(lambda: sampled_grid(robot, obstacles, PREFILTER_COUNTS), repeats)
    slow, exact = best_time(lambda: sampled_grid(robot, obstacles, PREFILTER_COUNTS, prefilter=False), 1)
    return ("sampled 200x150x90, box prefilter vs exact test everywhere", grid.occupied.size, fast, slow, bool(np.array_equal(grid.occupied, exact.occupied)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="best of this many runs (default 3)")
    args = parser.parse_args()
    rows = [prefilter_row(args.repeats)]
    counts3 = (24, 22, 12)
    fast, grid = best_time(lambda: sampled_cobstacle(ROBOT, OBSTACLES, (0.0, 12.0), (0.0, 11.0), counts3), args.repeats)
    slow, baseline = best_time(lambda: sampled_loop(counts3), 1)
    rows.append(("sampled vs per-pose fcl", grid.occupied.size, fast, slow, bool(np.array_equal(grid.occupied, baseline))))
    arm, counts2 = PRArm(), (101, 90)
    fast, grid = best_time(lambda: pr_cobstacle(arm, PR_OBSTACLES, *counts2), args.repeats)
    slow, baseline = best_time(lambda: pr_loop(arm, counts2), 1)
    rows.append(("pr vs per-pose segment tests", grid.occupied.size, fast, slow, bool(np.array_equal(grid.occupied, baseline))))
    grown = DiskMinkowskiSum(np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [2.0, 1.2], [0.0, 3.0]]), 0.6)
    points = np.random.default_rng(0).uniform(-2.0, 6.0, (20_000, 2))
    fast, inside = best_time(lambda: grown.contains(points), args.repeats)
    slow, loop = best_time(lambda: np.array([polygon_distance(p[None], grown.vertices)[0] <= grown.radius for p in points]), 1)
    rows.append(("disk contains vs per-point", len(points), fast, slow, bool(np.array_equal(inside, loop))))
    print("| case | cells | fast (ms) | baseline (ms) | speed-up | agree |")
    print("|---|---:|---:|---:|---:|---|")
    for name, cells, fast, slow, agree in rows:
        print(f"| {name} | {cells:,} | {1e3 * fast:.1f} | {1e3 * slow:.1f} | {slow / fast:.0f}x | {agree} |")


if __name__ == "__main__":
    main()
