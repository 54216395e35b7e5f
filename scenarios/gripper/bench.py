"""Benchmark: the chain-structured C-space grid against a per-configuration python-fcl loop.

Run ``python -m motionlab.scenarios.gripper.bench [--env FILE] [--res 100] [--sample 20000] [--repeats 3]``.
The grid is timed on the full grid (best of ``repeats``); the fcl loop
(``motionlab.planning.gripper.fcl_oracle.FclGripperChecker.is_free``, one configuration per
Python call, stopping at the first collision) is timed on ``sample`` grid
points drawn at random, and its answers are checked against the grid.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from motionlab.planning.gripper.grid import cspace_grid
from motionlab.planning.gripper.fcl_oracle import FclGripperChecker
from motionlab.scenarios.gripper.env import DATA_DIR, load_gripper_env


def main(argv: Sequence[str] | None = None) -> int:
    """Run the benchmark and print configurations per second for both methods and their ratio."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", type=Path, default=DATA_DIR / "gripper_cluttered.env")
    parser.add_argument("--res", type=int, default=100, help="grid points per axis")
    parser.add_argument("--sample", type=int, default=20_000, help="grid points timed with the fcl loop")
    parser.add_argument("--repeats", type=int, default=3, help="grid runs; the best is reported")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    env = load_gripper_env(args.env)
    resolution = (args.res,) * 3

    grids = [cspace_grid(env, resolution) for _ in range(max(1, args.repeats))]
    grid = min(grids, key=lambda g: g.seconds)
    cells = np.random.default_rng(args.seed).integers(0, args.res, (args.sample, 3))
    configs = 2.0 * math.pi * cells / args.res
    checker = FclGripperChecker(env)
    started = time.perf_counter()
    loop_free = np.array([checker.is_free(q) for q in configs])
    loop_seconds = time.perf_counter() - started
    disagreements = int(np.count_nonzero(loop_free != grid.free[tuple(cells.T)]))

    loop_rate = len(configs) / loop_seconds
    print(f"environment      {env.name} ({len(env.obstacles)} obstacle boxes), self-collision on")
    print(f"grid             {args.res}^3 = {grid.free.size:,} configurations, free fraction {grid.free_fraction:.4f}")
    print(f"chain grid       {grid.seconds:.3f} s   {grid.configs_per_s:,.0f} configs/s (best of {len(grids)})")
    print(f"fcl loop         {loop_seconds:.3f} s   {loop_rate:,.0f} configs/s ({len(configs):,} sampled grid points)")
    print(f"speed-up         {grid.configs_per_s / loop_rate:,.1f}x")
    print(f"disagreements    {disagreements} of {len(configs):,} sampled points")
    return 0 if disagreements == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
