"""OMPL adapters and planning: state spaces, validity and motion validators, planners, ``plan``.

The names below are imported on first use (PEP 562), so code that only needs
the OMPL-free parts of ``planning`` (bug algorithms, C-space grids, lattice
search) does not load OMPL.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

_EXPORTS = {
    "PLANNERS": "motionlab.planning.planners",
    "PlanOptions": "motionlab.planning.solve",
    "PlanResult": "motionlab.planning.result",
    "PlannerGraph": "motionlab.planning.result",
    "Scenario": "motionlab.planning.problem",
    "ScenarioError": "motionlab.planning.cspace",
    "SeedError": "motionlab.planning.solve",
    "UnknownPlannerError": "motionlab.planning.planners",
    "checked_planner_graph": "motionlab.planning.result",
    "cspace_for": "motionlab.planning.cspace",
    "plan": "motionlab.planning.solve",
    "planner_spec": "motionlab.planning.planners",
}

__all__ = sorted(_EXPORTS)

if TYPE_CHECKING:
    from motionlab.planning.cspace import ScenarioError, cspace_for
    from motionlab.planning.planners import PLANNERS, UnknownPlannerError, planner_spec
    from motionlab.planning.problem import Scenario
    from motionlab.planning.result import PlannerGraph, PlanResult, checked_planner_graph
    from motionlab.planning.solve import PlanOptions, SeedError, plan


def __getattr__(name: str) -> Any:
    if name not in _EXPORTS:
        raise AttributeError(f"module 'planning' has no attribute {name!r}")
    value = getattr(importlib.import_module(_EXPORTS[name]), name)
    globals()[name] = value
    return value
