"""The conventions every ``motionlab`` command shares, in one place.

Exit statuses
    ``FOUND`` (0) when the asked-for result was found (solved, reached,
    connected, agree); ``NOT_FOUND`` (1) when the input was fine but there is
    no such result; ``BAD_INPUT`` (2); ``INTERNAL_ERROR`` (3), a bug;
    ``RUNS_LOST`` (4) when the input was fine but the work could not finish
    for a reason outside it (a lost Dask cluster, a killed planning process):
    the finished part is kept, and rerunning the same command resumes.
Verbosity
    ``-v`` (log each stage with its timing) and ``-q`` (no progress bars;
    warnings and errors still print) are accepted before or after the sub-command: ``command_parser`` adds
    them to every sub-command, ``add_verbosity_options`` to the top level.
Output files
    Written only under ``--out DIR``. Without it, ``--json`` writes nothing and
    the other runs write to ``./motionlab-out/<command>/``. ``output_directory``
    and ``files_directory`` check the directory, and each name the command declares it may write there
    (``checked_outputs``: anything but a regular file at one is refused), before any work starts;
    ``created`` makes the directory when the first file is written, so bad input leaves nothing behind.
JSON
    ``json_envelope`` puts ``motionlab_version``, the command and its echoed
    inputs in front of a command's own keys.
Negative values
    ``Parser`` reads a word such as ``-1,0,0`` or ``-.5`` after an option as
    its value, not as an unknown option.
Stages
    ``stage`` logs a piece of work with its timing at INFO and hands it a
    progress callback that draws a tqdm bar on stderr, unless ``-q`` is given
    or stderr is not a terminal.
"""

from __future__ import annotations

import argparse
import json
import logging
import re
import sys
import time
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

from motionlab import __version__
from motionlab.geometry.errors import InputError
from motionlab.scenarios.output_files import checked_directory, checked_outputs, checked_regular

if TYPE_CHECKING:
    from tqdm import tqdm

    from motionlab.geometry.types import ProgressCallback

FOUND, NOT_FOUND, BAD_INPUT, INTERNAL_ERROR, RUNS_LOST = 0, 1, 2, 3, 4
"""The exit statuses of every command."""

DEFAULT_OUT_ROOT = Path("motionlab-out")
"""Where a command writes its files without ``--out``: ``DEFAULT_OUT_ROOT / <command>``."""

NOT_ECHOED = frozenset({"handler", "flag_names", "command", "json", "verbose", "quiet"})
"""Parsed arguments that say how to report rather than what to compute; left out of ``inputs``."""


class Parser(argparse.ArgumentParser):
    """``argparse.ArgumentParser`` that takes any word starting with ``-`` and a digit (``-1,0,0``) as a value.

    argparse treats such a word as a value only when it is a single number
    (its private ``_negative_number_matcher``); a comma-separated list such as a
    configuration ``-1.57,0,0`` would otherwise be an unknown option. No
    motionlab option starts with a digit, so nothing becomes ambiguous.
    Sub-command parsers inherit the class.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-\.?\d")


def exit_status(found: bool) -> int:
    """``FOUND`` when the asked-for result exists, else ``NOT_FOUND``."""
    return FOUND if found else NOT_FOUND


def add_verbosity_options(parser: argparse.ArgumentParser, default: Any = False) -> None:
    """Add ``-v``/``--verbose`` and ``-q``/``--quiet`` to ``parser``.

    The top-level parser gets ``default=False``; every sub-command gets
    ``argparse.SUPPRESS``, so a flag given before the sub-command is not reset
    by the sub-command's own default.
    """
    parser.add_argument("-v", "--verbose", action="store_true", default=default, help="log each stage with its timing")
    parser.add_argument("-q", "--quiet", action="store_true", default=default, help="no progress bars (warnings and errors still print)")


def command_parser(subparsers: argparse._SubParsersAction, name: str, **kwargs: Any) -> argparse.ArgumentParser:
    """A sub-command's parser (``subparsers.add_parser(name, **kwargs)``) that also takes ``-v`` and ``-q``."""
    parser: argparse.ArgumentParser = subparsers.add_parser(name, **kwargs)
    add_verbosity_options(parser, argparse.SUPPRESS)
    return parser


@contextmanager
def verbosity(args: argparse.Namespace) -> Iterator[None]:
    """For one command: motionlab's loggers at INFO with ``-v``; otherwise logging stays as it is (WARNING for a CLI).

    ``-q`` changes no log level: it removes the progress bars. The level set for ``-v``
    is undone afterwards, so a program (or a test) that calls ``main`` keeps its own logging.

    Raises
    ------
    InputError
        If both ``-v`` and ``-q`` are given.
    """
    if args.verbose and args.quiet:
        raise InputError("-v and -q contradict each other; give one", field="-v/-q")
    logging.basicConfig(format="%(levelname)s %(name)s: %(message)s")
    logger = logging.getLogger("motionlab")
    previous = logger.level
    if args.verbose:
        logger.setLevel(logging.INFO)
    try:
        yield
    finally:
        logger.setLevel(previous)


def add_out_option(
    parser: argparse.ArgumentParser, command: str, files: str, *, by_default: bool, has_json: bool = True, viewing_flag: str = "--view"
) -> None:
    """Add ``--out DIR``.

    Parameters
    ----------
    parser, command
        The sub-command's parser and name.
    files
        What is written there, for the help text.
    by_default
        True for commands whose job includes files (they write to the default
        directory without ``--out`` unless ``--json`` is given); False for
        commands that write only when ``--out`` or a viewing option asks.
    has_json
        Whether the command has ``--json`` (``bench`` has not), which the help text then mentions.
    viewing_flag
        The option that, given alone, writes into the default directory (``by_default`` False only).
    """
    default = f"{DEFAULT_OUT_ROOT}/{command}/"
    if by_default:
        when = f"default {default}" + ("; with --json and no --out nothing is written" if has_json else "")
    else:
        when = f"only when asked; {viewing_flag} alone uses {default}"
    parser.add_argument("--out", type=Path, default=None, metavar="DIR", help=f"write {files} into DIR ({when})")


def output_directory(args: argparse.Namespace, wanted: bool, names: Iterable[str]) -> Path | None:
    """``files_directory(args, names)`` when ``--out`` is given or ``wanted``, else None (the run writes nothing).

    Raises
    ------
    InputError
        Naming ``--out`` if the directory cannot be created or written (``checked_directory``), or one of
        ``names`` in it is not a regular file (``checked_outputs``).
    """
    return files_directory(args, names) if args.out is not None or wanted else None


def files_directory(args: argparse.Namespace, names: Iterable[str]) -> Path:
    """``--out``, else ``./motionlab-out/<command>/``; checked now with the ``names`` the command may write
    there (``checked_directory``, ``checked_outputs``) but not yet created."""
    directory = checked_directory(DEFAULT_OUT_ROOT / args.command if args.out is None else args.out, "--out")
    return checked_outputs(directory, names, "--out")


def checked_file(path: Path, option: str) -> Path:
    """``path`` if a regular file can be written there (its directory is checked as ``checked_directory`` does).

    A dangling symlink is accepted as ``checked_regular`` accepts it (writing it creates its target), if its
    target can be created: that is what is tried.

    Raises
    ------
    InputError
        Naming ``option`` if ``path`` exists and is not a regular file (``checked_regular``), its directory
        cannot be created or written, or it is a dangling symlink whose target cannot be created.
    """
    checked_directory(path.parent, option)
    checked_regular(path, option)
    if path.is_symlink() and not path.exists():  # dangling (a loop was refused above): writing it creates its target
        target = path.resolve()
        if not target.parent.is_dir():
            raise InputError(f"{path} is a dangling symlink to {target}, whose directory does not exist", field=option)
        _creatable(target, option, f" (the target of the dangling symlink {path})")
    elif path.parent.is_dir() and not path.exists():
        _creatable(path, option)
    return path


def _creatable(path: Path, option: str, note: str = "") -> None:
    """Create the missing file ``path`` and remove it again, as ``checked_directory`` tries directories; ``note`` ends the message."""
    try:
        path.touch(exist_ok=False)
    except OSError as error:
        raise InputError(f"cannot create {path}{note}: {error.strerror or error}", field=option) from None
    path.unlink()


def created(directory: Path) -> Path:
    """Create ``directory`` (and its parents) if missing; returns it."""
    directory.mkdir(parents=True, exist_ok=True)
    return directory


def report_written(args: argparse.Namespace, paths: Mapping[str, Path]) -> None:
    """Print the files a run wrote, one per line, their paths aligned (to stderr under ``--json``, so stdout stays one JSON object)."""
    out = sys.stderr if getattr(args, "json", False) else sys.stdout
    width = max([10, *map(len, paths)])
    for kind, path in paths.items():
        print(f"wrote {kind:<{width}} {path}", file=out)


def _plain(value: Any) -> Any:
    """A parsed argument as JSON: paths as strings, tuples as lists."""
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def json_envelope(args: argparse.Namespace, record: Mapping[str, Any]) -> dict[str, Any]:
    """``record`` behind ``motionlab_version``, ``command`` and ``inputs`` (every parsed option that chose the work).

    Parameters
    ----------
    args
        The parsed command line; everything but ``NOT_ECHOED`` is echoed, defaults included.
    record
        The command's own keys; none may be named like the envelope's.
    """
    envelope = {
        "motionlab_version": __version__,
        "command": args.command,
        "inputs": {name: _plain(value) for name, value in sorted(vars(args).items()) if name not in NOT_ECHOED},
    }
    clash = envelope.keys() & record.keys()
    if clash:
        raise ValueError(f"json_envelope: the record reuses the envelope's keys {sorted(clash)}")
    return {**envelope, **record}


def print_json(args: argparse.Namespace, record: Mapping[str, Any], indent: int | None = None) -> None:
    """Print ``json_envelope(args, record)`` as one JSON object on stdout."""
    print(json.dumps(json_envelope(args, record), indent=indent))


def progress_enabled(args: argparse.Namespace) -> bool:
    """Whether to draw progress bars: not with ``-q``, and only when stderr is a terminal."""
    return not args.quiet and sys.stderr.isatty()


class ProgressBar:
    """A ``ProgressCallback`` that draws a tqdm bar on stderr from its first report on, or nothing when disabled."""

    def __init__(self, description: str, unit: str, enabled: bool) -> None:
        self._description, self._unit, self._enabled = description, unit, enabled
        self._bar: tqdm | None = None

    def __call__(self, done: int, total: int) -> None:
        if not self._enabled:
            return
        if self._bar is None:
            from tqdm import tqdm  # only a drawn bar pays for the import

            self._bar = tqdm(total=total, desc=self._description, unit=self._unit, dynamic_ncols=True, file=sys.stderr)
        self._bar.total = total
        self._bar.update(done - self._bar.n)

    def close(self) -> None:
        """Finish the bar, if one was drawn."""
        if self._bar is not None:
            self._bar.close()


@contextmanager
def stage(args: argparse.Namespace, name: str, unit: str = "step") -> Iterator[ProgressCallback]:
    """One stage of a command: yields a progress callback, then logs ``name`` with its wall time at INFO.

    Parameters
    ----------
    args
        The parsed command line (``-q`` and the command name).
    name
        What the stage does, e.g. ``"C-space grid"``; also the bar's label.
    unit
        What one unit of progress is, e.g. ``"slice"``.
    """
    bar = ProgressBar(name, unit, progress_enabled(args))
    started = time.perf_counter()
    try:
        yield bar
    finally:
        bar.close()
    logging.getLogger(f"motionlab.{args.command}").info("%s: %.3f s", name, time.perf_counter() - started)
