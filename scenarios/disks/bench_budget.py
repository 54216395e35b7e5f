"""How far past its time budget a plan runs, per planner, on problems that have no solution.

``python -m motionlab.scenarios.disks.bench_budget`` plans every
configuration on the infeasible crossing families (``crossing-corridor-
infeasible``, ``crossing-circle-infeasible``: the disks can never cross, so
every run spends its whole budget) and prints, per configuration and
budget, the median and the worst overrun: the wall-clock time of the
``plan`` call minus its set-up (``PlanResult.setup_s``, not charged to the
budget) minus the budget itself. The overrun holds everything after the
budget ends: the planner noticing its termination condition, then
collecting, simplifying and exactly verifying the path.

``--packed N`` plans N equal disks packed on a grid in the unit square
(radius 0.3 / ceil(sqrt N) cell widths) that must reverse their order instead:
with dozens of disks a free configuration is rare, free sampling is at its
most expensive, and no planner solves it within seconds.

The one call that cannot be interrupted is a single discrete edge check
(``--motion discrete``): OMPL walks all of an edge's states once it starts.
``solve`` refuses resolutions above ``MAX_STATES_PER_EDGE`` states per edge,
which bounds it; the ``discrete`` rows show what it costs at the default
resolution.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Sequence

import math

import numpy as np

from motionlab.geometry.budget import require_affordable
from motionlab.geometry.errors import InputError, PlanningError
from motionlab.geometry.shapes import Rectangle
from motionlab.geometry.validation import integer
from motionlab.planning.ompl.options import PlanOptions, validate_time_limit
from motionlab.planning.ompl.planners import planner_spec
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet
from motionlab.scenarios.benchmark.runs import sweep_cost
from motionlab.scenarios.disks.families import TUNING_SEEDS, family_scenario
from motionlab.scenarios.flag_names import naming_flags
from motionlab.scenarios.problems.plan import plan

FAMILIES = ("crossing-corridor-infeasible", "crossing-circle-infeasible")
DEFAULT_CONFIGS = ("prm", "rrt", "rrtconnect", "prmstar", "lazyprmstar", "rrtconnect+shortcut", "RRTstar", "rrtconnect/discrete")
DEFAULT_BUDGETS = (0.2, 1.0)
PROBE_BUDGET_S = 0.01
"""Budget of the one plan per configuration that checks, before the table starts, that OMPL can set it up."""
FLAG_NAMES = {"problems": "--problems", "time_limit": "--budgets"}
"""``sweep_cost``'s parameter names in its errors -> this script's flags."""


def packed_grid(disks: int) -> Scenario:
    """``disks`` equal disks on a square grid in the unit square, each to go where the grid's reverse order puts it."""
    side = math.ceil(math.sqrt(disks))
    cells = np.arange(disks)
    centres = np.column_stack([(cells % side + 0.5) / side, (cells // side + 0.5) / side])
    fleet = DiskFleet(np.full(disks, 0.3 / side))
    return Scenario(f"packed-{disks}", Rectangle(0.0, 0.0, 1.0, 1.0), fleet, (), (), centres.ravel(), centres[::-1].ravel())


def parsed_config(config: str) -> tuple[str, bool, PlanOptions]:
    """``NAME[+shortcut][/discrete]`` as (planner name, shortcut, options); ``InputError`` naming ``--configs`` otherwise."""
    name, _, motion = config.partition("/")
    planner, shortcut = name.removesuffix("+shortcut"), name.endswith("+shortcut")
    if motion not in ("", "discrete"):
        raise InputError(f"--configs: expected NAME[+shortcut][/discrete], got {config!r}")
    planner_spec(planner)  # an unknown name is refused before any plan runs
    return planner, shortcut, PlanOptions(motion_check="discrete" if motion else "exact")


def overrun_s(config: str, scenario: Scenario, budget_s: float) -> float:
    """Seconds past ``budget_s`` that one plan of ``config`` (``NAME[+shortcut][/discrete]``) took, set-up excluded."""
    planner, shortcut, options = parsed_config(config)
    start = time.perf_counter()
    result = plan(scenario, planner, time_limit=budget_s, shortcut=shortcut, options=options)
    wall = time.perf_counter() - start
    if result.solved:
        raise PlanningError(f"{config} reported {scenario.name}, which it was not meant to solve, solved")
    return wall - result.setup_s - budget_s


def _scenarios(args: argparse.Namespace) -> list[Scenario]:
    """The problems every configuration and budget runs on; every argument is checked first (``InputError``)."""
    if integer(args.problems, "--problems", 1, "a positive whole number of problems per family") > len(TUNING_SEEDS):
        raise InputError(f"--problems: expected at most {len(TUNING_SEEDS)} (the tuning seeds), got {args.problems}")
    for budget in args.budgets:
        validate_time_limit(budget, "--budgets")
    for config in args.configs:
        parsed_config(config)
    if args.packed is not None:
        integer(args.packed, "--packed", 1, "a positive whole number of disks")
        scenarios = [packed_grid(args.packed)] * args.problems
    else:
        scenarios = [family_scenario(family, seed) for family in FAMILIES for seed in list(TUNING_SEEDS)[: args.problems]]
    runs = len(scenarios) * len(args.configs) * len(args.budgets)
    require_affordable([sweep_cost(runs, max(args.budgets), "problems x configs x budgets", "problems")], args.force)
    return scenarios


def _require_set_up(configs: Sequence[str], scenario: Scenario) -> None:
    """Plan each configuration once for ``PROBE_BUDGET_S`` on ``scenario``: OMPL refuses some classes only when it sets
    them up (KPIECE1 without a projection), and that ``InputError`` should come before the table."""
    for config in configs:
        overrun_s(config, scenario, PROBE_BUDGET_S)


def main(argv: Sequence[str] | None = None) -> int:
    """Print the overrun table; exit status 0, or 2 for bad arguments or a configuration OMPL cannot plan with."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configs", nargs="+", default=list(DEFAULT_CONFIGS), help="NAME[+shortcut][/discrete]")
    parser.add_argument("--budgets", nargs="+", type=float, default=list(DEFAULT_BUDGETS), help="time budgets (s)")
    parser.add_argument("--problems", type=int, default=3, help="problems per family (tuning seeds)")
    parser.add_argument("--packed", type=int, default=None, metavar="N", help="plan N packed disks instead of the families")
    parser.add_argument("--force", action="store_true", help="run a sweep estimated at over an hour of one core")
    args = parser.parse_args(argv)
    try:
        scenarios = _scenarios(args)
        _require_set_up(args.configs, scenarios[0])
    except InputError as error:
        parser.error(naming_flags(str(error), FLAG_NAMES))
    print("| config | budget s | runs | median overrun ms | worst overrun ms |")
    print("|---|---:|---:|---:|---:|")
    for config in args.configs:
        for budget in args.budgets:
            overruns = [overrun_s(config, scenario, budget) for scenario in scenarios]
            print(f"| {config} | {budget:g} | {len(overruns)} | {1e3 * statistics.median(overruns):.1f} | {1e3 * max(overruns):.1f} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
