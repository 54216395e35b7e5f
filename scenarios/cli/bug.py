"""``motionlab bug``: run a bug algorithm on a ``.world`` file; write a PNG and a viewer page."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from motionlab.planning.bug import ALGORITHMS, run_bug
from motionlab.scenarios.bug.figures import save_bug_figure
from motionlab.scenarios.bug.scene import bug_scene
from motionlab.scenarios.bug.worlds import WORLDS, builtin_world, load_world
from motionlab.scenarios.cli.output_dir import output_directory
from motionlab.scenarios.cli.force import add_force_option


FLAG_NAMES = {"world": "--world", "algorithm": "--algorithm"}
"""Library parameter names in error messages -> this command's flags (``motionlab.scenarios.cli.flags``)."""


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("bug", help="run Bug A, Bug1 or Bug2 on a world file")
    parser.add_argument("--world", required=True, metavar="FILE_OR_NAME", help=f"a .world file or one of: {', '.join(WORLDS)}")
    parser.add_argument("--algorithm", required=True, choices=sorted(ALGORITHMS), help="which bug algorithm")
    parser.add_argument("--out", type=Path, default=Path("."), metavar="DIR", help="directory for bug_<world>_<algorithm>.png/.html (default .)")
    parser.add_argument("--json", action="store_true", help="print status, length and path as one JSON object")
    add_force_option(parser)
    parser.set_defaults(handler=run, flag_names=FLAG_NAMES)


def run(args: argparse.Namespace) -> int:
    source = Path(args.world)
    world = load_world(source, args.force) if source.suffix == ".world" or source.exists() else builtin_world(args.world)
    output_directory(args.out)
    result = run_bug(world, args.algorithm)
    stem = f"bug_{source.stem.removeprefix('bug_')}_{args.algorithm}"
    png = save_bug_figure(world, [result], args.out / f"{stem}.png", f"{source.stem}: {args.algorithm}")
    html = bug_scene(world, [result], f"motionlab bug: {source.stem} / {args.algorithm}").save_html(args.out / f"{stem}.html")
    if args.json:
        print(json.dumps({"status": result.status, "length": result.length, "path": result.path.tolist(),
                          "hits": result.hits, "cycle": None if result.cycle is None else result.cycle.tolist()}))
    else:
        print(f"{args.algorithm}: {result.status}, length {result.length:.3f}, {result.hits} obstacle hits")
        print(f"wrote {png} and {html}")
    return 0
