"""``motionlab data [NAME]``: where the packaged data files are, so examples work after ``pip install``."""

from __future__ import annotations

import argparse

from motionlab.scenarios.cli.conventions import FOUND, command_parser


def register(subparsers: argparse._SubParsersAction, summary: str) -> None:
    """Add the ``data`` sub-command."""
    parser = command_parser(
        subparsers,
        "data",
        help=summary,
        description="Without NAME, list every packaged data file and its path; with NAME, print that file's path "
        "alone, e.g. motionlab cspace \"$(motionlab data gripper_cluttered)\".",
    )
    parser.add_argument("name", nargs="?", metavar="NAME", help="a file name, with or without its suffix, e.g. bug_trap.world or room")
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Print one path, or the table of all of them."""
    from motionlab.scenarios.data_files import data_file, packaged_data_files

    if args.name is not None:
        print(data_file(args.name))
        return FOUND
    files = packaged_data_files()
    width = max(map(len, files))
    for name, path in files.items():
        print(f"{name:<{width}}  {path}")
    return FOUND
