"""The ``motionlab`` command line: one sub-command per module of this package.

Each command module exposes ``register(subparsers, summary)``, which adds its
parser (``conventions.command_parser``) and sets ``handler`` to a function
``(args) -> int`` (the exit status); ``COMMANDS`` lists them with their summaries. ``conventions`` holds what every command
shares: exit statuses, ``-v``/``-q``, ``--out``, the JSON envelope and stages
with progress bars.

Command modules import only light modules at the top; the heavy ones a
command's work needs (OMPL, numba, matplotlib, meshcat) are imported inside
its ``run``, so ``motionlab CMD --help`` loads none of them.

Bad input (``InputError``, ``OSError`` such as a missing or unreadable file,
and running out of memory on a request too large) prints one line to stderr
and exits with status 2, with no traceback. Anything else is a bug: its
traceback is printed and the exit status is 3. Runs lost to the machine
(``RunsLost``: a Dask cluster gone, a planning process killed) print one line
and exit with status 4; rerunning resumes. A closed output pipe exits 0,
Ctrl-C 130.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import traceback
from collections.abc import Sequence

from motionlab import __version__
from motionlab.geometry.errors import InputError
from motionlab.scenarios.benchmark.errors import RunsLost
from motionlab.scenarios.flag_names import naming_flags
from motionlab.scenarios.cli.conventions import (
    BAD_INPUT,
    DEFAULT_OUT_ROOT,
    FOUND,
    INTERNAL_ERROR,
    NOT_FOUND,
    RUNS_LOST,
    Parser,
    add_verbosity_options,
    verbosity,
)

COMMANDS = {
    "plan": ("motionlab.scenarios.cli.plan", "plan one scenario with one planner"),
    "scenarios": ("motionlab.scenarios.cli.list_scenarios", "list the built-in scenarios"),
    "cspace": ("motionlab.scenarios.cli.cspace", "free C-space of the 3-link gripper on a grid"),
    "traffic": ("motionlab.scenarios.cli.traffic", "highway traffic with grid / fcl / all-pairs collision detection"),
    "bench": ("motionlab.scenarios.cli.bench", "benchmark planners over scenarios and seeds"),
    "ddrive": ("motionlab.scenarios.cli.ddrive", "differential drive in a room: SE(2) lattice search or OMPL, then wheel commands"),
    "bug": ("motionlab.scenarios.cli.bug", "run Bug A, Bug1 or Bug2 on a world file"),
    "cobstacle": ("motionlab.scenarios.cli.cobstacle", "C-space obstacles: disk, polygon, rotating-disk, pr, sampled"),
    "data": ("motionlab.scenarios.cli.data", "print where the packaged data files (worlds, rooms, gripper environments) are"),
}
"""Sub-command name -> (the module that registers it, its one-line summary)."""

DESCRIPTION = "Motion planning for planar robots on OMPL and python-fcl, verified against independent oracles."
EPILOG = (
    f"Every command: -v/-q before or after it; exit status {FOUND} found, {NOT_FOUND} input fine but no such result, "
    f"{BAD_INPUT} bad input, {INTERNAL_ERROR} internal error, {RUNS_LOST} runs lost (a Dask cluster or a planning process; "
    f"rerun to resume); files go to --out DIR, else {DEFAULT_OUT_ROOT}/COMMAND/, "
    "and --json alone writes none. 'motionlab COMMAND --help' for its options."
)

INTERRUPTED = 130
"""Exit status after Ctrl-C, as shells report SIGINT."""


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The top-level parser, with ``command``'s full sub-parser; the others are named with their summaries only.

    So ``motionlab --help`` imports no command module, and ``motionlab CMD`` imports only CMD's.
    """
    parser = Parser(prog="motionlab", description=DESCRIPTION, epilog=EPILOG)
    parser.add_argument("--version", action="version", version=f"motionlab {__version__}")
    add_verbosity_options(parser)
    subparsers = parser.add_subparsers(dest="command", required=True)
    for name, (module, summary) in COMMANDS.items():
        if name == command:
            importlib.import_module(module).register(subparsers, summary)
        else:
            subparsers.add_parser(name, help=summary)
    return parser


def _requested_command(argv: Sequence[str]) -> str | None:
    """The first word that is not an option: the sub-command, if any."""
    return next((word for word in argv if not word.startswith("-")), None)


def _raised_by_an_interrupt(error: BaseException) -> bool:
    """Whether ``error`` was raised while a Ctrl-C was being handled (a ``KeyboardInterrupt`` in its context chain).

    A Ctrl-C that lands inside ``threading.Condition.wait`` (Dask's ``future.result``) unwinds into
    ``RuntimeError: release unlocked lock``: that is the interrupt, not a bug.
    """
    seen: set[int] = set()
    cause: BaseException | None = error
    while cause is not None and id(cause) not in seen:
        if isinstance(cause, KeyboardInterrupt):
            return True
        seen.add(id(cause))
        cause = cause.__context__
    return False


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the process exit status."""
    words = list(sys.argv[1:] if argv is None else argv)
    args = build_parser(_requested_command(words)).parse_args(words)
    try:
        with verbosity(args):
            return int(args.handler(args))
    except BrokenPipeError:
        sys.stderr.close()  # the reader went away (e.g. `| head`); nothing left to report
        return 0
    except (InputError, OSError) as error:
        print(f"motionlab {args.command}: error: {naming_flags(str(error), getattr(args, 'flag_names', {}))}", file=sys.stderr)
        return RUNS_LOST if isinstance(error, RunsLost) else BAD_INPUT
    except MemoryError:
        print(f"motionlab {args.command}: error: out of memory; use a coarser resolution or fewer samples", file=sys.stderr)
        return BAD_INPUT
    except KeyboardInterrupt:
        print(f"motionlab {args.command}: interrupted", file=sys.stderr)
        return INTERRUPTED
    except Exception as error:
        if _raised_by_an_interrupt(error):
            print(f"motionlab {args.command}: interrupted", file=sys.stderr)
            return INTERRUPTED
        traceback.print_exc()
        print(f"motionlab {args.command}: internal error (a bug, not your input); please report the traceback above", file=sys.stderr)
        return INTERNAL_ERROR
