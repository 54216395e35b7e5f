"""``motionlab ddrive``: plan a differential drive through a room, on the SE(2) lattice or with OMPL, and
turn the path into wheel commands."""

from __future__ import annotations

import argparse
import json
import logging
import math
import webbrowser
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from motionlab.geometry.budget import Cost, require_affordable
from motionlab.geometry.errors import InputError
from motionlab.planning.ompl.planners import PLANNERS, planner_spec
from motionlab.scenarios.cli.conventions import (
    add_out_option,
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
    import numpy as np

    from motionlab.geometry.types import ProgressCallback
    from motionlab.planning.cobstacles.diff_drive import SE2CObstacles
    from motionlab.planning.lattice.search import LatticeOptions
    from motionlab.planning.problem import Scenario
    from motionlab.robots.diff_drive import Command, DiffDrive

JSON_KEYS = ("status", "goal_error", "note", "path", "commands", "final_pose", "commands_free", "length", "vertex_checks", "edge_checks", "seconds")
CLOUD_RESOLUTION = (0.1, 0.1, math.pi / 12)
"""Finest C-obstacle grid of the viewer page and figure (workspace units, workspace units, rad); a room too large
for it within ``PICTURE_WORK_S`` gets coarser square cells (``picture_resolution``)."""

logger = logging.getLogger("motionlab.ddrive")

FILE_NAMES = {"result": "result.json", "cobstacles": "cobstacles.png", "path": "path.png", "page": "view.html"}
"""What ``ddrive`` writes into its output directory, by the kind ``report_written`` prints."""

FLAG_NAMES = {"time_limit": "--time", "seed": "--seed", "planner": "--planner", "wheel_speed": "--wheel-speed", "resolution": "--res", "headings": "--headings"}
"""Library parameter names in error messages -> this command's flags (``motionlab.scenarios.flag_names``)."""


@dataclass(frozen=True)
class DriveOutcome:
    """A planned path, its wheel commands and the planner's measurements; ``note`` says why it falls short."""

    status: str
    note: str
    path: np.ndarray
    commands: tuple[Command, ...]
    length: float
    vertex_checks: int
    edge_checks: int
    seconds: float


def register(subparsers: argparse._SubParsersAction, summary: str) -> None:
    """Add the ``ddrive`` sub-command."""
    parser = command_parser(
        subparsers,
        "ddrive",
        help=summary,
        description="Plan the differential-drive robot of a room file (default: the built-in kitchen) on an "
        "SE(2) lattice or with an OMPL planner, then convert the path into wheel commands (spin, drive, spin).",
    )
    parser.add_argument("--scenario", type=Path, default=None, metavar="FILE", help="room TOML file (default: the built-in room)")
    parser.add_argument("--res", type=float, default=0.1, help="lattice cell size (workspace units, default 0.1)")
    parser.add_argument("--headings", type=int, default=8, help="lattice headings, 4 or 8 (default 8)")
    parser.add_argument("--planner", default="grid", help=f"grid, or an OMPL planner: {', '.join(PLANNERS)} or an OMPL class such as RRTstar")
    parser.add_argument("--algorithm", choices=("astar", "dijkstra"), default="astar", help="grid search (default astar)")
    parser.add_argument(
        "--edge-check", choices=("sampled", "swept"), default="sampled", help="grid edge check (default sampled: 10 configurations)"
    )
    parser.add_argument("--time", type=float, default=5.0, metavar="S", help="OMPL time budget in seconds (default 5)")
    parser.add_argument("--seed", type=int, default=None, help="OMPL seed")
    parser.add_argument(
        "--wheel-speed", type=float, default=None, metavar="RAD_S", help="wheel speed of the commands (default: the robot's limit)"
    )
    add_out_option(parser, "ddrive", ", ".join(FILE_NAMES.values()), by_default=False)
    parser.add_argument("--view", action="store_true", help="open the viewer page in a web browser")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    add_force_option(parser)
    parser.set_defaults(handler=run, flag_names=FLAG_NAMES)


def _robot(scenario: Scenario) -> DiffDrive:
    """The scenario's robot: a differential drive, as ``load_ddrive_scenario`` makes it."""
    from motionlab.planning.problem import robot_of
    from motionlab.robots.diff_drive import DiffDrive

    return robot_of(scenario, DiffDrive)


def _lattice_options(args: argparse.Namespace) -> LatticeOptions:
    """``LatticeOptions`` from the flags."""
    from motionlab.planning.lattice.search import LatticeOptions

    return LatticeOptions(resolution=args.res, headings=args.headings, algorithm=args.algorithm, edge_check=args.edge_check)


def _picture_resolution(scenario: Scenario) -> tuple[float, float, float] | None:
    """The C-obstacle picture's grid steps (``picture_resolution`` from ``CLOUD_RESOLUTION``), or None to skip it."""
    from motionlab.planning.cobstacles.diff_drive import picture_resolution

    return picture_resolution(scenario.workspace, len(scenario.obstacles), len(_robot(scenario).footprint), CLOUD_RESOLUTION)


def _costs(scenario: Scenario, source: Path, args: argparse.Namespace) -> list[Cost]:
    """The estimated cost of planning (the lattice or the OMPL budget) and of the C-obstacle picture, which
    ``_picture_resolution`` keeps within ``PICTURE_WORK_S`` so that it never refuses the run."""
    from motionlab.planning.cobstacles.diff_drive import se2_cobstacles_cost
    from motionlab.planning.lattice.search import lattice_cost

    footprint = len(_robot(scenario).footprint)
    if args.planner == "grid":
        costs = [lattice_cost(scenario.workspace, _lattice_options(args), "--res", len(scenario.obstacles), footprint)]
    else:
        costs = [Cost("--time", f"a {args.time:g} s planning budget", 0.0, float(args.time))]
    resolution = _picture_resolution(scenario) if args.out is not None or args.view else None
    if resolution is not None:
        costs.append(se2_cobstacles_cost(scenario.workspace, len(scenario.obstacles), resolution, f"{source}: workspace", footprint))
    return costs


def _solve(scenario: Scenario, args: argparse.Namespace, progress: ProgressCallback) -> tuple[str, str, np.ndarray, float, int, int, float]:
    """Plan with the lattice (its progress drawn by ``progress``) or with OMPL."""
    from motionlab.planning.lattice.search import lattice_search
    from motionlab.scenarios.problems.plan import plan

    if args.planner == "grid":
        r = lattice_search(scenario, _lattice_options(args), progress)
        return r.status, r.note, r.path, r.cost, r.vertex_checks, r.edge_checks, r.seconds
    result = plan(scenario, args.planner, time_limit=args.time, seed=args.seed)
    seconds = result.total_time_s  # planning, as for the budget: set-up (kernels, OMPL) is not charged to it
    status = "solved" if result.solved else "unsolved"
    note = "" if result.solved else f"{args.planner} found no path within {args.time:g} s"
    return status, note, result.path, result.length, result.state_checks, result.edge_checks, seconds


def drive(scenario: Scenario, args: argparse.Namespace) -> DriveOutcome:
    """Plan and convert to wheel commands as the arguments say."""
    from motionlab.planning.lattice.wheel_commands import follow_plan

    with stage(args, f"plan ({args.planner})", unit="vertex") as progress:  # the lattice counts each vertex in 4 passes
        status, note, path, length, vertex_checks, edge_checks, seconds = _solve(scenario, args, progress)
    commands = follow_plan(path, _robot(scenario), args.wheel_speed).commands if len(path) else ()
    return DriveOutcome(status, note, path, commands, length, vertex_checks, edge_checks, seconds)


def _record(scenario: Scenario, outcome: DriveOutcome) -> dict[str, Any]:
    """The result's keys. ``goal_error`` is the distance from the simulated final pose to the goal position,
    ``commands_free`` whether the simulated commands sweep no obstacle, and ``status`` is ``"solved"`` only when
    the planner solved it, that error is at most ``GOAL_TOLERANCE`` and the commands are free (else
    ``"unverified"``)."""
    import numpy as np

    from motionlab.planning.lattice.connections import GOAL_TOLERANCE
    from motionlab.robots.diff_drive import wrap_angle

    from motionlab.planning.lattice.wheel_commands import commands_are_free
    from motionlab.scenarios.ddrive.room import room_cspace

    final = _robot(scenario).simulate(outcome.path[0], outcome.commands)[-1] if len(outcome.path) else None
    goal_error = None if final is None else float(np.hypot(*(final[:2] - scenario.goal[:2])))
    free = final is not None and commands_are_free(room_cspace(scenario), outcome.path[0], outcome.commands)
    status, note = outcome.status, outcome.note
    if status == "solved" and (goal_error is None or goal_error > GOAL_TOLERANCE):
        status, note = "unsolved", f"the wheel commands end {goal_error:.3g} from the goal position"
    elif status == "solved" and not free:
        status, note = "unverified", "the swept trajectory of the wheel commands meets an obstacle"
    if final is not None:
        final[2] = float(wrap_angle(final[2]))
    return {
        "status": status,
        "goal_error": goal_error,
        "note": note,
        "path": outcome.path.tolist(),
        "commands": [list(c) for c in outcome.commands],
        "final_pose": None if final is None else final.tolist(),
        "commands_free": free,
        "length": outcome.length if math.isfinite(outcome.length) else None,
        "vertex_checks": outcome.vertex_checks,
        "edge_checks": outcome.edge_checks,
        "seconds": outcome.seconds,
    }


def _picture_cobstacles(args: argparse.Namespace, scenario: Scenario) -> SE2CObstacles | None:
    """The C-obstacles of the figure and the viewer page on ``_picture_resolution``'s grid; None, with a warning, to skip them."""
    from motionlab.planning.cobstacles.diff_drive import MIN_PICTURE_CELLS, PICTURE_WORK_S, se2_cobstacles

    resolution = _picture_resolution(scenario)
    if resolution is None:
        logger.warning(
            "no C-obstacle picture (%s, the viewer's clouds): with %d obstacles and a %d-vertex footprint fewer than %d "
            "(x, y) cells fit its %g s budget", FILE_NAMES["cobstacles"], len(scenario.obstacles), len(_robot(scenario).footprint),
            MIN_PICTURE_CELLS, PICTURE_WORK_S,
        )
        return None
    with stage(args, "C-obstacles for the figures"):
        return se2_cobstacles(_robot(scenario), scenario.workspace, scenario.obstacles, scenario.obstacle_names, resolution)


def _write_outputs(
    args: argparse.Namespace, scenario: Scenario, outcome: DriveOutcome, record: dict[str, Any], directory: Path, title: str
) -> dict[str, Path]:
    import numpy as np

    from motionlab.scenarios.ddrive.figures import save_cobstacle_figure, save_path_figure
    from motionlab.scenarios.ddrive.scene import ddrive_scene

    cobstacles = _picture_cobstacles(args, scenario)
    files = {"result": directory / FILE_NAMES["result"]}
    files["result"].write_text(json.dumps(json_envelope(args, record)), encoding="utf-8")
    with stage(args, "figures and viewer page"):
        if cobstacles is not None:
            files["cobstacles"] = save_cobstacle_figure(cobstacles, directory / FILE_NAMES["cobstacles"])
        # Without a path (an OMPL planner that found none) the robot is drawn at its start, so the room still shows.
        drawn = outcome.path if len(outcome.path) else np.asarray(scenario.start, dtype=float)[None, :]
        files["path"] = save_path_figure(scenario, drawn, outcome.commands, directory / FILE_NAMES["path"], title)
        files["page"] = ddrive_scene(scenario, drawn, outcome.commands, cobstacles).save_html(directory / FILE_NAMES["page"])
    return files


def run(args: argparse.Namespace) -> int:
    """Plan, report, and write the files asked for; exit 1 unless solved."""
    from motionlab.planning.ompl.options import validate_time_limit

    validate_time_limit(args.time, "--time")  # also for the grid, whose JSON echoes it; before the work estimate
    if args.planner != "grid":
        try:
            planner_spec(args.planner)  # a registered name or an OMPL class such as RRTstar, as for `plan`
        except InputError:
            raise InputError(
                f"--planner: expected grid, one of {', '.join(PLANNERS)}, or an OMPL geometric planner class such as RRTstar; got {args.planner!r}"
            ) from None
    out = output_directory(args, wanted=args.view, names=FILE_NAMES.values())
    from motionlab.scenarios.ddrive.room import ROOM_FILE, load_ddrive_scenario

    source = ROOM_FILE if args.scenario is None else args.scenario
    scenario = load_ddrive_scenario(source)  # before the modules that load fcl and scipy, so a bad file is refused at once
    import numpy as np

    from motionlab.planning.lattice.wheel_commands import command_wheel_speed

    command_wheel_speed(_robot(scenario), args.wheel_speed)  # refused before planning, naming --wheel-speed
    require_affordable(_costs(scenario, source, args), args.force)
    outcome = drive(scenario, args)
    record = _record(scenario, outcome)
    if args.json:
        print_json(args, {key: record[key] for key in JSON_KEYS})
    else:
        print(f"{scenario.name} / {args.planner}: {record['status']} in {outcome.seconds:.3f} s")
        if record["note"]:
            print(f"  note            {record['note']}")
        if len(outcome.path):
            duration = sum(c[2] for c in outcome.commands)
            print(f"  path            {len(outcome.path)} poses, wheel travel {outcome.length:.3f}")
            print(f"  commands        {len(outcome.commands)} (spin / drive), {duration:.2f} s, swept trajectory free: {record['commands_free']}")
            print(f"  final pose      {np.array2string(np.array(record['final_pose']), precision=4)}")
            print(f"  goal error      {record['goal_error']:.3g} (distance to the goal position)")
        print(f"  checks          {outcome.vertex_checks} vertices/states, {outcome.edge_checks} edges")
    if out is not None:
        drawn = f"wheel travel {outcome.length:.3f}" if len(outcome.path) else "no path; the robot at its start"
        title = f"{scenario.name} / {args.planner}: {record['status']}, {drawn}"
        files = _write_outputs(args, scenario, outcome, record, created(out), title)
        report_written(args, files)
        if args.view:
            webbrowser.open(files["page"].resolve().as_uri())
    return exit_status(record["status"] == "solved")
