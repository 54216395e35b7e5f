"""``motionlab cobstacle``: C-space obstacles of five robots, each as a PNG, a viewer page and ``--json``.

Kinds: ``disk`` (translating disk: polygon grown by R), ``polygon`` (translating
convex robot: O ⊕ (−A)), ``rotating-disk`` ((x, y, θ): the disk C-obstacle
extruded), ``pr`` (PR arm, (x, θ) grid) and ``sampled`` (any polygonal robot,
(x, y, θ) grid). Polygons are given as ``"x,y x,y x,y ..."``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from motionlab.geometry.minkowski import DiskMinkowskiSum, translating_cobstacle
from motionlab.geometry.polygons import validate_simple_polygon
from motionlab.geometry.shapes import ConvexPolygon
from motionlab.geometry.errors import InputError
from motionlab.planning.cobstacles.grid import CObstacleGrid, validated_obstacles
from motionlab.planning.cobstacles.rotating_disk import extrusion_mismatch
from motionlab.planning.cobstacles.pr_arm import pr_cobstacle
from motionlab.robots.pr_arm import PRArm
from motionlab.scenarios.cobstacle import figures
from motionlab.scenarios.cobstacle.examples import (
    CONVEX_OBSTACLE,
    CONVEX_ROBOT,
    DISK_OBSTACLE,
    DISK_RADIUS,
    PR_COUNTS,
    PR_OBSTACLES,
    ROTATING_DISK_COUNTS,
    SAMPLED_COUNTS,
    SAMPLED_OBSTACLES,
    SAMPLED_ROBOT,
    parse_polygon,
    rotating_disk_grid,
    sampled_grid,
)
from motionlab.scenarios.cobstacle import scene as scenes
from motionlab.scenarios.cli.output_dir import output_directory

def convex_argument(text: str, option: str) -> ConvexPolygon:
    """Parse a convex polygon for ``option``; errors name the option and say "not simple" for a bow-tie."""
    points = validate_simple_polygon(parse_polygon(text, option), option)
    try:
        return ConvexPolygon(points)
    except InputError as error:
        raise InputError(f"{option}: {str(error).removeprefix('polygon: ')}") from None


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("cobstacle", help="C-space obstacles: disk, polygon, rotating-disk, pr, sampled")
    kinds = parser.add_subparsers(dest="kind", required=True)

    def add(name: str, help_text: str) -> argparse.ArgumentParser:
        sub = kinds.add_parser(name, help=help_text)
        sub.add_argument("--out", type=Path, default=Path("."), metavar="DIR", help="directory for cobstacle_<kind>.png/.html")
        sub.add_argument("--json", action="store_true", help="print one JSON object")
        sub.set_defaults(handler=run)
        return sub

    disk = add("disk", "translating disk: the polygon grown by R (exact, with arc corners)")
    disk.add_argument("--polygon", default=DISK_OBSTACLE, help="simple polygon 'x,y x,y ...' (convex or not)")
    disk.add_argument("--radius", type=float, default=DISK_RADIUS, help="disk radius R")
    disk.add_argument("--query", default="", help="points 'x,y ...' to test for membership")
    polygon = add("polygon", "translating convex robot A against convex obstacle O: O ⊕ (−A) in O(m + n)")
    polygon.add_argument("--obstacle", default=CONVEX_OBSTACLE, help="convex obstacle 'x,y ...'")
    polygon.add_argument("--robot", default=CONVEX_ROBOT, help="convex robot 'x,y ...' around its reference point")
    rotating = add("rotating-disk", "disk with heading (x, y, θ): the 2-D C-obstacle extruded along θ")
    rotating.add_argument("--polygon", default=DISK_OBSTACLE, help="simple polygon 'x,y ...'")
    rotating.add_argument("--radius", type=float, default=DISK_RADIUS, help="disk radius R")
    rotating.add_argument("--counts", type=int, nargs=3, default=ROTATING_DISK_COUNTS, metavar=("NX", "NY", "NTHETA"))
    pr = add("pr", "PR arm (x in [0, 25], bar of length 10): (x, θ) C-obstacle on a grid")
    pr.add_argument("--obstacle", action="append", default=None, help="polygon 'x,y ...' (repeatable)")
    pr.add_argument("--counts", type=int, nargs=2, default=PR_COUNTS, metavar=("NX", "NTHETA"))
    sampled = add("sampled", "any polygonal robot: (x, y, θ) C-obstacle by sampling poses")
    sampled.add_argument("--robot", default=SAMPLED_ROBOT, help="simple polygon 'x,y ...' in the robot frame")
    sampled.add_argument("--obstacle", action="append", default=None, help="polygon 'x,y ...' (repeatable)")
    sampled.add_argument("--counts", type=int, nargs=3, default=SAMPLED_COUNTS, metavar=("NX", "NY", "NTHETA"))


def _grid_summary(grid: CObstacleGrid) -> dict[str, Any]:
    return {"axes": list(grid.axes), "shape": list(grid.occupied.shape), "fraction": grid.fraction}


def run(args: argparse.Namespace) -> int:
    output_directory(args.out)
    stem = args.out / f"cobstacle_{args.kind.replace('-', '_')}"
    png, html = stem.with_suffix(".png"), stem.with_suffix(".html")
    summary: dict[str, Any] = {"kind": args.kind}
    if args.kind in ("disk", "rotating-disk"):
        grown = DiskMinkowskiSum(parse_polygon(args.polygon, "--polygon"), args.radius)
        summary.update(polygon=grown.vertices.tolist(), radius=grown.radius)
        if args.kind == "disk":
            queries = parse_polygon(args.query, "--query") if args.query.strip() else np.zeros((0, 2))
            summary["boundary_pieces"] = len(grown.boundary(0.05 * grown.radius))
            summary["queries"] = [{"point": q.tolist(), "distance": float(d), "inside": bool(d <= grown.radius)}
                                  for q, d in zip(queries, grown.distance(queries) if len(queries) else [])]
            figures.save_disk_figure(grown, png)
            scenes.disk_scene(grown).save_html(html)
        else:
            grid = rotating_disk_grid(grown, tuple(args.counts))
            summary.update(_grid_summary(grid), extrusion_mismatch=extrusion_mismatch(grid))
            figures.save_surface_figure(grid, [grown.vertices], png, "rotating disk: the 2-D C-obstacle extruded along θ",
                                        grown.boundary(0.05 * grown.radius))
            scenes.surface_scene(grid, [grown.vertices], "motionlab cobstacle: rotating disk").save_html(html)
    elif args.kind == "polygon":
        obstacle = convex_argument(args.obstacle, "--obstacle")
        robot = convex_argument(args.robot, "--robot")
        cobstacle = translating_cobstacle(obstacle, robot)
        summary.update(obstacle=obstacle.vertices().tolist(), robot=robot.local_vertices.tolist(),
                       cobstacle=cobstacle.vertices().tolist(), vertex_count=len(cobstacle.local_vertices))
        figures.save_polygon_figure(obstacle, robot, cobstacle, png)
        scenes.polygon_scene(obstacle, robot, cobstacle).save_html(html)
    elif args.kind == "pr":
        arm = PRArm()
        obstacles = list(validated_obstacles([parse_polygon(o, "--obstacle") for o in args.obstacle or PR_OBSTACLES], "--obstacle"))
        grid = pr_cobstacle(arm, obstacles, *args.counts)
        summary.update(_grid_summary(grid))
        figures.save_pr_figure(arm, obstacles, grid, png)
        scenes.pr_scene(arm, obstacles, grid).save_html(html)
    else:
        robot = parse_polygon(args.robot, "--robot")
        obstacles = list(validated_obstacles([parse_polygon(o, "--obstacle") for o in args.obstacle or SAMPLED_OBSTACLES], "--obstacle"))
        grid = sampled_grid(robot, obstacles, tuple(args.counts))
        summary.update(_grid_summary(grid))
        figures.save_surface_figure(grid, obstacles, png, "sampled C-obstacle of a polygonal robot")
        scenes.surface_scene(grid, obstacles, "motionlab cobstacle: sampled").save_html(html)
    summary["files"] = {"png": str(png), "html": str(html)}
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"cobstacle {args.kind}: " + ", ".join(f"{k} {v}" for k, v in summary.items() if k in ("radius", "vertex_count", "shape", "fraction", "extrusion_mismatch")))
        print(f"wrote {png} and {html}")
    return 0
