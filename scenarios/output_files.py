"""Checks of the files a run will write, made before any work: anything but a regular file at one of their names is refused.

The command line (``motionlab.scenarios.cli.conventions``) and the library entry points that write a
directory (``motionlab.scenarios.benchmark.api.run_benchmark``,
``motionlab.scenarios.gripper.surface_files.export_surface``) share them, so a directory or a FIFO at
an output name fails up front, not after the work.
"""

from __future__ import annotations

import os
import stat
from collections.abc import Iterable
from pathlib import Path

from motionlab.geometry.errors import InputError
from motionlab.scenarios.problems.input_file import file_kind


def checked_regular(path: Path, option: str) -> Path:
    """``path`` if nothing is there yet or it is a regular file (symlinks followed), so writing it cannot block or fail on its kind.

    A dangling symlink counts as nothing there: writing it creates its target.

    Raises
    ------
    InputError
        Naming ``option`` and ``path`` if ``path`` is a directory, FIFO, socket or device (or a symlink to one),
        or cannot be looked at (e.g. a symlink loop).
    """
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        return path
    except OSError as error:
        raise InputError(f"cannot write {path}: {error.strerror or error}", field=option) from None
    if not stat.S_ISREG(mode):
        raise InputError(f"{path} is {file_kind(mode)}; expected a regular file there, or nothing", field=option)
    return path


def checked_outputs(directory: Path, names: Iterable[str], option: str) -> Path:
    """``directory`` if each of ``names`` in it (relative paths such as ``logs/x.log``) can be written as a regular file.

    Each name's own parents inside ``directory`` must be directories where they exist; the file itself must be
    missing or a regular file (``checked_regular``). Nothing is created.

    Raises
    ------
    InputError
        Naming ``option`` and the first offending path.
    """
    for name in names:
        path = directory / name
        for parent in reversed(path.relative_to(directory).parents[:-1]):  # e.g. logs, for logs/x.log
            if (directory / parent).exists() and not (directory / parent).is_dir():
                raise InputError(f"{directory / parent} exists and is not a directory", field=option)
        checked_regular(path, option)
    return directory


def checked_directory(path: Path, option: str) -> Path:
    """``path`` if it is a directory that exists or can be created, and can be written; nothing is left created.

    A missing directory is probed by creating each of its missing components in turn (so a name too long
    for the file system is found too) and removing them again.

    Raises
    ------
    InputError
        Naming ``option`` if ``path`` (or the nearest existing ancestor) is not
        a directory, or the process may not write there.
    """
    if path.exists() and not path.is_dir():
        raise InputError(f"{path} exists and is not a directory", field=option)
    target = path.absolute()
    existing = next(p for p in (target, *target.parents) if p.exists())
    if not existing.is_dir():
        raise InputError(f"cannot create {path}: {existing} is not a directory", field=option)
    if not os.access(existing, os.W_OK | os.X_OK):
        raise InputError(f"cannot write to {path}: {existing} is not writable", field=option)
    made: list[Path] = []
    try:  # e.g. /proc is "writable" to root, yet nothing can be made in it: try, and undo
        for part in target.relative_to(existing).parts:
            made.append((made[-1] if made else existing) / part)
            made[-1].mkdir()
    except OSError as error:
        made.pop()  # the one that failed was not made
        raise InputError(f"cannot create {path}: {error.strerror or error}", field=option) from None
    finally:
        for directory in reversed(made):
            directory.rmdir()
    return path
