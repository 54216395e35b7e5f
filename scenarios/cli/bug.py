"""``motionlab bug``: run a bug algorithm on a ``.world`` file; write a PNG and a viewer page."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from motionlab.planning.bug import ALGORITHMS
from motionlab.scenarios.bug.worlds import WORLDS
from motionlab.scenarios.cli.conventions import (
    add_out_option,
    command_parser,
    created,
    exit_status,
    output_directory,
    print_json,
    report_written,
    stage,
)
from motionlab.scenarios.cli.force import add_force_option

FLAG_NAMES = {"world": "--world", "algorithm": "--algorithm"}
"""Library parameter names in error messages -> this command's flags (``motionlab.scenarios.flag_names``)."""


def register(subparsers: argparse._SubParsersAction, summary: str) -> None:
    """Add the ``bug`` sub-command."""
    parser = command_parser(subparsers, "bug", help=summary, description=summary)
    parser.add_argument("--world", required=True, metavar="FILE_OR_NAME", help=f"a .world file or one of: {', '.join(WORLDS)}")
    parser.add_argument("--algorithm", required=True, choices=sorted(ALGORITHMS), help="which bug algorithm")
    add_out_option(parser, "bug", "bug_<world>_<algorithm>.png and .html", by_default=True)
    parser.add_argument("--json", action="store_true", help="print status, length and path as one JSON object")
    add_force_option(parser)
    parser.set_defaults(handler=run, flag_names=FLAG_NAMES)


def names_a_file(word: str) -> bool:
    """Whether ``--world WORD`` is a path (a ``.world`` name, a path separator, or an existing file), not a built-in name."""
    has_separator = any(sep is not None and sep in word for sep in (os.sep, os.altsep))
    return Path(word).suffix == ".world" or has_separator or Path(word).exists()


def file_names(args: argparse.Namespace) -> dict[str, str]:
    """What ``bug`` writes into its output directory, by kind of file: ``bug_<world>_<algorithm>.png`` and ``.html``."""
    stem = f"bug_{Path(args.world).stem.removeprefix('bug_')}_{args.algorithm}"
    return {"png": f"{stem}.png", "html": f"{stem}.html"}


def run(args: argparse.Namespace) -> int:
    """Run the algorithm, write the picture and page, report; exit 1 unless the goal was reached."""
    names = file_names(args)
    out = output_directory(args, wanted=not args.json, names=names.values())
    from motionlab.scenarios.bug.worlds import builtin_world, load_world

    source = Path(args.world)
    world = load_world(source, args.force) if names_a_file(args.world) else builtin_world(args.world)
    # The figure and page modules load matplotlib and trimesh (over 1 s): imported once the world is read,
    # so a bad world file is refused at once.
    from motionlab.geometry.budget import require_affordable
    from motionlab.planning.bug import run_bug
    from motionlab.planning.bug.cost import bug_cost
    from motionlab.scenarios.bug.figures import save_bug_figure
    from motionlab.scenarios.bug.scene import bug_scene

    require_affordable([bug_cost(world, args.algorithm, "--world")], args.force)
    with stage(args, args.algorithm):
        result = run_bug(world, args.algorithm)
    files: dict[str, Path] = {}
    if out is not None:
        with stage(args, "figure and viewer page"):
            files["png"] = save_bug_figure(world, [result], created(out) / names["png"], f"{source.stem}: {args.algorithm}")
            files["html"] = bug_scene(world, [result], f"motionlab bug: {source.stem} / {args.algorithm}").save_html(out / names["html"])
    if args.json:
        print_json(args, {"status": result.status, "length": result.length, "path": result.path.tolist(), "hits": result.hits,
                          "cycle": None if result.cycle is None else result.cycle.tolist(),
                          "files": {kind: str(path) for kind, path in files.items()}})
    else:
        print(f"{args.algorithm}: {result.status}, length {result.length:.3f}, {result.hits} obstacle hits")
    report_written(args, files)
    return exit_status(result.status == "reached")
