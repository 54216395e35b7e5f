"""``motionlab plan``: plan one scenario with one planner and report the result."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from motionlab.geometry.budget import Cost, require_affordable
from motionlab.geometry.errors import InputError
from motionlab.planning.ompl.planners import PLANNERS
from motionlab.scenarios.cli.conventions import (
    add_out_option,
    checked_file,
    command_parser,
    created,
    exit_status,
    json_envelope,
    output_directory,
    print_json,
    report_written,
    stage,
)
from motionlab.scenarios.cli.force import add_force_option

if TYPE_CHECKING:
    from motionlab.planning.result import PlanResult
    from motionlab.scenarios.viewer.scene import Viewer

JSON_KEYS = (
    "solved",
    "verified",
    "exact",
    "time_to_first_solution_s",
    "total_time_s",
    "setup_s",
    "length",
    "min_clearance",
    "path",
    "state_checks",
    "edge_checks",
    "params",
    "first_collision",
    "unverified_path",
)

FLAG_NAMES = {
    "time_limit": "--time", "planner": "--planner", "seed": "--seed", "scenario": "--scenario", "resolution": "--resolution",
    "live server port": "--port", "iterations": "--iterations", "param": "--param",
}
"""Library parameter names in error messages -> this command's flags (``motionlab.scenarios.flag_names``)."""

RESULT_NAME, PAGE_NAME = "result.json", "view.html"
"""The files ``plan`` writes into its output directory: the JSON record (``--out``) and the viewer page."""


def register(subparsers: argparse._SubParsersAction, summary: str) -> None:
    """Add the ``plan`` sub-command."""
    parser = command_parser(subparsers, "plan", help=summary, description=summary)
    parser.add_argument("--scenario", required=True, metavar="NAME_OR_FILE", help="built-in name or TOML file")
    parser.add_argument("--planner", default="rrtconnect", help=f"one of: {', '.join(PLANNERS)}")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE", help="an OMPL parameter of the planner, e.g. range=0.3 (repeatable)")
    parser.add_argument("--shortcut", action="store_true", help="simplify with OMPL's PathSimplifier")
    parser.add_argument("--time", type=float, default=5.0, metavar="S", help="time budget in seconds (default 5)")
    parser.add_argument("--iterations", type=int, default=None, metavar="N", help="also stop after N collision checks: a budget that does not depend on machine load")
    parser.add_argument("--seed", type=int, default=None, metavar="K", help="seed OMPL and our samplers")
    parser.add_argument("--motion", choices=("exact", "discrete"), default="exact", help="edge checking (default exact)")
    parser.add_argument(
        "--resolution", type=float, default=None, help="step of the discrete edge check, with --motion discrete (workspace units, default 0.01)"
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    add_out_option(parser, "plan", f"{RESULT_NAME} and {PAGE_NAME}", by_default=False, viewing_flag="--serve")
    parser.add_argument("--view", type=Path, default=None, metavar="OUT.html", help="write the scene, planner graph and animated path as a self-contained page")
    parser.add_argument("--serve", action="store_true", help="serve the scene live on 127.0.0.1 until Ctrl-C (falls back to writing the page)")
    parser.add_argument("--port", type=int, default=None, help="first port to try for --serve (default: the live viewer's, 7000; busy ports fall back to the next)")
    add_force_option(parser)
    parser.set_defaults(handler=run, flag_names=FLAG_NAMES)


def summary_lines(result: PlanResult) -> list[str]:
    """Human-readable lines describing a plan result."""
    status = "solved" if result.solved else "no verified path" if result.first_collision is not None else "no solution"
    lines = [f"{result.scenario} / {result.planner}: {status} in {result.total_time_s:.3f} s (set-up {result.setup_s:.3f} s)"]
    if result.first_collision is not None:
        collision = result.first_collision
        lines.append(f"  the planner's path collides on edge {collision.segment} at {collision.fraction:.3f}: {collision.what} (depth {collision.depth:.3g})")
    if result.solved:
        lines += [
            f"  first solution   {result.time_to_first_solution_s:.3f} s (cost {result.first_solution_cost:.3f})",
            f"  length           {result.length:.3f} (raw {result.raw_length:.3f})",
            f"  min clearance    {result.min_clearance:.4f}",
            f"  waypoints        {len(result.path)}",
        ]
    lines += [
        f"  roadmap          {_graph_size(result)}",
        f"  checks           {result.state_checks} states, {result.edge_checks} edges, {result.sampled_states} batch-sampled",
    ]
    return lines


def _graph_size(result: PlanResult) -> str:
    """The planner's graph size for the summary; EIT*'s is not counted (``PlanResult.roadmap_vertices`` is None)."""
    if result.roadmap_vertices is None or result.roadmap_edges is None:
        return "not counted (its copy would run past the budget)"
    return f"{result.roadmap_vertices} vertices, {result.roadmap_edges} edges"


def run(args: argparse.Namespace) -> int:
    """Plan, print the result, then write and show what was asked for."""
    from motionlab.planning.ompl.options import validate_time_limit

    validate_time_limit(args.time, "--time")  # before the work estimate: --force does not lift the largest budget
    if args.port is not None:  # before planning, not when the server starts after it
        from motionlab.scenarios.viewer.live_server import checked_port

        checked_port(args.port)
    require_affordable([Cost("--time", f"a {args.time:g} s planning budget", 0.0, float(args.time))], args.force)
    view = None if args.view is None else checked_file(args.view, "--view")
    out = output_directory(args, wanted=args.serve and view is None, names=(RESULT_NAME, PAGE_NAME) if args.out is not None else (PAGE_NAME,))
    serve_page = view if view is not None else None if out is None else out / PAGE_NAME  # left by a --serve that cannot start
    from motionlab.planning.ompl.options import PlanOptions
    from motionlab.planning.ompl.planner_params import parse_assignments
    from motionlab.scenarios.problems.catalog import resolve_scenario
    from motionlab.scenarios.problems.robot_kinds import kind_of

    with stage(args, "load scenario"):
        scenario = resolve_scenario(args.scenario)
    drawing = view is not None or args.serve or args.out is not None
    if args.resolution is not None and args.motion != "discrete":
        raise InputError("--resolution: only the discrete edge check has a step; add --motion discrete (the exact check needs none)")
    resolution = PlanOptions.resolution if args.resolution is None else args.resolution
    options = PlanOptions(motion_check=args.motion, resolution=resolution, record_graph=drawing, iterations=args.iterations)
    params = parse_assignments(args.param, "--param")  # a name given twice is refused, not overwritten
    from motionlab.scenarios.problems.plan import plan  # after the file is read: it loads OMPL and the kernels

    with stage(args, "plan"):
        result = plan(scenario, args.planner, time_limit=args.time, seed=args.seed, shortcut=args.shortcut, options=options, params=params)
    full = result.to_json()
    record = {key: full[key] for key in JSON_KEYS}
    if args.json:
        print_json(args, record)
    else:
        print("\n".join(summary_lines(result)))
    if not drawing:
        return exit_status(result.solved)
    with stage(args, "viewer scene"):
        viewer = kind_of(scenario).plan_scene(scenario, result.path, result.graph, f"motionlab plan: {result.scenario} / {result.planner}")
    written: dict[str, Path] = {}
    if view is not None:
        written["page"] = viewer.save_html(created(view.parent) / view.name)  # checked up front: it can be created
    if args.out is not None:
        written["result"] = created(args.out) / RESULT_NAME
        written["result"].write_text(json.dumps(json_envelope(args, record)), encoding="utf-8")
        written["page"] = viewer.save_html(args.out / PAGE_NAME)
    report_written(args, written)
    if args.serve and serve_page is not None:
        serve(args, viewer, serve_page)
    return exit_status(result.solved)


def serve(args: argparse.Namespace, viewer: Viewer, page: Path) -> None:
    """Serve ``viewer`` live until Ctrl-C; a server that cannot start still leaves a page at ``page``."""
    from motionlab.scenarios.flag_names import naming_flags
    from motionlab.scenarios.viewer.live_server import DEFAULT_PORT, LiveServer, LiveServerError

    out = sys.stderr if args.json else sys.stdout
    try:
        server = LiveServer(viewer, port=DEFAULT_PORT if args.port is None else args.port).start()
    except (LiveServerError, OSError) as error:
        if not page.exists():
            viewer.save_html(created(page.parent) / page.name)
        reason = naming_flags(str(error), FLAG_NAMES)  # "live server port: every port ... is busy" -> "--port: ..."
        print(f"live viewer could not start ({reason}); open the static page instead: {page}", file=out)
        return
    with server:
        try:  # the announcement is inside: a Ctrl-C or SIGTERM right after it still ends here
            print(f"live viewer: {server.url}  (Ctrl-C to stop)", file=out, flush=True)
            server.wait()
        except KeyboardInterrupt:
            print("live viewer stopped", file=out)
