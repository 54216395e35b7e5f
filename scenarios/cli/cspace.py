"""``motionlab cspace ENV``: the gripper's free C-space on a grid, its components and surface.

``ENV`` is a built-in environment name (``--list`` prints them) or an environment file.
"""

from __future__ import annotations

import argparse
import math
import webbrowser
from pathlib import Path
from typing import TYPE_CHECKING, Any

from motionlab.geometry.budget import require_affordable
from motionlab.geometry.errors import InputError
from motionlab.scenarios.cli.conventions import (
    FOUND,
    add_out_option,
    command_parser,
    created,
    exit_status,
    output_directory,
    print_json,
    report_written,
    stage,
)
from motionlab.scenarios.cli.force import add_force_option

if TYPE_CHECKING:
    from motionlab.planning.gripper.components import GridPath, TorusComponents
    from motionlab.planning.gripper.grid import CSpaceGrid, GripperEnv


SURFACE_STEM = "free"
"""The stem of the free-space surface files: ``export_surface`` writes ``<stem>.stl`` and ``<stem>.glb``."""

FILE_NAMES = {"grid": "grid.npz", "stl": f"{SURFACE_STEM}.stl", "glb": f"{SURFACE_STEM}.glb", "png": "cspace.png", "page": "view.html"}
"""What ``cspace`` writes into its output directory, by the kind ``report_written`` prints."""


def parse_resolution(text: str) -> tuple[int, int, int]:
    """``"100,100,100"`` or ``"64"`` -> validated (n1, n2, n3)."""
    from motionlab.planning.gripper.grid import check_resolution

    parts = [p.strip() for p in text.split(",")]
    if len(parts) not in (1, 3) or not all(p.lstrip("-").isdigit() for p in parts):
        raise InputError(f"--res: expected 1 or 3 comma-separated integers like 100,100,100, got {text!r}")
    try:
        return check_resolution([int(p) for p in parts] * (3 if len(parts) == 1 else 1), bytes_per_cell=0)
    except InputError as error:
        raise InputError(f"--res: {error}") from None


def parse_configuration(text: str, field: str) -> tuple[float, float, float]:
    """``"0.1,2,3.1"`` -> three joint angles in radians, each within +-``MAX_COORDINATE``."""
    from motionlab.geometry.validation import bounded_array

    parts = text.split(",")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise InputError(f"{field}: expected 3 comma-separated angles in radians like 0,1.5,3, got {text!r}")
    angles = bounded_array(values, field, (3,))
    return float(angles[0]), float(angles[1]), float(angles[2])


def register(subparsers: argparse._SubParsersAction, summary: str) -> None:
    """Add the ``cspace`` sub-command."""
    parser = command_parser(
        subparsers,
        "cspace",
        help=summary,
        description="Sample the gripper's C-space (3-torus) on a grid; report free fraction and "
        "components; optionally write the grid, the free-space surface and a viewer page.",
    )
    parser.add_argument(
        "envfile", nargs="?", metavar="ENV", help="a built-in environment name (see --list) or an environment file (README, section gripper)"
    )
    parser.add_argument("--list", action="store_true", help="print the built-in environment names and exit")
    parser.add_argument(
        "--degrees", action="store_true", help="the file's obstacle orientations are in degrees (default: radians, or its '# orientation:' line)"
    )
    parser.add_argument(
        "--res", default="100,100,100", help="grid points per joint: n or n1,n2,n3 (default 100,100,100)"
    )
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--no-self", action="store_true", help="ignore self-collision (link 1 against the gripper)")
    mode.add_argument("--self-only", action="store_true", help="ignore obstacles: the self-collision-only map")
    add_out_option(parser, "cspace", ", ".join(FILE_NAMES.values()), by_default=False)
    parser.add_argument("--view", action="store_true", help=f"open {FILE_NAMES['page']} in a web browser")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument(
        "--connect",
        nargs=2,
        metavar=("Q1", "Q2"),
        help="two configurations a,b,c (radians): a grid path between them whose every motion is proven collision-free",
    )
    add_force_option(parser)
    parser.set_defaults(handler=run)


def _summary(env: GripperEnv, grid: CSpaceGrid, components: TorusComponents, path: GridPath | None) -> dict[str, Any]:
    summary: dict[str, Any] = {
        "env": env.name,
        "resolution": list(grid.resolution),
        "self_collision": grid.self_collision,
        "obstacles": len(env.obstacles),
        "free_fraction": grid.free_fraction,
        "seconds": grid.seconds,
        "configs_per_s": grid.configs_per_s,
        "components": components.count,
        "largest_component_cells": int(components.sizes().max(initial=0)),
    }
    if path is not None:
        summary["connect"] = {
            "start_cell": list(path.start_cell),
            "goal_cell": list(path.goal_cell),
            "connected": path.connected,
            "path_cells": len(path.cells),
            "blocked_steps": path.blocked_steps,
            "reason": path.reason,
        }
    return summary


def _write_outputs(
    args: argparse.Namespace, out: Path, env: GripperEnv, grid: CSpaceGrid, components: TorusComponents, path: GridPath | None
) -> dict[str, Path]:
    import numpy as np

    from motionlab.planning.gripper.surface import free_surface
    from motionlab.scenarios.gripper.figures import save_cspace_figure
    from motionlab.scenarios.gripper.scene import cspace_view_html
    from motionlab.scenarios.gripper.surface_files import export_surface

    np.savez_compressed(
        out / FILE_NAMES["grid"],
        free=grid.free,
        labels=grid.labels,
        components=components.labels,
        resolution=np.array(grid.resolution),
        obstacle_names=np.array(env.obstacle_names, dtype=str),
        path_cells=path.cells if path is not None else np.empty((0, 3), dtype=np.int64),
    )
    with stage(args, "free-space surface"):
        mesh = free_surface(grid.free)
    meshes = export_surface(mesh, out, SURFACE_STEM)
    with stage(args, "figure and viewer page"):
        figure = save_cspace_figure(out / FILE_NAMES["png"], env, grid)
        page = cspace_view_html(env, grid, mesh, path, out / FILE_NAMES["page"])
    return {"grid": out / FILE_NAMES["grid"], **{mesh_file.suffix[1:]: mesh_file for mesh_file in meshes}, "png": figure, "page": page}


def _list_builtin() -> int:
    """Print each built-in environment: its name, obstacle count and file."""
    from motionlab.scenarios.gripper.env import BUILTIN_ENVS, load_gripper_env

    for name, path in BUILTIN_ENVS.items():
        count = len(load_gripper_env(path).obstacles)
        print(f"{name:14s} {count:2d} obstacle{'' if count == 1 else 's'}  {path}")
    return FOUND


def run(args: argparse.Namespace) -> int:
    """Compute the grid, components and optional outputs; print a summary (or, with ``--list``, the built-in names)."""
    from motionlab.planning.gripper.grid import cspace_cost

    if args.list:
        return _list_builtin()
    if args.envfile is None:
        raise InputError("expected a built-in environment name or an environment file; --list prints the names", field="ENV")
    resolution = parse_resolution(args.res)
    configs = [parse_configuration(q, f"--connect Q{i}") for i, q in enumerate(args.connect or (), start=1)]
    out = output_directory(args, wanted=args.view, names=FILE_NAMES.values())
    from motionlab.scenarios.gripper.env import resolve_gripper_env

    env = resolve_gripper_env(args.envfile, "degrees" if args.degrees else None)  # before scipy.ndimage: a bad file is refused at once
    from motionlab.planning.gripper.components import torus_components
    from motionlab.planning.gripper.connect import connect_configurations
    from motionlab.planning.gripper.grid import cspace_grid, obstacle_cost

    if args.self_only:
        env = env.without_obstacles()
    require_affordable([cspace_cost(resolution, "--res"), obstacle_cost(resolution, len(env.obstacles), "ENV")], args.force)
    with stage(args, "C-space grid", unit="batch") as progress:
        grid = cspace_grid(env, resolution, self_collision=not args.no_self, progress=progress)
    with stage(args, "free components"):
        components = torus_components(grid.free)
    path = None
    if configs:
        with stage(args, "grid path, every step checked"):
            path = connect_configurations(env, grid, configs[0], configs[1])
    written = {} if out is None else _write_outputs(args, created(out), env, grid, components, path)
    summary = _summary(env, grid, components, path)
    if args.json:
        print_json(args, summary, indent=2)
    else:
        print(
            f"{env.name}: {grid.resolution[0]}x{grid.resolution[1]}x{grid.resolution[2]} grid, "
            f"free fraction {grid.free_fraction:.4f}, {components.count} components, "
            f"{grid.seconds:.3f} s ({grid.configs_per_s:.3g} configs/s)"
        )
        if path is not None:
            verdict = f"not connected: {path.reason}"
            if path.connected:
                verdict = f"connected by a {len(path.cells)}-cell grid path, every step proven collision-free"
            print(f"connect {path.start_cell} -> {path.goal_cell}: {verdict}")
    report_written(args, written)
    if args.view:
        webbrowser.open(written["page"].resolve().as_uri())
    return exit_status(path is None or path.connected)
