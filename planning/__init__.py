"""OMPL adapters and planning: state spaces, validity and motion validators, planners, ``plan``.

The names below are imported on first use (PEP 562), so code that only needs
the OMPL-free parts of ``planning`` (bug algorithms, C-space grids, lattice
search) does not load OMPL.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

_EXPORTS = {
    "PLANNERS": "planning.planners",
    "PlanOptions": "planning.solve",
    "PlanResult": "planning.result",
    "PlannerGraph": "planning.result",
    "Scenario": "planning.problem",
    "ScenarioError": "planning.cspace",
    "SeedError": "planning.solve",
    "UnknownPlannerError": "planning.planners",
    "checked_planner_graph": "planning.result",
    "cspace_for": "planning.cspace",
    "plan": "planning.solve",
    "planner_spec": "planning.planners",
}

__all__ = sorted(_EXPORTS)

if TYPE_CHECKING:
    from planning.cspace import ScenarioError, cspace_for
    from planning.planners import PLANNERS, UnknownPlannerError, planner_spec
    from planning.problem import Scenario
    from planning.result import PlannerGraph, PlanResult, checked_planner_graph
    from planning.solve import PlanOptions, SeedError, plan


def __getattr__(name: str) -> Any:
    if name not in _EXPORTS:
        raise AttributeError(f"module 'planning' has no attribute {name!r}")
    value = getattr(importlib.import_module(_EXPORTS[name]), name)
    globals()[name] = value
    return value
