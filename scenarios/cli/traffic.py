"""``motionlab traffic``: simulate highway traffic, detect collisions each step, compare methods.

Writes ``traffic.png``, ``traffic_grid.png``, ``traffic.gif`` (unless ``--no-gif``) and a viewer page
``traffic.html`` (see ``conventions`` for where).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from motionlab.geometry.budget import require_affordable
from motionlab.geometry.validation import integer
from motionlab.scenarios.cli.conventions import (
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
    from motionlab.scenarios.traffic.simulation import TrafficRun

ALL_PAIRS_DEFAULT_LIMIT = 2000
"""Without --all-pairs/--no-all-pairs, all pairs runs only up to this many vehicles."""

FILE_NAMES = {"png": "traffic.png", "grid_png": "traffic_grid.png", "gif": "traffic.gif", "html": "traffic.html"}
"""What ``traffic`` writes into its output directory, by the kind ``report_written`` prints (the GIF unless ``--no-gif``)."""

FLAG_NAMES = {"seed": "--seed", "grid.spacing (d)": "--d", "n": "--n", "steps": "--steps"}
"""Library parameter names in error messages -> this command's flags (``motionlab.scenarios.flag_names``)."""


def register(subparsers: argparse._SubParsersAction, summary: str) -> None:
    """Add the ``traffic`` sub-command."""
    parser = command_parser(subparsers, "traffic", help=summary, description=summary)
    parser.add_argument("--n", type=int, required=True, metavar="N", help="number of vehicles")
    parser.add_argument("--steps", type=int, required=True, metavar="K", help="time steps of 0.1 s")
    parser.add_argument("--seed", type=int, default=None, metavar="S", help="seed of the traffic generator")
    parser.add_argument("--d", type=float, default=None, metavar="D", help="grid spacing in m (default 2R)")
    parser.add_argument(
        "--all-pairs",
        action=argparse.BooleanOptionalAction,
        default=None,
        help=f"also run the O(N^2) all-pairs check (default: only when N <= {ALL_PAIRS_DEFAULT_LIMIT})",
    )
    parser.add_argument("--fcl", action=argparse.BooleanOptionalAction, default=True, help="also run fcl's manager")
    add_out_option(parser, "traffic", ", ".join(FILE_NAMES.values()), by_default=True)
    parser.add_argument("--no-gif", action="store_true", help="skip the (slow) GIF animation")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    add_force_option(parser)
    parser.set_defaults(handler=run, flag_names=FLAG_NAMES)


def _write_outputs(args: argparse.Namespace, run_result: TrafficRun, out: Path) -> dict[str, Path]:
    from motionlab.scenarios.traffic.figures import save_grid_png, save_traffic_gif, save_traffic_png
    from motionlab.scenarios.traffic.scene import save_traffic_html

    with stage(args, "figures"):
        files = {
            "png": save_traffic_png(run_result, out / FILE_NAMES["png"]),
            "grid_png": save_grid_png(run_result, out / FILE_NAMES["grid_png"], spacings=(run_result.grid.spacing,)),
        }
    if not args.no_gif:
        with stage(args, "traffic GIF", unit="frame") as progress:
            files["gif"] = save_traffic_gif(run_result, out / FILE_NAMES["gif"], progress=progress)
    with stage(args, "viewer page"):
        files["html"] = save_traffic_html(run_result, out / FILE_NAMES["html"])
    return files


def run(args: argparse.Namespace) -> int:
    """Simulate, write the files, print the summary; exit 1 if the methods disagree."""
    from motionlab.scenarios.traffic.simulation import simulate_traffic, traffic_cost

    all_pairs = args.n <= ALL_PAIRS_DEFAULT_LIMIT if args.all_pairs is None else args.all_pairs
    methods = ["grid", *(["fcl"] if args.fcl else []), *(["all_pairs"] if all_pairs else [])]
    integer(args.n, "--n", 1, "a positive number of vehicles")
    integer(args.steps, "--steps", 1, "a positive number of steps")
    require_affordable(traffic_cost(args.n, args.steps, methods, args.d, fields=("--n", "--steps", "--d")), args.force)
    names = [name for kind, name in FILE_NAMES.items() if kind != "gif" or not args.no_gif]
    out = output_directory(args, wanted=not args.json, names=names)
    with stage(args, "traffic simulation") as progress:
        result = simulate_traffic(args.n, args.steps, seed=args.seed, spacing=args.d, methods=methods, progress=progress)
    files = {} if out is None else _write_outputs(args, result, created(out))
    record = {
        "n": args.n,
        "steps": args.steps,
        "pairs_per_step": result.pairs_per_step,
        "seconds": result.seconds,
        "agree": result.agree,
        "grid_spacing": result.grid.spacing,
        "cells_checked": result.grid.cells_checked,
        "files": {kind: str(path) for kind, path in files.items()},
    }
    if args.json:
        print_json(args, record)
    else:
        per_step = ", ".join(f"{m} {1000 * s / args.steps:.2f} ms" for m, s in result.seconds.items())
        print(f"{args.n} vehicles on {result.width / 1000:.2f} km x {result.height:.1f} m, {args.steps} steps")
        total, worst = sum(result.pairs_per_step), max(result.pairs_per_step)
        print(f"  colliding pairs  {total} in total, at most {worst} per step")
        print(f"  per step         {per_step}")
        print(f"  methods agree    {result.agree}")
        print(f"  grid             d = {result.grid.spacing:.4g} m, {result.grid.cells_checked:,} cells per vehicle")
    report_written(args, files)
    return exit_status(result.agree)
