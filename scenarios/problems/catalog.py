"""Resolve a ``NAME_OR_FILE`` argument to a scenario."""

from __future__ import annotations

from pathlib import Path

from motionlab.planning.problem import Scenario
from motionlab.scenarios.disks.builtin import BUILDERS, builtin_scenario
from motionlab.scenarios.problems.toml_format import load_scenario


def resolve_scenario(name_or_file: str) -> Scenario:
    """A built-in scenario by name, else a TOML file by path.

    Raises
    ------
    FileNotFoundError
        If it is neither a built-in name nor an existing file (the message lists the names).
    """
    if name_or_file in BUILDERS:
        return builtin_scenario(name_or_file)
    path = Path(name_or_file)
    if path.suffix == ".toml" or path.exists():
        return load_scenario(path)
    raise FileNotFoundError(
        f"scenario: {name_or_file!r} is neither a built-in scenario ({', '.join(BUILDERS)}) nor a file"
    )
