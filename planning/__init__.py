"""OMPL adapters and planning: state spaces, validity and motion validators, planners, ``plan``."""

from planning.cspace import ScenarioError, cspace_for
from planning.plan import PlanOptions, SeedError, plan
from planning.planners import PLANNERS, UnknownPlannerError, planner_spec
from planning.problem import Scenario
from planning.result import PlannerGraph, PlanResult, checked_planner_graph

__all__ = [
    "PLANNERS",
    "PlanOptions",
    "PlanResult",
    "PlannerGraph",
    "Scenario",
    "ScenarioError",
    "SeedError",
    "UnknownPlannerError",
    "checked_planner_graph",
    "cspace_for",
    "plan",
    "planner_spec",
]
