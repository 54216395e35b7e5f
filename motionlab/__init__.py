"""motionlab: motion planning for planar robots on OMPL and python-fcl.

The main entry points, each imported on first use (PEP 562) so that
``import motionlab`` stays cheap and loads no OMPL::

    from motionlab import plan, builtin_scenario
    result = plan(builtin_scenario("narrow_passage"), "lazyprmstar", time_limit=2.0, seed=7)

The packages themselves are ``motionlab.geometry``, ``motionlab.robots``,
``motionlab.planning`` and ``motionlab.scenarios`` (see docs/ARCHITECTURE.md).

Where a planner author starts (README's "Use it as a library" and ``examples/``
show each in a short script):

- ``motionlab.planning.cspace.protocol``: the ``CSpace`` protocol a C-space
  implements, and ``full_cspace``, which fills in the optional members.
- ``motionlab.scenarios.problems.plan``: ``plan`` on a scenario or any C-space;
  ``motionlab.scenarios.problems.isolated``: ``plan_isolated``, reproducible seeds.
- ``motionlab.planning.result``: ``PlanResult``, the verified path and its metrics.
- ``motionlab.planning.ompl.planners``: the planner registry, ``register_planner``;
  ``motionlab.planning.ompl.python_planners``: what a Python planner plans with.
- ``motionlab.planning.ompl.solve``: the budget, verification and seeds.
- ``motionlab.planning.ompl``: the safe handle on raw OMPL (``ob``, ``og``, ``ou``).
- ``motionlab.planning.interop.klampt``: ``from_klampt``, ``to_klampt``, ``klampt_solve``.
- ``motionlab.scenarios.benchmark.api``: ``run_benchmark``;
  ``motionlab.scenarios.benchmark.store``: ``read_records``.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version
from typing import TYPE_CHECKING

from motionlab.geometry.lazy import lazy_exports
from motionlab.planning.ompl import guard_ompl_imports

guard_ompl_imports()  # a later `import ompl` by the user is then safe; one before motionlab is refused here

try:
    __version__ = version("motionlab")
except PackageNotFoundError:  # imported from a source tree that was never installed
    __version__ = "0+unknown"

_EXPORTS = {
    # planning a scenario
    "plan": "motionlab.scenarios.problems.plan",
    "PlanOptions": "motionlab.planning.ompl.options",
    "PlanResult": "motionlab.planning.result",
    "PLANNERS": "motionlab.planning.ompl.planners",
    "solve": "motionlab.planning.ompl.solve",
    "plan_isolated": "motionlab.scenarios.problems.isolated",
    "register_planner": "motionlab.planning.ompl.planners",
    "CSpace": "motionlab.planning.cspace.protocol",
    # scenarios
    "Scenario": "motionlab.planning.problem",
    "builtin_scenario": "motionlab.scenarios.disks.builtin",
    "load_scenario": "motionlab.scenarios.problems.toml_format",
    "resolve_scenario": "motionlab.scenarios.problems.catalog",
    # the viewer
    "Viewer": "motionlab.scenarios.viewer.scene",
    "LiveServer": "motionlab.scenarios.viewer.live_server",
    # the benchmark
    "run_benchmark": "motionlab.scenarios.benchmark.api",
    "RunRecord": "motionlab.scenarios.benchmark.record",
    "read_records": "motionlab.scenarios.benchmark.store",
    # errors
    "MotionlabError": "motionlab.geometry.errors",
    "InputError": "motionlab.geometry.errors",
    "ScenarioError": "motionlab.geometry.errors",
    "UnknownPlannerError": "motionlab.geometry.errors",
    "PlanningError": "motionlab.geometry.errors",
    "SeedError": "motionlab.geometry.errors",
}
"""Public name -> the module that defines it."""

__all__ = sorted([*_EXPORTS, "__version__"])

if TYPE_CHECKING:
    from motionlab.geometry.errors import InputError, MotionlabError, PlanningError, ScenarioError, SeedError, UnknownPlannerError
    from motionlab.planning.ompl.options import PlanOptions
    from motionlab.planning.cspace.protocol import CSpace
    from motionlab.planning.ompl.planners import PLANNERS, register_planner
    from motionlab.scenarios.problems.isolated import plan_isolated
    from motionlab.planning.ompl.solve import solve
    from motionlab.planning.problem import Scenario
    from motionlab.planning.result import PlanResult
    from motionlab.scenarios.benchmark.api import run_benchmark
    from motionlab.scenarios.benchmark.record import RunRecord
    from motionlab.scenarios.benchmark.store import read_records
    from motionlab.scenarios.disks.builtin import builtin_scenario
    from motionlab.scenarios.problems.catalog import resolve_scenario
    from motionlab.scenarios.problems.plan import plan
    from motionlab.scenarios.problems.toml_format import load_scenario
    from motionlab.scenarios.viewer.live_server import LiveServer
    from motionlab.scenarios.viewer.scene import Viewer


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
