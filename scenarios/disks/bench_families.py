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
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from pathlib import Path

from motionlab.geometry.budget import require_affordable
from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import integer
from motionlab.scenarios.benchmark.api import run_specs
from motionlab.scenarios.benchmark.executors import validate_jobs
from motionlab.scenarios.benchmark.runs import FIRST_SEED, PlannerConfig, RunSpec, parse_config, sweep_cost, validate_sweep
from motionlab.scenarios.benchmark.stats import ConfigSummary
from motionlab.scenarios.disks.families import EVALUATION_SEEDS, FAMILIES, TUNING_SEEDS, family_scenario
from motionlab.scenarios.problems.json_format import scenario_to_json

SEED_RANGES = {"tuning": TUNING_SEEDS, "evaluation": EVALUATION_SEEDS}
PEER_PREFIX = "klampt:"
DEFAULT_FAMILIES = (
    "crossing-corridor", "crossing-circle", "crossing-doors", "crossing-open",
    "crossing-corridor-infeasible", "crossing-circle-infeasible", "crossing-doors-infeasible",
)
DEFAULT_PLANNERS = ("prm", "rrt", "rrtconnect", "prmstar", "lazyprmstar")


def family_runs(families: Sequence[str], seeds: Sequence[int], configs: Sequence[PlannerConfig], disks: int, time_limit: float) -> list[RunSpec]:
    """One run per (family problem, configuration), grouped under the family's name, problem-major."""
    problems = [(family, scenario_to_json(family_scenario(family, seed, disks))) for seed in seeds for family in families]
    return [RunSpec(family, text, config, FIRST_SEED, float(time_limit)) for family, text in problems for config in configs]


def _median_time(summary: ConfigSummary) -> float:
    return summary.time.median if summary.successes else math.inf


def comparison_table(summaries: Sequence[ConfigSummary]) -> str:
    """Per family: success and median first-solution time of every config, and best motionlab / best peer."""
    lines = ["| family | config | verified success | median time s |", "|---|---|---:|---:|"]
    ratios = ["", "| family | best motionlab | median s | best peer | median s | ratio |", "|---|---|---:|---|---:|---:|"]
    for family in dict.fromkeys(s.scenario for s in summaries):
        rows = [s for s in summaries if s.scenario == family]
        for s in rows:
            time = f"{s.time.median:.3g}" if s.successes else "-"
            lines.append(f"| {family} | {s.config} | {s.successes}/{s.runs} ({100 * s.success_rate:.0f}%) | {time} |")
        ours = [s for s in rows if not s.config.startswith(PEER_PREFIX) and s.successes]
        peers = [s for s in rows if s.config.startswith(PEER_PREFIX) and s.successes]
        if ours and peers:
            best, peer = min(ours, key=_median_time), min(peers, key=_median_time)
            ratio = best.time.median / peer.time.median
            ratios.append(f"| {family} | {best.config} | {best.time.median:.3g} | {peer.config} | {peer.time.median:.3g} | {ratio:.2f}x |")
    return "\n".join(lines + (ratios if len(ratios) > 3 else []))


def main(argv: Sequence[str] | None = None) -> int:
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
    args = parser.parse_args(argv)
    try:  # bad configs, budgets, disk counts and unplaceable seeds are refused before any run starts
        if args.first is not None:
            available = len(SEED_RANGES[args.seeds])
            integer(args.first, "--first", 1, "a positive whole number of seeds")
            if args.first > available:
                raise InputError(f"--first: expected at most {available} {args.seeds} seeds, got {args.first}")
        validate_jobs(args.jobs)
        seeds = list(SEED_RANGES[args.seeds])[: args.first]
        validate_sweep(len(seeds), args.time)
        configs = [parse_config(name) for name in args.planners]
        what = f"{len(seeds)} seeds x {len(args.families)} families x {len(configs)} planners"
        require_affordable([sweep_cost(len(seeds) * len(args.families) * len(configs), args.time, what)], args.force)
        specs = family_runs(args.families, seeds, configs, args.disks, args.time)
    except InputError as error:
        parser.error(str(error))
    args.out.mkdir(parents=True, exist_ok=True)
    command = "python -m motionlab.scenarios.disks.bench_families " + " ".join(argv if argv is not None else sys.argv[1:])
    infeasible = frozenset(f for f in args.families if FAMILIES[f].infeasible)
    _, summaries, report = run_specs(specs, args.out, args.jobs, show_progress=sys.stderr.isatty(), infeasible=infeasible, command=command)
    print(comparison_table(summaries))
    print(f"\nreport: {report}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
