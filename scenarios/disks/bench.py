"""Benchmark: exact compiled edge checks against a per-state python-fcl callback with discrete edges.

For each planner on ``narrow_passage`` and ``big_circle`` it runs the same
seeds twice, each run in a fresh process (OMPL seeds once per process):

(a) ``exact``: compiled per-state and exact per-edge checks (the default);
(b) ``fcl+discrete``: a per-state python-fcl callback, with OMPL's discrete
    motion validator checking states every ``--resolution`` along each edge.

Every run stops at its first solution or after ``--time`` seconds. It prints
the success rate and the median time to first solution of each, and their
ratio. Usage::

    python -m motionlab.scenarios.disks.bench [--seeds 10] [--time 5] [--jobs 2]
"""

from __future__ import annotations

import argparse
import math
import multiprocessing
import statistics
import sys
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

from tqdm import tqdm

from motionlab.planning.ompl.options import PlanOptions
from motionlab.scenarios.problems.plan import plan
from motionlab.scenarios.disks.builtin import builtin_scenario

SCENARIOS = ("narrow_passage", "big_circle")
PLANNERS = ("prm", "rrt", "rrtconnect", "prmstar", "lazyprmstar")
MODES = ("exact", "fcl+discrete")


@dataclass(frozen=True)
class Run:
    scenario: str
    planner: str
    mode: str
    seed: int
    time_limit: float
    resolution: float


def _one_run(run: Run) -> tuple[Run, bool, float, bool]:
    if run.mode == "exact":
        options = PlanOptions(stop_at_first_solution=True)
    else:
        options = PlanOptions(stop_at_first_solution=True, state_checker="fcl", motion_check="discrete", resolution=run.resolution)
    result = plan(builtin_scenario(run.scenario), run.planner, run.time_limit, seed=run.seed, options=options)
    return run, result.solved, result.time_to_first_solution_s, result.verified


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--time", type=float, default=5.0, help="budget per run (s)")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--resolution", type=float, default=0.01, help="discrete edge step per disk (workspace units)")
    parser.add_argument("--planners", nargs="+", default=list(PLANNERS))
    args = parser.parse_args(argv)
    runs = [
        Run(scenario, planner, mode, seed, args.time, args.resolution)
        for scenario in SCENARIOS
        for planner in args.planners
        for mode in MODES
        for seed in range(1, args.seeds + 1)
    ]
    outcomes: dict[tuple[str, str, str], list[tuple[bool, float]]] = {}
    clipping: dict[str, int] = {mode: 0 for mode in MODES}
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(args.jobs, mp_context=context, max_tasks_per_child=1) as pool, tqdm(
        total=len(runs), desc="runs", unit="run", disable=not sys.stderr.isatty(), file=sys.stderr
    ) as progress:
        for run, solved, first, verified in pool.map(_one_run, runs):
            outcomes.setdefault((run.scenario, run.planner, run.mode), []).append((solved, first))
            clipping[run.mode] += solved and not verified
            progress.update()

    def describe(key: tuple[str, str, str]) -> tuple[str, float]:
        results = outcomes[key]
        times = [t for ok, t in results if ok]
        median = statistics.median(times) if times else float("nan")
        median_text = f"{median:8.3f}" if times else f"{'-':>8}"
        return f"{sum(ok for ok, _ in results):>2}/{len(results)}  {median_text}", median

    print(f"{'scenario':<15} {'planner':<12} {'exact: solved  median s':>24} {'fcl+discrete: solved  median s':>31} {'speed-up':>9}")
    for scenario in SCENARIOS:
        for planner in args.planners:
            exact_text, exact_median = describe((scenario, planner, "exact"))
            fcl_text, fcl_median = describe((scenario, planner, "fcl+discrete"))
            ratio = f"{fcl_median / exact_median:.1f}x" if exact_median > 0 and math.isfinite(fcl_median) else "-"  # "-": either solved none
            print(f"{scenario:<15} {planner:<12} {exact_text:>24} {fcl_text:>31} {ratio:>9}")
    for mode, count in clipping.items():
        print(f"{mode}: {count} solved paths clip an obstacle between checked states (exact re-check)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
