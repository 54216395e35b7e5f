"""``motionlab plan``: plan one scenario with one planner and report the result."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from motionlab.geometry.budget import Cost, require_affordable
from motionlab.planning.ompl.options import PlanOptions

from motionlab.scenarios.problems.plan import plan
from motionlab.planning.ompl.planners import PLANNERS
from motionlab.planning.result import PlanResult
from motionlab.scenarios.problems.catalog import resolve_scenario
from motionlab.scenarios.viewer.live_server import DEFAULT_PORT, LiveServer, LiveServerError
from motionlab.scenarios.problems.robot_kinds import kind_of
from motionlab.scenarios.viewer.scene import Viewer
from motionlab.scenarios.cli.force import add_force_option

JSON_KEYS = (
    "solved",
    "exact",
    "time_to_first_solution_s",
    "total_time_s",
    "length",
    "min_clearance",
    "path",
    "state_checks",
    "edge_checks",
)


FLAG_NAMES = {"time_limit": "--time", "planner": "--planner", "seed": "--seed", "scenario": "--scenario", "resolution": "--resolution", "live server port": "--port"}
"""Library parameter names in error messages -> this command's flags (``motionlab.scenarios.cli.flags``)."""


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("plan", help="plan one scenario with one planner")
    parser.add_argument("--scenario", required=True, metavar="NAME_OR_FILE", help="built-in name or TOML file")
    parser.add_argument("--planner", default="rrtconnect", help=f"one of: {', '.join(PLANNERS)}")
    parser.add_argument("--shortcut", action="store_true", help="simplify with OMPL's PathSimplifier")
    parser.add_argument("--time", type=float, default=5.0, metavar="S", help="time budget in seconds (default 5)")
    parser.add_argument("--seed", type=int, default=None, metavar="K", help="seed OMPL and our samplers")
    parser.add_argument("--motion", choices=("exact", "discrete"), default="exact", help="edge checking (default exact)")
    parser.add_argument("--resolution", type=float, default=0.01, help="step of the discrete edge check (workspace units)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--view", type=Path, default=None, metavar="OUT.html", help="write the scene, planner graph and animated path as a self-contained page")
    parser.add_argument("--serve", action="store_true", help="serve the scene live on 127.0.0.1 until Ctrl-C (falls back to writing the page)")
    parser.add_argument("--port", type=int, default=DEFAULT_PORT, help=f"first port to try for --serve (default {DEFAULT_PORT}; busy ports fall back to the next)")
    add_force_option(parser)
    parser.set_defaults(handler=run, flag_names=FLAG_NAMES)


def summary_lines(result: PlanResult) -> list[str]:
    """Human-readable lines describing a plan result."""
    status = "solved" if result.solved else "no solution"
    lines = [f"{result.scenario} / {result.planner}: {status} in {result.total_time_s:.3f} s"]
    if result.solved:
        lines += [
            f"  first solution   {result.time_to_first_solution_s:.3f} s (cost {result.first_solution_cost:.3f})",
            f"  length           {result.length:.3f} (raw {result.raw_length:.3f})",
            f"  min clearance    {result.min_clearance:.4f}",
            f"  waypoints        {len(result.path)}",
        ]
    lines += [
        f"  roadmap          {result.roadmap_vertices} vertices, {result.roadmap_edges} edges",
        f"  checks           {result.state_checks} states, {result.edge_checks} edges, {result.sampled_states} batch-sampled",
    ]
    return lines


def run(args: argparse.Namespace) -> int:
    require_affordable([Cost("--time", f"a {args.time:g} s planning budget", 0.0, float(args.time))], args.force)
    scenario = resolve_scenario(args.scenario)
    viewing = args.view is not None or args.serve
    options = PlanOptions(motion_check=args.motion, resolution=args.resolution, record_graph=viewing)
    result = plan(scenario, args.planner, time_limit=args.time, seed=args.seed, shortcut=args.shortcut, options=options)
    if args.json:
        record = result.to_json()
        print(json.dumps({key: record[key] for key in JSON_KEYS}))
    else:
        print("\n".join(summary_lines(result)))
    if viewing:
        show(args, kind_of(scenario).plan_scene(scenario, result.path, result.graph, f"motionlab plan: {result.scenario} / {result.planner}"))
    return 0 if result.solved else 1


def show(args: argparse.Namespace, viewer: Viewer) -> None:
    """Write ``--view``, then serve with ``--serve``; a server that cannot start still leaves a page."""
    out = sys.stderr if args.json else sys.stdout
    if args.view is not None:
        print(f"viewer page: {viewer.save_html(args.view)}", file=out)
    if not args.serve:
        return
    try:
        server = LiveServer(viewer, port=args.port).start()
    except (LiveServerError, OSError) as error:
        page = viewer.save_html(args.view if args.view is not None else Path("motionlab_view.html"))
        print(f"live viewer could not start ({error}); open the static page instead: {page}", file=out)
        return
    with server:
        try:  # the announcement is inside: a Ctrl-C or SIGTERM right after it still ends here
            print(f"live viewer: {server.url}  (Ctrl-C to stop)", file=out, flush=True)
            server.wait()
        except KeyboardInterrupt:
            print("live viewer stopped", file=out)
