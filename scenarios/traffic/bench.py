"""Benchmark: spatial grid vs fcl's DynamicAABBTreeCollisionManager vs all pairs on highway traffic.

Run with ``python -m motionlab.scenarios.traffic.bench``. For N = 100, 1,000, 2,000,
5,000 and 20,000 vehicles at a realistic highway density (30 vehicles per km
per lane on 4 lanes, 15 % trucks, after a warm-up with lane changes) it
times, best of ``--repeats``:

- ``all_pairs``: every pair, circle prefilter, exact polygons (N <= 2,000 only);
- ``fcl``: fcl's manager from scratch: create and register the objects, set
  their transforms, update the tree and self-collide;
- ``fcl_reuse``: the same manager kept across steps (transforms, update,
  collide only);
- ``grid``: our spatial grid (sort-based hashing), same narrow phase as all pairs.

It checks that every method reports the same pair set and prints the ratios
against the targets: grid >= 10x faster than ``fcl`` at N = 5,000, and
grid time(20,000) / time(5,000) <= 5.
"""

from __future__ import annotations

import argparse

import numpy as np

from motionlab.geometry.broadphase import FclBroadphase, SpatialGrid, all_pairs_collisions, fcl_manager_collisions
from motionlab.scenarios.traffic.simulation import HighwayOptions, advance, initial_traffic, poses
from motionlab.scenarios.timing import best_time

SIZES = (100, 1_000, 2_000, 5_000, 20_000)
ALL_PAIRS_LIMIT = 2_000
WARM_UP_STEPS = 50


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="timed calls per method (best is kept)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    options = HighwayOptions()
    rows = []
    print(f"highway: {options.lanes} lanes x {options.lane_width} m, {options.density} vehicles/km/lane, "
          f"{options.truck_share:.0%} trucks, warm-up {WARM_UP_STEPS} steps; best of {args.repeats}")
    header = (
        f"{'N':>7} {'km':>6} {'pairs':>6} {'all_pairs ms':>13} {'fcl ms':>9} {'fcl_reuse ms':>13} "
        f"{'grid ms':>8} {'fcl/grid':>9} {'reuse/grid':>11} agree"
    )
    print(header)
    for n in SIZES:
        rng = np.random.default_rng(args.seed)
        fleet, state, width = initial_traffic(n, options, rng)
        for _ in range(WARM_UP_STEPS):
            state = advance(state, fleet, width, options, rng)
        current = poses(state, options)
        grid = SpatialGrid.for_fleet(fleet)
        manager = FclBroadphase(fleet)
        timings = {
            "grid": best_time(lambda: grid.collisions(fleet, current), args.repeats),
            "fcl": best_time(lambda: fcl_manager_collisions(fleet, current), max(1, args.repeats // 2)),
            "fcl_reuse": best_time(lambda: manager.collisions(current), args.repeats),
        }
        if n <= ALL_PAIRS_LIMIT:
            timings["all_pairs"] = best_time(lambda: all_pairs_collisions(fleet, current), max(1, args.repeats // 2))
        reference = timings["grid"][1].as_set()
        agree = all(result.as_set() == reference for _, result in timings.values())
        ms = {method: 1000 * seconds for method, (seconds, _) in timings.items()}
        rows.append((n, ms))
        all_pairs_ms = f"{ms['all_pairs']:.2f}" if "all_pairs" in ms else "-"
        print(
            f"{n:>7} {width / 1000:>6.1f} {len(reference):>6} {all_pairs_ms:>13} {ms['fcl']:>9.2f} "
            f"{ms['fcl_reuse']:>13.2f} {ms['grid']:>8.2f} {ms['fcl'] / ms['grid']:>8.1f}x "
            f"{ms['fcl_reuse'] / ms['grid']:>10.1f}x {agree}"
        )
    by_n = dict(rows)
    speedup = by_n[5_000]["fcl"] / by_n[5_000]["grid"]
    growth = by_n[20_000]["grid"] / by_n[5_000]["grid"]
    print(f"grid vs fcl's manager (register + update + collide) at N = 5,000: {speedup:.1f}x (target >= 10x)")
    reuse = by_n[5_000]["fcl_reuse"] / by_n[5_000]["grid"]
    print(f"grid vs a reused fcl manager (update + collide) at N = 5,000: {reuse:.1f}x")
    print(f"grid time(20,000) / time(5,000): {growth:.2f} (target <= 5)")
    print(f"all pairs vs grid at N = 1,000: {by_n[1_000]['all_pairs'] / by_n[1_000]['grid']:.1f}x")


if __name__ == "__main__":
    main()
