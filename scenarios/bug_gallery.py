"""Write one PNG per built-in bug world with Bug A, Bug1 and Bug2 overlaid (the README pictures).

Run: ``python -m motionlab.scenarios.bug_gallery --out docs``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from motionlab.planning.bug import ALGORITHMS, run_bug
from motionlab.scenarios.bug_figures import save_bug_figure
from motionlab.scenarios.bug_worlds import WORLDS, builtin_world


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("docs"), help="directory for bug_<world>.png")
    args = parser.parse_args()
    for name in WORLDS:
        world = builtin_world(name)
        results = [run_bug(world, algorithm) for algorithm in ALGORITHMS]
        path = save_bug_figure(world, results, args.out / f"bug_{name}.png", f"{name}: Bug A, Bug1, Bug2")
        print(path, ", ".join(f"{r.algorithm} {r.status} {r.length:.1f}" for r in results))


if __name__ == "__main__":
    main()
