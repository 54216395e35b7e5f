"""Error messages that name the command's flags, not the library's parameters.

Library functions name their own parameters in errors (``time_limit:``,
``seed:``); the same error reached through a command should name the flag
the user typed (``--time:``, ``--seed:``). Each command module declares the
mapping (``FLAG_NAMES``) and passes it to ``set_defaults(flag_names=...)``;
``motionlab.scenarios.cli.main`` rewrites the leading name of a one-line
error with it before printing. Scripts outside ``cli/`` (``bench_families``)
rewrite their errors with it too.
"""

from __future__ import annotations

from collections.abc import Mapping


def naming_flags(message: str, names: Mapping[str, str]) -> str:
    """``message`` with a leading ``name:`` (or ``name ITEM:``) whose name is a key of ``names`` replaced by its flag.

    >>> naming_flags("time_limit: expected a positive number", {"time_limit": "--time"})
    '--time: expected a positive number'
    >>> naming_flags("param range: expected a number in [0, 10]", {"param": "--param"})
    '--param range: expected a number in [0, 10]'
    """
    for name, flag in names.items():
        if message.startswith((f"{name}:", f"{name} ")):
            return flag + message[len(name):]
    return message
