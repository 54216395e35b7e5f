"""motionlab: motion planning for planar robots on OMPL and python-fcl.

The main entry points, each imported on first use (PEP 562) so that
``import motionlab`` stays cheap and loads no OMPL::

    from motionlab import plan, builtin_scenario
    result = plan(builtin_scenario("narrow_passage"), "lazyprmstar", time_limit=2.0, seed=7)

The packages themselves are ``motionlab.geometry``, ``motionlab.robots``,
``motionlab.planning`` and ``motionlab.scenarios`` (see docs/ARCHITECTURE.md).
"""

from __future__ import annotations

import importlib
from importlib.metadata import PackageNotFoundError, version
from typing import TYPE_CHECKING, Any

try:
    __version__ = version("motionlab")
except PackageNotFoundError:  # imported from a source tree that was never installed
    __version__ = "0+unknown"

_EXPORTS = {
    "plan": "motionlab.planning.solve",
    "PlanOptions": "motionlab.planning.solve",
    "PlanResult": "motionlab.planning.result",
    "Scenario": "motionlab.planning.problem",
    "load_scenario": "motionlab.scenarios.problems.toml_format",
    "builtin_scenario": "motionlab.scenarios.disks.builtin",
    "Viewer": "motionlab.scenarios.viewer.scene",
}
"""Public name -> the module that defines it."""

__all__ = sorted([*_EXPORTS, "__version__"])

if TYPE_CHECKING:
    from motionlab.planning.problem import Scenario
    from motionlab.planning.result import PlanResult
    from motionlab.planning.solve import PlanOptions, plan
    from motionlab.scenarios.disks.builtin import builtin_scenario
    from motionlab.scenarios.problems.toml_format import load_scenario
    from motionlab.scenarios.viewer.scene import Viewer


def __getattr__(name: str) -> Any:
    if name not in _EXPORTS:
        raise AttributeError(f"module 'motionlab' has no attribute {name!r}")
    value = getattr(importlib.import_module(_EXPORTS[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return __all__
