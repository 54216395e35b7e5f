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

from motionlab.geometry.errors import InputError, PlanningError
from motionlab.geometry.shapes import Rectangle
from motionlab.planning.ompl.options import PlanOptions
from motionlab.planning.problem import Scenario
from motionlab.robots.disk_fleet import DiskFleet
from motionlab.scenarios.disks.families import TUNING_SEEDS, family_scenario
from motionlab.scenarios.problems.plan import plan

FAMILIES = ("crossing-corridor-infeasible", "crossing-circle-infeasible")
DEFAULT_CONFIGS = ("prm", "rrt", "rrtconnect", "prmstar", "lazyprmstar", "rrtconnect+shortcut", "RRTstar", "rrtconnect/discrete")
DEFAULT_BUDGETS = (0.2, 1.0)


def packed_grid(disks: int) -> Scenario:
    """``disks`` equal disks on a square grid in the unit square, each to go where the grid's reverse order puts it."""
    side = math.ceil(math.sqrt(disks))
    cells = np.arange(disks)
    centres = np.column_stack([(cells % side + 0.5) / side, (cells // side + 0.5) / side])
    fleet = DiskFleet(np.full(disks, 0.3 / side))
    return Scenario(f"packed-{disks}", Rectangle(0.0, 0.0, 1.0, 1.0), fleet, (), (), centres.ravel(), centres[::-1].ravel())


def overrun_s(config: str, scenario: Scenario, budget_s: float) -> float:
    """Seconds past ``budget_s`` that one plan of ``config`` (``NAME[+shortcut][/discrete]``) took, set-up excluded."""
    name, _, motion = config.partition("/")
    planner, shortcut = name.removesuffix("+shortcut"), name.endswith("+shortcut")
    if motion not in ("", "discrete"):
        raise InputError(f"--configs: expected NAME[+shortcut][/discrete], got {config!r}")
    options = PlanOptions(motion_check="discrete" if motion else "exact")
    start = time.perf_counter()
    result = plan(scenario, planner, time_limit=budget_s, shortcut=shortcut, options=options)
    wall = time.perf_counter() - start
    if result.solved:
        raise PlanningError(f"{config} reported {scenario.name}, which it was not meant to solve, solved")
    return wall - result.setup_s - budget_s


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configs", nargs="+", default=list(DEFAULT_CONFIGS), help="NAME[+shortcut][/discrete]")
    parser.add_argument("--budgets", nargs="+", type=float, default=list(DEFAULT_BUDGETS), help="time budgets (s)")
    parser.add_argument("--problems", type=int, default=3, help="problems per family (tuning seeds)")
    parser.add_argument("--packed", type=int, default=None, metavar="N", help="plan N packed disks instead of the families")
    args = parser.parse_args(argv)
    seeds = list(TUNING_SEEDS)[: args.problems]
    if args.packed is None:
        scenarios = [family_scenario(family, seed) for family in FAMILIES for seed in seeds]
    else:
        scenarios = [packed_grid(args.packed)] * args.problems
    print("| config | budget s | runs | median overrun ms | worst overrun ms |")
    print("|---|---:|---:|---:|---:|")
    for config in args.configs:
        for budget in args.budgets:
            overruns = [overrun_s(config, scenario, budget) for scenario in scenarios]
            print(f"| {config} | {budget:g} | {len(overruns)} | {1e3 * statistics.median(overruns):.1f} | {1e3 * max(overruns):.1f} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
