"""Resolve a ``NAME_OR_FILE`` argument to a scenario."""

from __future__ import annotations

import os
from pathlib import Path

from motionlab.geometry.errors import InputError, PlacementError
from motionlab.geometry.validation import short_repr
from motionlab.planning.problem import Scenario
from motionlab.scenarios.disks.builtin import BUILDERS, builtin_scenario
from motionlab.scenarios.disks.families import family_scenario, parse_family_name
from motionlab.scenarios.problems.toml_format import load_scenario


def resolve_scenario(name_or_file: str | os.PathLike[str]) -> Scenario:
    """A built-in scenario by name, a family problem (``crossing-corridor@1000``), else a TOML file by path.

    Raises
    ------
    InputError
        For an empty name or one that is not a string (a ``Path`` is loaded as a file), or a family
        problem that cannot be made (naming it).
    FileNotFoundError
        If it is neither a built-in name nor an existing file (the message lists the names).
    """
    if isinstance(name_or_file, os.PathLike):
        return load_scenario(Path(name_or_file))
    if not isinstance(name_or_file, str) or not name_or_file.strip():
        raise InputError(f"scenario: expected a built-in name, a family problem (FAMILY@SEED) or a file, got {short_repr(name_or_file)}")
    if name_or_file in BUILDERS:
        return builtin_scenario(name_or_file)
    family = parse_family_name(name_or_file)
    if family is not None:
        name, seed, disks = family
        try:
            return family_scenario(name, seed, disks)
        except PlacementError:  # its message names the problem already
            raise
        except InputError as error:
            raise InputError(f"scenario: {name_or_file}: {error}") from None
    path = Path(name_or_file)
    if path.suffix == ".toml" or path.exists():
        return load_scenario(path)
    raise FileNotFoundError(
        f"scenario: {name_or_file!r} is neither a built-in scenario ({', '.join(BUILDERS)}), "
        "a family problem (FAMILY@SEED, e.g. crossing-corridor@1000), nor a file"
    )
