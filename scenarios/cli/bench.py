"""``motionlab bench``: compare planners over scenarios and seeds, or run the N-disk scaling study.

Writes into ``--out`` (default ``./motionlab-out/bench/``): results.csv and
results.jsonl (one row per run; a rerun resumes), OMPL benchmark logs under
logs/, the Planner Arena database benchmark.db, PNG plots, best-path viewer
pages and report.md, all of them over every run in the directory. One process
writes a directory at a time (``--wait`` queues behind the current one).
Prints the summary table and the paths of the report, the result rows, the database and the logs.
"""

from __future__ import annotations

import argparse
import math
import os
import shlex
import sys
from contextlib import closing
from dataclasses import dataclass, fields
from pathlib import Path
from typing import TYPE_CHECKING

from motionlab.geometry.budget import require_affordable
from motionlab.geometry.errors import InputError
from motionlab.planning.ompl.planners import PLANNERS
from motionlab.scenarios.cli.force import add_force_option
from motionlab.scenarios.cli.conventions import FOUND, add_out_option, command_parser, created, files_directory, progress_enabled, report_written, stage

if TYPE_CHECKING:
    from motionlab.scenarios.benchmark.executors import Backend
    from motionlab.scenarios.benchmark.scaling import ScalingOptions

# The help texts name these library values without importing their (heavy) modules;
# tests/scenarios/cli/test_conventions.py checks that they match.
HELP_DEFAULT_PLANNERS = "prm rrt prmstar+shortcut lazyprmstar"
HELP_SHORTCUT_SUFFIX = "+shortcut"
HELP_LOCAL_CLUSTER = "local"
HELP_MAX_DISKS = 12
HELP_KLAMPT_PLANNERS = "klampt:prm, klampt:rrt, klampt:lazyprm*, klampt:lazyrrg*"


FLAG_NAMES = {
    "planner": "--planners", "scenario": "--scenarios", "scenarios": "--scenarios", "time_limit": "--time", "out": "--out",
    "seeds": "--seeds", "jobs": "--jobs", "max_disks": "--max-disks",
}
"""Library parameter names in error messages -> this command's flags (``motionlab.scenarios.flag_names``)."""


@dataclass(frozen=True)
class Sweep:
    """What to run: scenario names or files, planner configuration names, seeds per configuration, budget (s)."""

    scenarios: tuple[str, ...]
    planners: tuple[str, ...]
    seeds: int
    time: float


def demo_sweep() -> Sweep:
    """What ``--demo`` runs: every built-in scenario, the default planners, 10 seeds, 2 s."""
    from motionlab.scenarios.benchmark.runs import DEFAULT_CONFIGS
    from motionlab.scenarios.disks.builtin import BUILDERS

    return Sweep(tuple(BUILDERS), DEFAULT_CONFIGS, 10, 2.0)


def register(subparsers: argparse._SubParsersAction, summary: str) -> None:
    """Add the ``bench`` sub-command."""
    parser = command_parser(subparsers, "bench", help=summary, description=summary)
    parser.add_argument("--scenarios", nargs="+", metavar="NAME_OR_FILE", help="built-in names or TOML files (default: all built-ins)")
    parser.add_argument(
        "--planners",
        nargs="+",
        metavar="CONFIG",
        help=(
            f"planner configs: a name ({', '.join(PLANNERS)}), an OMPL geometric planner class (RRTstar) or a Klampt "
            f"planner ({HELP_KLAMPT_PLANNERS}), each optionally with parameters "
            f"[NAME=VALUE,...] and {HELP_SHORTCUT_SUFFIX}, e.g. 'rrtconnect[range=0.3]+shortcut' (default: {HELP_DEFAULT_PLANNERS})"
        ),
    )
    parser.add_argument("--seeds", type=int, metavar="N", help="runs per planner and scenario, seeds 1..N (default 10)")
    parser.add_argument("--time", type=float, metavar="S", help="time budget per run in seconds (default 2)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, metavar="J", help="worker processes (default: CPU count)")
    parser.add_argument(
        "--dask",
        metavar="ADDRESS",
        help=f"run on a Dask scheduler at ADDRESS, or '{HELP_LOCAL_CLUSTER}' for a loopback LocalCluster (needs motionlab[dask])",
    )
    parser.add_argument("--dask-dashboard", action="store_true", help="with --dask local: serve Dask's dashboard on 127.0.0.1 (default: none)")
    add_out_option(parser, "bench", "the results, logs, database, plots, pages and report.md", by_default=True, has_json=False)
    parser.add_argument("--wait", action="store_true", help="if another motionlab bench is writing --out, wait for it instead of failing")
    parser.add_argument("--demo", action="store_true", help="the short demo: all built-ins, default planners, 10 seeds, 2 s")
    parser.add_argument("--scaling", action="store_true", help="N-disk scaling study (N = 2, 3, ... until success collapses)")
    parser.add_argument("--max-disks", type=int, default=None, metavar="N", help=f"largest N of --scaling (default {HELP_MAX_DISKS})")
    add_force_option(parser)
    parser.set_defaults(handler=run, flag_names=FLAG_NAMES)


def _sweep(args: argparse.Namespace) -> Sweep:
    chosen = {field.name: getattr(args, field.name) for field in fields(Sweep)}
    demo = demo_sweep()
    if args.demo:
        given = [f"--{name}" for name, value in chosen.items() if value is not None]
        if given or args.scaling:
            raise InputError(f"--demo: fixes scenarios, planners, seeds and time; drop {', '.join(given) or '--scaling'}")
        return demo
    defaults = {field.name: getattr(demo, field.name) for field in fields(Sweep)}
    values = {name: defaults[name] if value is None else value for name, value in chosen.items()}
    return Sweep(tuple(values["scenarios"]), tuple(values["planners"]), int(values["seeds"]), float(values["time"]))


def _command(args: argparse.Namespace, sweep: Sweep, out: Path, scaling: ScalingOptions | None) -> str:
    """The equivalent explicit command line, for the report."""
    words = ["motionlab", "bench"]
    words += ["--scaling", "--max-disks", str(scaling.max_disks)] if scaling is not None else ["--scenarios", *sweep.scenarios]
    words += ["--planners", *sweep.planners, "--seeds", str(sweep.seeds), "--time", f"{sweep.time:g}"]
    words += ["--dask", args.dask] if args.dask else ["--jobs", str(args.jobs)]
    return shlex.join([*words, "--out", str(out)])


def _backend(args: argparse.Namespace, runs: int) -> Backend:
    """The back end of ``--jobs`` (capped at ``runs``) or ``--dask``; says where a requested Dask dashboard is.

    ``-q`` also keeps Dask's logs to errors.
    """
    from motionlab.scenarios.benchmark.executors import capped_jobs, make_backend

    backend = make_backend(capped_jobs(args.jobs, runs), args.dask, quiet=args.quiet, dashboard=args.dask_dashboard)
    if backend.dashboard_link is not None:
        print(f"Dask dashboard: {backend.dashboard_link}", file=sys.stderr, flush=True)
    return backend


def _scaling_options(max_disks: int | None) -> ScalingOptions:
    """The scaling study's options, with ``--max-disks`` when given."""
    from motionlab.scenarios.benchmark.scaling import ScalingOptions

    return ScalingOptions() if max_disks is None else ScalingOptions(max_disks=max_disks)


def run(args: argparse.Namespace) -> int:
    """Check everything, then run the sweep or the scaling study and write the outputs."""
    from motionlab.scenarios.benchmark.runs import build_runs, parse_config, require_comparable_results, sweep_cost, validate_sweep
    from motionlab.scenarios.disks.builtin import INFEASIBLE
    from motionlab.scenarios.problems.catalog import resolve_scenario

    sweep = _sweep(args)
    configs = [parse_config(name) for name in sweep.planners]
    seeds, time_limit = sweep.seeds, sweep.time
    validate_sweep(seeds, time_limit)
    if args.scaling and args.scenarios is not None:
        raise InputError("--scaling: generates its own random problems; drop --scenarios")
    options = _scaling_options(args.max_disks) if args.scaling else None
    if options is not None:
        sizes = (seeds, len(configs), options.max_disks - options.first_disks + 1)
        what = f"{sizes[0]:,} seeds x {sizes[1]} planners x {sizes[2]} disk counts"
    else:
        sizes = (seeds, len(configs), len(sweep.scenarios))
        what = f"{sizes[0]:,} seeds x {sizes[1]} planners x {sizes[2]} scenarios"
    count_field = "max_disks" if options is not None and sizes[2] > seeds else "seeds"
    require_affordable([sweep_cost(math.prod(sizes), time_limit, what, count_field)], args.force)
    scenarios = [] if args.scaling else [resolve_scenario(name) for name in sweep.scenarios]
    # After the scenario files are read, so that a bad one is named at once: the runners load OMPL and the
    # kernels, and the outputs matplotlib and meshcat (about 3 s together).
    from motionlab.scenarios.benchmark.executors import check_dask_address, validate_dashboard, validate_jobs

    validate_jobs(args.jobs)
    validate_dashboard(args.dask, args.dask_dashboard)
    check_dask_address(args.dask)  # before --out is created: an unreachable scheduler leaves nothing behind
    from motionlab.scenarios.benchmark.directory_lock import locked_directory
    from motionlab.scenarios.benchmark.outputs import SCALING_PLOT_NAME, bench_file_names, write_outputs
    from motionlab.scenarios.benchmark.plots import scaling_plots
    from motionlab.scenarios.benchmark.report import ReportInputs, console_table
    from motionlab.scenarios.benchmark.scaling import run_scaling, scaling_section
    from motionlab.scenarios.benchmark.store import ResultStore
    from motionlab.scenarios.benchmark.sweep import run_sweep

    out = files_directory(args, bench_file_names([scenario.name for scenario in scenarios], scaling=options is not None))
    show_progress = progress_enabled(args)  # run_sweep draws its own bar, with the running runs
    with locked_directory(created(out), wait=args.wait, option="--out", wait_option="--wait"):
        store = ResultStore(out)
        if options is not None:
            with stage(args, "scaling study"), closing(_backend(args, seeds * len(configs))) as backend:  # jobs capped at the runs of one N
                result = run_scaling(configs, seeds, time_limit, store, backend, options, show_progress=show_progress)
            plot = scaling_plots(result.summaries, result.disk_counts, out / SCALING_PLOT_NAME)
            extra: tuple[str, ...] = (scaling_section(result, plot.name),)
            scaling_files = {"scaling": plot}
        else:
            specs = build_runs(scenarios, configs, seeds, time_limit)
            require_comparable_results(specs, store.records.values())
            todo = sum(spec.key not in store.records for spec in specs)
            with stage(args, f"{todo} runs"), closing(_backend(args, todo)) as backend:
                run_sweep(specs, store, backend, show_progress=show_progress)
            extra, scaling_files = (), {}
        inputs = ReportInputs(command=_command(args, sweep, out, options), infeasible=INFEASIBLE, extra_sections=extra)
        with stage(args, "report, database, plots and pages"):
            written, summaries = write_outputs(list(store.records.values()), out, inputs)
    print(console_table(summaries))
    # the report first, then the result rows, then the rest of what write_outputs wrote (the report's key again, in place)
    report_written(args, {"report": written["report"], "results": store.csv_path, "rows": store.jsonl_path, **written, **scaling_files})
    return FOUND
