"""Planning: C-spaces, OMPL behind ``ompl/``, C-obstacle and C-space grids, the lattice search, bug algorithms.

Subpackages: ``cspace`` (the plain-Python C-space protocol and the robots'
C-spaces), ``ompl`` (the only code that touches OMPL), ``cobstacles``,
``lattice``, ``bug`` and ``gripper``. The names below are imported on first
use (PEP 562), so code that only needs the OMPL-free parts does not load OMPL.
The scenario-level ``plan`` is ``motionlab.plan`` (``motionlab.scenarios.problems.plan``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from motionlab.geometry.lazy import lazy_exports

_EXPORTS = {
    "CSpace": "motionlab.planning.cspace.protocol",
    "PLANNERS": "motionlab.planning.ompl.planners",
    "PlanOptions": "motionlab.planning.ompl.options",
    "PlanResult": "motionlab.planning.result",
    "PlannerGraph": "motionlab.planning.result",
    "Scenario": "motionlab.planning.problem",
    "checked_planner_graph": "motionlab.planning.result",
    "planner_spec": "motionlab.planning.ompl.planners",
    "solve": "motionlab.planning.ompl.solve",
}

__all__ = sorted(_EXPORTS)

if TYPE_CHECKING:
    from motionlab.planning.cspace.protocol import CSpace
    from motionlab.planning.ompl.options import PlanOptions
    from motionlab.planning.ompl.planners import PLANNERS, planner_spec
    from motionlab.planning.ompl.solve import solve
    from motionlab.planning.problem import Scenario
    from motionlab.planning.result import PlannerGraph, PlanResult, checked_planner_graph


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
