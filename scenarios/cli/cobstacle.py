"""``motionlab cobstacle``: C-space obstacles of five robots, each as a PNG, a viewer page and ``--json``.

Kinds: ``disk`` (translating disk: polygon grown by R), ``polygon`` (translating
convex robot: O ⊕ (−A)), ``rotating-disk`` ((x, y, θ): the disk C-obstacle
extruded), ``pr`` (PR arm, (x, θ) grid) and ``sampled`` (any polygonal robot,
(x, y, θ) grid). Polygons are given as ``"x,y x,y x,y ..."``.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from motionlab.geometry.budget import Cost, require_affordable
from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import integer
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
)
from motionlab.scenarios.cli.conventions import (
    FOUND,
    add_out_option,
    command_parser,
    created,
    output_directory,
    print_json,
    report_written,
    stage,
)
from motionlab.scenarios.cli.force import add_force_option

FLAG_NAMES = {"radius": "--radius", "points": "--query"}
"""Library parameter names in error messages -> this command's flags (``motionlab.scenarios.flag_names``)."""

if TYPE_CHECKING:
    from motionlab.geometry.shapes import ConvexPolygon
    from motionlab.planning.cobstacles.grid import CObstacleGrid


BOUNDARY_SPACING = 0.05
"""Spacing of the drawn boundary of a disk's C-obstacle, as a fraction of the disk's radius."""


def convex_argument(vertices: np.ndarray, option: str) -> ConvexPolygon:
    """The convex polygon ``vertices`` of ``option``; errors name the option and say "not simple" for a bow-tie."""
    from motionlab.geometry.polygons import validate_simple_polygon
    from motionlab.geometry.shapes import ConvexPolygon

    points = validate_simple_polygon(vertices, option)
    try:
        return ConvexPolygon(points)
    except InputError as error:
        raise InputError(f"{option}: {str(error).removeprefix('polygon: ')}") from None


def register(subparsers: argparse._SubParsersAction, summary: str) -> None:
    """Add the ``cobstacle`` sub-command and its five kinds."""
    parser = command_parser(subparsers, "cobstacle", help=summary, description=summary)
    kinds = parser.add_subparsers(dest="kind", required=True)

    def add(name: str, help_text: str) -> argparse.ArgumentParser:
        sub = command_parser(kinds, name, help=help_text)
        add_out_option(sub, "cobstacle", "cobstacle_<kind>.png and .html", by_default=True)
        sub.add_argument("--json", action="store_true", help="print one JSON object")
        add_force_option(sub)
        sub.set_defaults(handler=run, flag_names=FLAG_NAMES)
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


def _counts(args: argparse.Namespace) -> tuple[int, ...]:
    """``--counts``, each an integer >= 2."""
    return tuple(integer(c, "--counts", 2, "integers >= 2 (grid points per axis)") for c in args.counts)


def _xyt_counts(args: argparse.Namespace) -> tuple[int, int, int]:
    """``--counts`` of an (x, y, θ) kind (rotating-disk, sampled), whose parser takes exactly three."""
    nx, ny, ntheta = _counts(args)
    return nx, ny, ntheta


def _polygons(args: argparse.Namespace) -> dict[str, list[np.ndarray]]:
    """The polygon options of ``args.kind``, parsed (not yet validated as simple polygons), by option."""
    if args.kind in ("disk", "rotating-disk"):
        return {"--polygon": [parse_polygon(args.polygon, "--polygon")]}
    if args.kind == "polygon":
        return {"--obstacle": [parse_polygon(args.obstacle, "--obstacle")], "--robot": [parse_polygon(args.robot, "--robot")]}
    default = PR_OBSTACLES if args.kind == "pr" else SAMPLED_OBSTACLES
    polygons = {"--obstacle": [parse_polygon(o, "--obstacle") for o in args.obstacle or default]}
    if args.kind == "sampled":
        polygons["--robot"] = [parse_polygon(args.robot, "--robot")]
    return polygons


def _costs(args: argparse.Namespace, polygons: dict[str, list[np.ndarray]]) -> list[Cost]:
    """Estimated cost of the run: validating the polygons, the grid and its surface."""
    from motionlab.geometry.minkowski import disk_boundary_cost
    from motionlab.geometry.polygons import simple_polygon_cost
    from motionlab.planning.cobstacles.pr_arm import pr_cost
    from motionlab.planning.cobstacles.rotating_disk import rotating_disk_cost
    from motionlab.planning.cobstacles.sampled import sampled_cost
    from motionlab.scenarios.cobstacle.mesh import surface_cost

    costs = [simple_polygon_cost([len(p) for p in ps], option, f"{option} polygons") for option, ps in polygons.items()]
    if args.kind == "disk":  # the boundary for the summary, then (counted always) for the figure and the page
        queries = len(parse_polygon(args.query, "--query")) if args.query.strip() else 0
        spacings = (BOUNDARY_SPACING * args.radius, 0.02 * args.radius + 1e-3, 0.02 * args.radius + 1e-3)
        costs.append(disk_boundary_cost(polygons["--polygon"][0], args.radius, spacings, queries, "--polygon"))
    if args.kind in ("disk", "polygon"):
        return costs
    counts = _counts(args)
    edges = [len(p) for p in polygons["--obstacle" if args.kind != "rotating-disk" else "--polygon"]]
    if args.kind == "pr":
        return [*costs, pr_cost(counts[0], counts[1], edges, "--counts")]
    xyt = _xyt_counts(args)
    grid = rotating_disk_cost(xyt, edges[0], "--counts") if args.kind == "rotating-disk" else sampled_cost(xyt, len(polygons["--robot"][0]), edges, "--counts")
    return [*costs, grid, surface_cost(counts, "--counts")]


@dataclass(frozen=True)
class Computed:
    """One kind's C-obstacle: its JSON summary, and how to draw it as a PNG and as a viewer page."""

    summary: dict[str, Any]
    save_png: Callable[[Path], Path]
    save_html: Callable[[Path], Path]


def compute(args: argparse.Namespace, polygons: dict[str, list[np.ndarray]]) -> Computed:
    """Compute the C-obstacle ``args.kind`` asks for, from its parsed ``polygons`` (``_polygons``)."""
    from motionlab.geometry.minkowski import DiskMinkowskiSum, translating_cobstacle
    from motionlab.geometry.polygons import validate_simple_polygon
    from motionlab.planning.cobstacles.grid import validated_obstacles
    from motionlab.planning.cobstacles.pr_arm import pr_cobstacle
    from motionlab.planning.cobstacles.rotating_disk import extrusion_mismatch
    from motionlab.robots.pr_arm import PRArm
    from motionlab.scenarios.cobstacle import figures
    from motionlab.scenarios.cobstacle import scene as scenes
    from motionlab.scenarios.cobstacle.examples import rotating_disk_grid, sampled_grid

    summary: dict[str, Any] = {"kind": args.kind}
    if args.kind in ("disk", "rotating-disk"):
        grown = DiskMinkowskiSum(validate_simple_polygon(polygons["--polygon"][0], "--polygon"), args.radius)
        summary.update(polygon=grown.vertices.tolist(), radius=grown.radius)
        if args.kind == "disk":
            queries = parse_polygon(args.query, "--query") if args.query.strip() else np.zeros((0, 2))
            with stage(args, "disk C-obstacle boundary and queries"):
                summary["boundary_pieces"] = len(grown.boundary(BOUNDARY_SPACING * grown.radius))
                summary["queries"] = [{"point": q.tolist(), "distance": float(d), "inside": bool(d <= grown.radius)}
                                      for q, d in zip(queries, grown.distance(queries) if len(queries) else [])]
            return Computed(summary, lambda png: figures.save_disk_figure(grown, png), lambda html: scenes.disk_scene(grown).save_html(html))
        with stage(args, "rotating-disk grid", unit="slice") as progress:
            grid = rotating_disk_grid(grown, _xyt_counts(args), progress=progress)
        summary.update(_grid_summary(grid), extrusion_mismatch=extrusion_mismatch(grid))
        return Computed(
            summary,
            lambda png: figures.save_surface_figure(grid, [grown.vertices], png, "rotating disk: the 2-D C-obstacle extruded along θ",
                                                    grown.boundary(BOUNDARY_SPACING * grown.radius)),
            lambda html: scenes.surface_scene(grid, [grown.vertices], "motionlab cobstacle: rotating disk").save_html(html),
        )
    if args.kind == "polygon":
        obstacle = convex_argument(polygons["--obstacle"][0], "--obstacle")
        robot = convex_argument(polygons["--robot"][0], "--robot")
        with stage(args, "Minkowski sum O + (-A)"):
            cobstacle = translating_cobstacle(obstacle, robot)
        summary.update(obstacle=obstacle.vertices().tolist(), robot=robot.local_vertices.tolist(),
                       cobstacle=cobstacle.vertices().tolist(), vertex_count=len(cobstacle.local_vertices))
        return Computed(
            summary,
            lambda png: figures.save_polygon_figure(obstacle, robot, cobstacle, png),
            lambda html: scenes.polygon_scene(obstacle, robot, cobstacle).save_html(html),
        )
    if args.kind == "pr":
        arm = PRArm()
        obstacles = list(validated_obstacles(polygons["--obstacle"], "--obstacle"))
        nx, ntheta = _counts(args)
        with stage(args, "PR-arm grid", unit="row") as progress:
            grid = pr_cobstacle(arm, obstacles, nx, ntheta, progress=progress)
        summary.update(_grid_summary(grid))
        return Computed(summary, lambda png: figures.save_pr_figure(arm, obstacles, grid, png), lambda html: scenes.pr_scene(arm, obstacles, grid).save_html(html))
    outline = validate_simple_polygon(polygons["--robot"][0], "--robot")
    obstacles = list(validated_obstacles(polygons["--obstacle"], "--obstacle"))
    with stage(args, "sampled grid", unit="slice") as progress:
        grid = sampled_grid(outline, obstacles, _xyt_counts(args), progress=progress)
    summary.update(_grid_summary(grid))
    return Computed(
        summary,
        lambda png: figures.save_surface_figure(grid, obstacles, png, "sampled C-obstacle of a polygonal robot"),
        lambda html: scenes.surface_scene(grid, obstacles, "motionlab cobstacle: sampled").save_html(html),
    )


def file_names(args: argparse.Namespace) -> dict[str, str]:
    """What ``cobstacle KIND`` writes into its output directory, by kind of file: ``cobstacle_<kind>.png`` and ``.html``."""
    stem = f"cobstacle_{args.kind.replace('-', '_')}"
    return {"png": f"{stem}.png", "html": f"{stem}.html"}


def run(args: argparse.Namespace) -> int:
    """Check the cost, compute, draw where the output rules say, report."""
    from motionlab.geometry.minkowski import disk_radius

    polygons = _polygons(args)
    if args.kind in ("disk", "rotating-disk"):
        disk_radius(args.radius, polygons["--polygon"][0], "--radius", fraction=BOUNDARY_SPACING)
    require_affordable(_costs(args, polygons), args.force)
    names = file_names(args)
    out = output_directory(args, wanted=not args.json, names=names.values())
    computed = compute(args, polygons)
    summary = computed.summary
    files: dict[str, Path] = {}
    if out is not None:
        with stage(args, "figure and viewer page"):
            files["png"] = computed.save_png(created(out) / names["png"])
            files["html"] = computed.save_html(out / names["html"])
    summary["files"] = {kind: str(path) for kind, path in files.items()}
    if args.json:
        print_json(args, summary)
    else:
        print(f"cobstacle {args.kind}: " + ", ".join(f"{k} {v}" for k, v in summary.items() if k in ("radius", "vertex_count", "shape", "fraction", "extrusion_mismatch")))
    report_written(args, files)
    return FOUND
