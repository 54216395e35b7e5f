"""``plan``: solve a scenario, or any C-space, with a registered planner; the entry point of users and the CLI.

For a scenario, ``plan`` resolves its robot kind through the registry
(``robot_kinds``), builds its C-space (checking the start and goal), and
hands the C-space to the OMPL-level ``motionlab.planning.ompl.solve.solve``,
which knows nothing of robots. A user's C-space goes to ``solve`` directly.
Seeds and determinism are explained there.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Mapping

from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import described
from motionlab.planning.cspace.protocol import CSpace, full_cspace
from motionlab.planning.ompl.options import PlanOptions, StateChecker
from motionlab.planning.ompl.planner_params import ParamValue
from motionlab.planning.ompl.planners import planner_spec
from motionlab.planning.ompl.solve import solve, validate_request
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
    problem: Scenario | CSpace,
    planner: str = "rrtconnect",
    time_limit: float = 5.0,
    seed: int | None = None,
    shortcut: bool = False,
    options: PlanOptions = PlanOptions(),
    params: Mapping[str, ParamValue] | None = None,
    *,
    start: Array | None = None,
    goal: Array | None = None,
) -> PlanResult:
    """Plan a collision-free path for a scenario, or in any C-space from ``start`` to ``goal``.

    Parameters
    ----------
    problem
        A ``Scenario`` (its start and goal must be valid), or any object with
        the ``CSpace`` members (``motionlab.planning.cspace.protocol``), with
        ``start`` and ``goal`` given.
    planner
        A name from ``motionlab.PLANNERS``, one added with ``register_planner``,
        or an OMPL geometric planner class such as ``"RRTstar"``.
    time_limit
        Budget in seconds, set-up excluded. Feasible planners stop at their
        first solution; optimizing planners (``prmstar``, ``lazyprmstar``) use
        the whole budget unless ``options.stop_at_first_solution``.
    seed
        Seeds OMPL and the samplers: the first seeded plan of a process only
        (see ``motionlab.planning.ompl.solve``; ``plan_isolated`` runs one in a fresh process).
    shortcut
        Simplify the path with OMPL's ``PathSimplifier`` and re-verify it
        exactly; an unverifiable simplification is discarded (logged).
    options
        Motion checking, sampling, recording and check-budget options.
    params
        OMPL parameters of the planner by name, e.g. ``{"range": 0.3}``;
        an unknown name is an error listing the planner's parameters.
    start, goal
        (d,) configurations, for a C-space ``problem`` only.

    Returns
    -------
    PlanResult
        The verified path (empty when none was found) and its metrics.

    Raises
    ------
    InputError
        A ``problem`` that is neither a ``Scenario`` nor a C-space (a scenario's name included: resolve it
        first), bad budget, seed, options or parameters, an unknown planner
        (``UnknownPlannerError``), a missing or extra start/goal, or an
        invalid start/goal (``ScenarioError``, the message says what collides).
    SeedError
        A second seeded plan in this process.
    Exception
        Whatever a C-space callback raised during the solve, re-raised here.
    """
    planner_spec(planner)
    validate_request(time_limit, seed, shortcut, options)
    if isinstance(problem, Scenario):
        if start is not None or goal is not None:
            raise InputError("start, goal: a scenario has its own start and goal; pass them only with a C-space")
        built = time.perf_counter()
        cspace = scenario_cspace(problem, options.state_checker)
        built_s = time.perf_counter() - built
        result = solve(cspace, problem.start, problem.goal, planner, time_limit, seed, shortcut, options, name=problem.name, params=params)
        return dataclasses.replace(result, setup_s=result.setup_s + built_s)  # building the C-space is set-up too
    if not isinstance(problem, CSpace):  # a scenario's name, say: checked before start and goal, which it cannot have
        try:
            full_cspace(problem)  # names the members it lacks
        except InputError as error:
            raise InputError(f"{error}; or a Scenario (builtin_scenario, load_scenario, resolve_scenario), not {described(problem)}") from None
    if start is None or goal is None:
        raise InputError("start, goal: planning in a C-space needs both start= and goal= configurations")
    return solve(problem, start, goal, planner, time_limit, seed, shortcut, options, name=type(problem).__name__, params=params)
