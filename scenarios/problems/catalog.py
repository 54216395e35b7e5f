"""Resolve a ``NAME_OR_FILE`` argument to a scenario."""

from __future__ import annotations

from pathlib import Path

from motionlab.planning.problem import Scenario
from motionlab.scenarios.disks.builtin import BUILDERS, builtin_scenario
from motionlab.scenarios.disks.families import family_scenario, parse_family_name
from motionlab.scenarios.problems.toml_format import load_scenario


def resolve_scenario(name_or_file: str) -> Scenario:
    """A built-in scenario by name, a family problem (``crossing-corridor@1000``), else a TOML file by path.

    Raises
    ------
    FileNotFoundError
        If it is neither a built-in name nor an existing file (the message lists the names).
    """
    if name_or_file in BUILDERS:
        return builtin_scenario(name_or_file)
    family = parse_family_name(name_or_file)
    if family is not None:
        name, seed, disks = family
        return family_scenario(name, seed, disks)
    path = Path(name_or_file)
    if path.suffix == ".toml" or path.exists():
        return load_scenario(path)
    raise FileNotFoundError(
        f"scenario: {name_or_file!r} is neither a built-in scenario ({', '.join(BUILDERS)}), "
        "a family problem (FAMILY@SEED, e.g. crossing-corridor@1000), nor a file"
    )
