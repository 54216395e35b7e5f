"""Package attributes imported on first use (PEP 562), so that importing a package stays cheap.

A package lists its public names and the modules that define them, and
assigns the two functions this module returns to its own ``__getattr__`` and
``__dir__``. The first access to a name imports its module and caches the
value on the package, so later accesses cost nothing.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping
from typing import Any


def lazy_exports(package: str, exports: Mapping[str, str]) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``(__getattr__, __dir__)`` for ``package``, whose public ``exports`` map names to defining modules.

    Parameters
    ----------
    package
        The package's ``__name__``.
    exports
        Public name -> fully qualified module that defines it.
    """
    names = dict(exports)

    def __getattr__(name: str) -> Any:
        if name not in names:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(names[name]), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted([*names, *vars(sys.modules[package])])

    return __getattr__, __dir__
