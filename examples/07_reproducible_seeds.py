"""Seeds that mean the same in a loop as in a fresh shell: plan_isolated.

OMPL seeds its generators once per process, so plan() accepts one seeded call per process
and raises SeedError for any later one. plan_isolated(...) takes plan()'s arguments and runs
each call in a fresh worker process, so the same seed gives the same path every time.
"""

import sys

import numpy as np

from motionlab import SeedError, builtin_scenario, plan, plan_isolated


def main() -> int:
    scenario = builtin_scenario("narrow_passage")
    runs = [plan_isolated(scenario, "rrtconnect", time_limit=2.0, seed=seed) for seed in (1, 1, 2)]
    for seed, result in zip((1, 1, 2), runs):
        print(f"seed {seed}: solved: {result.solved}  length: {result.length:.4f}  waypoints: {len(result.path)}")
    same = runs[0].path.shape == runs[1].path.shape and np.array_equal(runs[0].path, runs[1].path)
    print(f"seed 1 twice gives the identical path: {same}")

    plan(scenario, "rrtconnect", time_limit=2.0, seed=1)  # in this process: the first seeded plan is fine
    try:
        plan(scenario, "rrtconnect", time_limit=2.0, seed=1)  # ... and a second one is refused, never silently different
        refused = False
    except SeedError as error:
        refused = True
        print(f"second seeded plan in one process: SeedError ({str(error)[:60]}...)")
    return 0 if all(r.solved for r in runs) and same and refused else 1


if __name__ == "__main__":  # required: plan_isolated's workers come from a multiprocessing fork server
    sys.exit(main())
