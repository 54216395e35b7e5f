"""``plan``: solve a scenario with a registered OMPL planner, the entry point of users and the CLI.

``plan`` resolves the scenario's robot kind through the registry
(``robot_kinds``), builds its C-space (checking the start and goal), and
hands the C-space to the OMPL-level ``motionlab.planning.ompl.solve.solve``,
which knows nothing of robots. Seeds and determinism are explained there.
"""

from __future__ import annotations

from collections.abc import Mapping

from motionlab.geometry.errors import InputError
from motionlab.planning.cspace.protocol import CSpace
from motionlab.planning.ompl.options import PlanOptions, StateChecker
from motionlab.planning.ompl.planner_params import ParamValue
from motionlab.planning.ompl.planners import planner_spec
from motionlab.planning.ompl.solve import solve, validate_budget
from motionlab.planning.problem import Scenario
from motionlab.planning.result import PlanResult
from motionlab.scenarios.problems.robot_kinds import cspace_for, kind_of


def scenario_cspace(scenario: Scenario, state_checker: StateChecker = "compiled") -> CSpace:
    """The C-space ``plan`` uses for ``scenario``: its kind's compiled checks, or the fcl baseline.

    Raises
    ------
    ScenarioError
        If the start or goal is invalid (the message says what collides).
    InputError
        If ``state_checker`` is ``"fcl"`` for a robot kind that has no fcl C-space.
    """
    cspace = cspace_for(scenario)
    if state_checker == "fcl":
        fcl_cspace = kind_of(scenario).fcl_cspace
        if fcl_cspace is None:
            raise InputError("state_checker: 'fcl' is available for disk fleets only")
        cspace = fcl_cspace(scenario)
    return cspace


def plan(
    scenario: Scenario,
    planner: str = "rrtconnect",
    time_limit: float = 5.0,
    seed: int | None = None,
    shortcut: bool = False,
    options: PlanOptions = PlanOptions(),
    params: Mapping[str, ParamValue] | None = None,
) -> PlanResult:
    """Plan a collision-free path for ``scenario`` with the registered ``planner``.

    Parameters
    ----------
    scenario
        The problem; its start and goal must be valid.
    planner
        A name from ``motionlab.planning.PLANNERS``.
    time_limit
        Budget in seconds. Feasible planners stop at their first solution;
        optimizing planners (``prmstar``, ``lazyprmstar``) use the whole budget.
    seed
        Seeds OMPL and the free-space sampler (see ``motionlab.planning.ompl.solve``).
    shortcut
        Simplify the path with OMPL's ``PathSimplifier.simplifyMax`` and re-verify
        it exactly; an unverifiable simplification is discarded (logged).
    options
        Motion checking, sampling, recording and check-budget options.
    params
        OMPL parameters of the planner by name, e.g. ``{"range": 0.3}``;
        an unknown name is an error listing the planner's parameters.

    Returns
    -------
    PlanResult
        The path (empty when no exact solution was found) and its metrics.

    Raises
    ------
    InputError
        Bad budget, seed or options, an unknown planner (``UnknownPlannerError``),
        or an invalid start/goal (``ScenarioError``, the message says what collides).
    SeedError
        A different seed than the one this process's OMPL was seeded with.
    Exception
        Whatever a C-space callback raised during the solve, re-raised here.
    """
    planner_spec(planner)
    validate_budget(time_limit, seed)
    cspace = scenario_cspace(scenario, options.state_checker)
    return solve(cspace, scenario.start, scenario.goal, planner, time_limit, seed, shortcut, options, name=scenario.name, params=params)
