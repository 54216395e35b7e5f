"""The ``motionlab`` command line: one sub-command per module in ``scenarios/commands``.

Each command module exposes ``register(subparsers)``, which adds its parser
and sets ``handler`` to a function ``(args) -> int`` (the exit code). User
errors (``ValueError``, which ``GeometryInputError`` derives from, and
``OSError`` such as a missing or unreadable file) print one line to stderr and
exit with status 2; no traceback.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys
from collections.abc import Sequence

COMMAND_MODULES = (
    "scenarios.commands.plan",
    "scenarios.commands.list_scenarios",
    "scenarios.commands.cspace",
    "scenarios.commands.traffic",
    "scenarios.commands.bench",
    "scenarios.commands.ddrive",
    "scenarios.commands.bug",
    "scenarios.commands.cobstacle",
)


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every registered sub-command."""
    parser = argparse.ArgumentParser(prog="motionlab", description=__doc__.splitlines()[0])
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress at INFO level")
    subparsers = parser.add_subparsers(dest="command", required=True)
    for module_name in COMMAND_MODULES:
        importlib.import_module(module_name).register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the process exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    try:
        return int(args.handler(args))
    except (ValueError, OSError) as error:
        print(f"motionlab {args.command}: error: {error}", file=sys.stderr)
        return 2
    except MemoryError:
        print(f"motionlab {args.command}: error: out of memory; use a coarser resolution or fewer samples", file=sys.stderr)
        return 2
    except BrokenPipeError:
        sys.stderr.close()  # the reader went away (e.g. `| head`); nothing left to report
        return 0
    except KeyboardInterrupt:
        print(f"motionlab {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
