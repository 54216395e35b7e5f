"""The ``--out DIR`` contract shared by every command: create the directory if it is missing."""

from __future__ import annotations

from pathlib import Path

from motionlab.geometry.errors import InputError


def output_directory(path: Path, option: str = "--out") -> Path:
    """Create ``path`` (and its parents) if missing and return it.

    Raises
    ------
    InputError
        Naming ``option`` if ``path`` exists and is not a directory.
    """
    if path.exists() and not path.is_dir():
        raise InputError(f"{option}: {path} exists and is not a directory")
    path.mkdir(parents=True, exist_ok=True)
    return path
