"""Planners on the course-style families: tuning on the tuning seeds, reporting on the evaluation seeds.

``python -m motionlab.scenarios.disks.bench_families --seeds evaluation --time 5 --out out/families``
runs every planner configuration on every problem of each family (one run
per problem, planner seed 1) through the ``motionlab bench`` machinery:
fresh warm workers, exact re-verification, resumable results, report.md
grouped by family, plots and the Planner Arena database. It then prints, per
family, each configuration's verified success rate and median time to the
first solution, and the ratio of motionlab's best median to the best peer's
(configurations named ``klampt:...``).

``--seeds tuning`` runs the tuning range instead (``families.TUNING_SEEDS``):
defaults are chosen there, never on the evaluation range.

Rows
----
Each row of results.csv and results.jsonl has the family as ``scenario``, the
name every summary groups by, and the problem it ran as ``problem``:
``FAMILY@SEED``, or ``FAMILY:N@SEED`` for N disks other than 4 (``family_name``),
the name ``motionlab bench --scenarios`` and ``motionlab plan --scenario``
rebuild it from. Its ``seed`` is the planner's seed.

Workers
-------
Every benchmark worker re-imports the module ``python -m`` ran, as
``__mp_main__``: ``multiprocessing`` does so in each forkserver child before
the child runs anything. So this module's top level imports only what the
workers' fork server has loaded already (``motionlab.scenarios.benchmark.preload``),
and ``main`` imports the sweep machinery (report, plots, viewer pages,
database: matplotlib, scipy, meshcat) when it runs the sweep.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from motionlab.geometry.budget import require_affordable
from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import integer
from motionlab.scenarios.benchmark.errors import RunsLost
from motionlab.scenarios.benchmark.executors import validate_jobs
from motionlab.scenarios.benchmark.runs import FIRST_SEED, PlannerConfig, RunSpec, parse_config, sweep_cost, validate_sweep
from motionlab.scenarios.disks.families import EVALUATION_SEEDS, FAMILIES, TUNING_SEEDS, family_scenario
from motionlab.scenarios.cli.conventions import RUNS_LOST  # the exit statuses every motionlab entry point shares
from motionlab.scenarios.flag_names import naming_flags
from motionlab.scenarios.problems.json_format import scenario_to_json

if TYPE_CHECKING:
    from motionlab.scenarios.benchmark.stats import ConfigSummary

SEED_RANGES = {"tuning": TUNING_SEEDS, "evaluation": EVALUATION_SEEDS}
PEER_PREFIX = "klampt:"
FLAG_NAMES = {"out": "--out", "time_limit": "--time", "seeds": "--seeds", "jobs": "--jobs", "families": "--families", "configs": "--planners"}
"""``run_specs``'s parameter names in its errors -> this script's flags."""
DEFAULT_FAMILIES = (
    "crossing-corridor", "crossing-circle", "crossing-doors", "crossing-open",
    "crossing-corridor-infeasible", "crossing-circle-infeasible", "crossing-doors-infeasible",
)
DEFAULT_PLANNERS = ("prm", "rrt", "rrtconnect", "prmstar", "lazyprmstar")


def family_runs(families: Sequence[str], seeds: Sequence[int], configs: Sequence[PlannerConfig], disks: int, time_limit: float) -> list[RunSpec]:
    """One run per (family problem, configuration), problem-major, with planner seed ``FIRST_SEED``.

    Each run is summarised under its family's name (``RunSpec.scenario``) and names its problem,
    ``family_name(family, seed, disks)`` (``RunSpec.problem``, recorded in every row).

    Parameters
    ----------
    families, seeds, disks
        Names from ``FAMILIES``, problem seeds (>= 0) and the number of disks of every problem.
    configs
        Planner configurations (``parse_config``).
    time_limit
        Budget of each run, seconds (> 0).

    Raises
    ------
    InputError
        Naming ``families`` or ``configs`` when none is given, ``seeds`` for no seeds, ``time_limit``
        for a budget that is not a positive number (``main`` names them by this script's flags), or the family, seed or disk count ``family_scenario``
        refuses (a seed whose disks do not fit).
    """
    for field, given in (("families", families), ("configs", configs)):
        if not given:
            raise InputError("expected at least one, got none", field=field)
    validate_sweep(len(seeds), time_limit)
    problems = [(family, scenario_to_json(family_scenario(family, seed, disks))) for seed in seeds for family in families]
    return [RunSpec(family, text, config, FIRST_SEED, float(time_limit)) for family, text in problems for config in configs]


def _median_time(summary: ConfigSummary) -> float:
    return summary.time.median if summary.successes else math.inf


def comparison_table(summaries: Sequence[ConfigSummary]) -> str:
    """Per family: success, invalid paths and overran runs (failures) and median first-solution time of every config, and best motionlab / best peer."""
    lines = ["| family | config | verified success | invalid paths | overran | median time s |", "|---|---|---:|---:|---:|---:|"]
    ratios = ["", "| family | best motionlab | median s | best peer | median s | ratio |", "|---|---|---:|---|---:|---:|"]
    for family in dict.fromkeys(s.scenario for s in summaries):
        rows = [s for s in summaries if s.scenario == family]
        for s in rows:
            time = f"{s.time.median:.3g}" if s.successes else "-"
            lines.append(f"| {family} | {s.config} | {s.successes}/{s.runs} ({100 * s.success_rate:.0f}%) | {s.invalid_paths} | {s.overran} | {time} |")
        ours = [s for s in rows if not s.config.startswith(PEER_PREFIX) and s.successes]
        peers = [s for s in rows if s.config.startswith(PEER_PREFIX) and s.successes]
        if ours and peers:
            best, peer = min(ours, key=_median_time), min(peers, key=_median_time)
            ratio = best.time.median / peer.time.median
            ratios.append(f"| {family} | {best.config} | {best.time.median:.3g} | {peer.config} | {peer.time.median:.3g} | {ratio:.2f}x |")
    return "\n".join(lines + (ratios if len(ratios) > 3 else []))


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", choices=sorted(SEED_RANGES), default="evaluation", help="seed range (default: evaluation)")
    parser.add_argument("--first", type=int, default=None, help="only the first K seeds of the range")
    parser.add_argument("--families", nargs="+", default=list(DEFAULT_FAMILIES), choices=sorted(FAMILIES))
    parser.add_argument("--planners", nargs="+", default=list(DEFAULT_PLANNERS), help="planner configs, e.g. rrtconnect[range=0.6] klampt:prm")
    parser.add_argument("--disks", type=int, default=4)
    parser.add_argument("--time", type=float, default=5.0, help="budget per run (s)")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("out/families"))
    parser.add_argument("--force", action="store_true", help="run a sweep estimated at over an hour of one core")
    return parser


def _seeds(seed_range: str, first: int | None) -> list[int]:
    """The problem seeds of ``seed_range`` (a key of ``SEED_RANGES``), only its first ``first`` if given."""
    seeds = list(SEED_RANGES[seed_range])
    if first is not None:
        integer(first, "--first", 1, "a positive whole number of seeds")
        if first > len(seeds):
            raise InputError(f"--first: expected at most {len(seeds)} {seed_range} seeds, got {first}")
    return seeds[:first]


def _sweep(args: argparse.Namespace) -> list[RunSpec]:
    """The runs the parsed arguments ask for; bad configs, budgets, disk counts and unplaceable seeds raise ``InputError``."""
    seeds = _seeds(args.seeds, args.first)
    validate_jobs(args.jobs)
    validate_sweep(len(seeds), args.time)
    configs = [parse_config(name) for name in args.planners]
    what = f"{len(seeds)} seeds x {len(args.families)} families x {len(configs)} planners"
    require_affordable([sweep_cost(len(seeds) * len(args.families) * len(configs), args.time, what)], args.force)
    return family_runs(args.families, seeds, configs, args.disks, args.time)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the sweep the arguments ask for into ``--out``, print the per-family table; exit status 0, 2 for bad input, or 4
    (``RUNS_LOST``) when a planning process died mid-run (the finished runs are stored; rerunning resumes)."""
    parser = _parser()
    args = parser.parse_args(argv)
    try:  # every argument is checked before any run starts
        specs = _sweep(args)
    except InputError as error:
        parser.error(naming_flags(str(error), FLAG_NAMES))
    from motionlab.scenarios.benchmark.api import run_specs  # here, not at the top: see "Workers" in the module notes

    args.out.mkdir(parents=True, exist_ok=True)
    command = "python -m motionlab.scenarios.disks.bench_families " + " ".join(argv if argv is not None else sys.argv[1:])
    infeasible = frozenset(f for f in args.families if FAMILIES[f].infeasible)
    try:  # results in --out that these runs would be pooled with wrongly, or another writer of --out
        _, summaries, report = run_specs(specs, args.out, args.jobs, show_progress=sys.stderr.isatty(), infeasible=infeasible, command=command)
    except InputError as error:  # run_specs names its parameters (out, time_limit); this script's user typed flags
        parser.error(naming_flags(str(error), FLAG_NAMES))
    except RunsLost as error:  # a planning process killed (out of memory): not bad input; a rerun resumes
        print(f"{parser.prog}: error: {error}", file=sys.stderr)
        return RUNS_LOST
    print(comparison_table(summaries))
    print(f"\nreport: {report}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
