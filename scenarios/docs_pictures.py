"""Regenerate the README and docs/answers.md pictures: ``python -m motionlab.scenarios.docs_pictures DIR [--only DOMAIN ...]``.

Each domain's ``figures.py`` knows its own pictures (a ``docs_pictures(directory)``
function); this script only picks the domains and prints the files written.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence
from pathlib import Path

DOMAINS = {
    "bug": "motionlab.scenarios.bug.figures",
    "cobstacle": "motionlab.scenarios.cobstacle.figures",
    "disks": "motionlab.scenarios.disks.figures",
    "gripper": "motionlab.scenarios.gripper.figures",
    "traffic": "motionlab.scenarios.traffic.figures",
}
"""Domain name -> the figures module whose ``docs_pictures`` writes its README pictures."""


def main(argv: Sequence[str] | None = None) -> int:
    """Write the pictures of every domain (or of ``--only`` ones) into the directory given."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory", type=Path, help="where to write the PNG files (created if missing)")
    parser.add_argument("--only", nargs="+", choices=tuple(DOMAINS), metavar="DOMAIN", help=f"some of: {', '.join(DOMAINS)}")
    args = parser.parse_args(argv)
    if args.directory.exists() and not args.directory.is_dir():
        parser.error(f"{args.directory} exists and is not a directory")
    args.directory.mkdir(parents=True, exist_ok=True)
    for domain in args.only or DOMAINS:
        for path in importlib.import_module(DOMAINS[domain]).docs_pictures(args.directory):
            print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
