"""Everything that touches OMPL, behind one door: ``ob``, ``og`` and ``ou`` are ``ompl.base``, ``ompl.geometric``, ``ompl.util``.

Modules: ``spaces`` (a C-space's topology as an OMPL state space, and state
<-> array conversion), ``adapters`` (validity checker, motion validator and
sampler that delegate to a C-space), ``planners`` (the registry of planner
names), ``options`` (``PlanOptions``), ``timed_solve`` (solving against a
budget) and ``solve`` (one planning call on a C-space, measured).

The ompl 1.7.0 wheel's ``ompl.util`` ctypes-loads ``site-packages/libompl.so``
(through ``ompl.dll_loader``) while the extension modules load their own copy
from ``ompl.libs/`` through their RPATH. At interpreter exit both copies run
the same static destructors, a double free that ends the process with status
139 (134 if the user imported ompl first). Replacing ``ompl.dll_loader`` with
a no-op before ``ompl.util`` is imported leaves only the RPATH copy loaded.

``ob``, ``og`` and ``ou`` are the public, safe handle on raw OMPL. This
package is the only motionlab code that imports ``ompl``; it does so on the
first use of ``ob``, ``og`` or ``ou`` (PEP 562), so the planner table and
``PlanOptions`` can be read without loading OMPL. ``import motionlab`` calls
``guard_ompl_imports``, so a user's own ``import ompl`` afterwards is safe
too, and one made before motionlab is refused with a message saying what to do.
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import sys
from types import ModuleType
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

__all__ = ["ob", "og", "ou"]


def _skip_duplicate_library_load(lib: str, path: str) -> None:
    """Stand-in for ``ompl.dll_loader``: the extension's RPATH copy is the only one we want."""


class _SafeOmplImport(importlib.abc.MetaPathFinder):
    """Makes anyone's later ``import ompl`` safe: the package gets the stand-in loader before its submodules load."""

    def find_spec(self, fullname: str, path: Any, target: ModuleType | None = None) -> importlib.machinery.ModuleSpec | None:
        if fullname != "ompl":
            return None
        spec = importlib.machinery.PathFinder.find_spec(fullname, path)
        if spec is None or spec.loader is None:
            return None
        run_package = spec.loader.exec_module

        def exec_module(module: ModuleType) -> None:
            run_package(module)
            setattr(module, "dll_loader", _skip_duplicate_library_load)  # a module attribute ompl reads; ModuleType declares none

        spec.loader.exec_module = exec_module  # type: ignore[method-assign]
        return spec


def guard_ompl_imports() -> None:
    """Make every later ``import ompl`` safe, or refuse to go on if OMPL's libraries were already loaded twice.

    ``ompl.util`` (which every ompl submodule imports) runs ``dll_loader``
    when it is first imported. If that happened before motionlab, the
    duplicate library is loaded and the process will crash at exit.

    Raises
    ------
    ImportError
        Saying to import motionlab first, if ``ompl.util`` was imported with the original loader.
    """
    package = sys.modules.get("ompl")
    if package is not None:
        if "ompl.util" in sys.modules and getattr(package, "dll_loader", None) is not _skip_duplicate_library_load:
            raise ImportError(
                "motionlab: an ompl submodule (ompl.base, ompl.geometric, ompl.util, ...) was imported before motionlab, "
                "and its 1.7.0 wheel then loads libompl.so twice, "
                "which crashes the process at exit (status 134 or 139). Import motionlab first (it makes a later "
                "`import ompl` safe), or use the ob, og and ou of motionlab.planning.ompl."
            )
        setattr(package, "dll_loader", _skip_duplicate_library_load)
    if not any(isinstance(finder, _SafeOmplImport) for finder in sys.meta_path):
        sys.meta_path.insert(0, _SafeOmplImport())


def _load() -> None:
    guard_ompl_imports()
    from ompl import base, geometric, util

    util.setLogLevel(util.LOG_WARN)
    globals().update(ob=base, og=geometric, ou=util)


def __getattr__(name: str) -> Any:
    if name not in __all__:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    _load()
    return globals()[name]
