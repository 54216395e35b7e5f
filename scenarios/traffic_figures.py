"""README pictures of the traffic broadphase: ``python -m motionlab.scenarios.traffic_figures DIR``.

Writes ``DIR/traffic_highway.png`` (the highway stretch at the step with the
most collisions, and colliding pairs per step) and ``DIR/traffic_grid.png``
(the spatial grid at three spacings: the default d = 2R, d = 4 m, and
d < r*sqrt(2)), from 300 vehicles over 400 steps with seed 1.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from motionlab.scenarios.traffic import simulate_traffic
from motionlab.scenarios.traffic_render import save_grid_png, save_traffic_png


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path, help="directory for the PNG files (must exist)")
    args = parser.parse_args()
    if not args.out.is_dir():
        parser.error(f"{args.out} is not a directory")
    run = simulate_traffic(300, 400, seed=1, methods=("grid", "fcl", "all_pairs"))
    print(save_traffic_png(run, args.out / "traffic_highway.png"))
    fine = 0.99 * run.grid.inradius * math.sqrt(2.0)
    print(save_grid_png(run, args.out / "traffic_grid.png", spacings=(None, 4.0, fine)))


if __name__ == "__main__":
    main()
