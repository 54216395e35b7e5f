"""The one place that imports OMPL.

The ompl 1.7.0 wheel's ``ompl/__init__.py`` ctypes-loads ``site-packages/libompl.so``
while the extension modules load their own copy from ``ompl.libs/`` through
their RPATH. At interpreter exit both copies run the same static destructors,
a double free that ends the process with status 139. Replacing
``ompl.dll_loader`` with a no-op before the submodules are imported leaves
only the RPATH copy loaded. Every other module imports OMPL from here.
"""

from __future__ import annotations

import ompl


def _skip_duplicate_library_load(lib: str, path: str) -> None:
    """Stand-in for ``ompl.dll_loader``: the extension's RPATH copy is the only one we want."""


ompl.dll_loader = _skip_duplicate_library_load

from ompl import base as ob  # noqa: E402
from ompl import geometric as og  # noqa: E402
from ompl import util as ou  # noqa: E402

ou.setLogLevel(ou.LOG_WARN)

__all__ = ["ob", "og", "ou"]
