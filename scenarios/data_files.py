"""The data files installed with motionlab: bug worlds, the ddrive room, gripper environments.

They live in each domain's ``data/`` folder, which is package data, so they are
found wherever motionlab is installed; ``motionlab data`` prints their paths.
"""

from __future__ import annotations

from pathlib import Path

from motionlab.geometry.errors import InputError

SCENARIOS_DIR = Path(__file__).resolve().parent
"""The installed ``motionlab.scenarios`` package."""


def packaged_data_files() -> dict[str, Path]:
    """Every packaged data file by file name (e.g. ``"bug_trap.world"``), in name order."""
    return {path.name: path for path in sorted(SCENARIOS_DIR.glob("*/data/*"), key=lambda p: p.name) if path.is_file()}


def data_file(name: str) -> Path:
    """The packaged data file called ``name``, with or without its suffix (``"bug_trap.world"`` or ``"bug_trap"``).

    Raises
    ------
    InputError
        If no packaged file has that name; the message lists them.
    """
    files = packaged_data_files()
    if name in files:
        return files[name]
    by_stem = {path.stem: path for path in files.values()}
    if name in by_stem:
        return by_stem[name]
    raise InputError(f"no packaged data file {name!r}; expected one of: {', '.join(files)}", field="NAME")
