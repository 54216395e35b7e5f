"""Everything that touches OMPL, behind one door: ``ob``, ``og`` and ``ou`` are ``ompl.base``, ``ompl.geometric``, ``ompl.util``.

Modules: ``spaces`` (a C-space's topology as an OMPL state space, and state
<-> array conversion), ``adapters`` (validity checker, motion validator and
sampler that delegate to a C-space), ``planners`` (the registry of planner
names), ``options`` (``PlanOptions``), ``timed_solve`` (solving against a
budget) and ``solve`` (one planning call on a C-space, measured).

The ompl 1.7.0 wheel's ``ompl/__init__.py`` ctypes-loads ``site-packages/libompl.so``
while the extension modules load their own copy from ``ompl.libs/`` through
their RPATH. At interpreter exit both copies run the same static destructors,
a double free that ends the process with status 139. Replacing
``ompl.dll_loader`` with a no-op before the submodules are imported leaves
only the RPATH copy loaded. This package is the only code that imports
``ompl``; it does so on the first use of ``ob``, ``og`` or ``ou`` (PEP 562),
so the planner table and ``PlanOptions`` can be read without loading OMPL.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

__all__ = ["ob", "og", "ou"]


def _skip_duplicate_library_load(lib: str, path: str) -> None:
    """Stand-in for ``ompl.dll_loader``: the extension's RPATH copy is the only one we want."""


def _load() -> None:
    import ompl

    ompl.dll_loader = _skip_duplicate_library_load
    from ompl import base, geometric, util

    util.setLogLevel(util.LOG_WARN)
    globals().update(ob=base, og=geometric, ou=util)


def __getattr__(name: str) -> Any:
    if name not in __all__:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    _load()
    return globals()[name]
