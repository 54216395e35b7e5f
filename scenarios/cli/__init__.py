"""The ``motionlab`` command line: one sub-command per module of this package.

Each command module exposes ``register(subparsers)``, which adds its parser
and sets ``handler`` to a function ``(args) -> int`` (the exit code). Bad
input (``InputError``, ``OSError`` such as a missing or unreadable file, and
running out of memory on a request too large) prints one line to stderr and
exits with status 2, with no traceback. Anything else is a bug: its traceback
is printed and the exit status is 3. A closed output pipe exits 0, Ctrl-C 130.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys
import traceback
from collections.abc import Sequence

from motionlab.geometry.errors import InputError
from motionlab.scenarios.cli.flags import naming_flags

COMMANDS = {
    "plan": "motionlab.scenarios.cli.plan",
    "scenarios": "motionlab.scenarios.cli.list_scenarios",
    "cspace": "motionlab.scenarios.cli.cspace",
    "traffic": "motionlab.scenarios.cli.traffic",
    "bench": "motionlab.scenarios.cli.bench",
    "ddrive": "motionlab.scenarios.cli.ddrive",
    "bug": "motionlab.scenarios.cli.bug",
    "cobstacle": "motionlab.scenarios.cli.cobstacle",
}
"""Sub-command name -> the module that registers it."""


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The top-level parser: just ``command``'s sub-parser when it is known, else all of them.

    Importing one command module only keeps, e.g., ``motionlab bug`` from
    loading OMPL and the viewer.
    """
    parser = argparse.ArgumentParser(prog="motionlab", description=__doc__.splitlines()[0])
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress at INFO level")
    subparsers = parser.add_subparsers(dest="command", required=True)
    for name in [command] if command in COMMANDS else list(COMMANDS):
        importlib.import_module(COMMANDS[name]).register(subparsers)
    return parser


def _requested_command(argv: Sequence[str]) -> str | None:
    """The first word that is not an option: the sub-command, if any."""
    return next((word for word in argv if not word.startswith("-")), None)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the process exit code."""
    words = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(_requested_command(words))
    args = parser.parse_args(words)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    try:
        return int(args.handler(args))
    except BrokenPipeError:
        sys.stderr.close()  # the reader went away (e.g. `| head`); nothing left to report
        return 0
    except (InputError, OSError) as error:
        print(f"motionlab {args.command}: error: {naming_flags(str(error), getattr(args, 'flag_names', {}))}", file=sys.stderr)
        return 2
    except MemoryError:
        print(f"motionlab {args.command}: error: out of memory; use a coarser resolution or fewer samples", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"motionlab {args.command}: interrupted", file=sys.stderr)
        return 130
    except Exception:
        traceback.print_exc()
        print(f"motionlab {args.command}: internal error (a bug, not your input); please report the traceback above", file=sys.stderr)
        return 3

