"""``solve``: plan on a C-space with a registered OMPL planner and measure the result.

``solve`` knows nothing of robots or scenarios: it takes any ``CSpace``, a
start and a goal, builds the OMPL state space from the C-space's topology
(``spaces``), wires the adapters, runs the timed solve and turns OMPL's
answer into a ``PlanResult``. The scenario-level ``plan``
(``motionlab.scenarios.problems.plan``) picks the C-space of a scenario and
calls it.

Seeds and determinism
---------------------
OMPL seeds its random generators once per process: ``ompl.util.RNG.setSeed``
only takes effect before the first sampler is created. ``solve`` therefore
seeds OMPL the first time it is called in a process and refuses a different
seed later (``SeedError``). Run each seeded plan in a fresh process, as the CLI
and the benchmark runner (``motionlab bench``) do. The batch
free-space sampler draws from a ``numpy.random.Generator`` seeded with the
same seed.

Given a seed, a planner that stops at its first solution before the budget
runs out (``rrt``, ``rrtconnect``) returns the same path in every fresh
process. ``prm`` and ``prmstar`` check for solutions in a second thread, and
the optimizing planners stop on a wall-clock budget, so their results can
vary with timing even under a fixed seed.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass

import numpy as np

from motionlab.geometry.errors import InputError, PlanningError, SeedError
from motionlab.geometry.types import Array
from motionlab.planning.cspace.protocol import CSpace
from motionlab.planning.ompl import ob, og, ou
from motionlab.planning.ompl.adapters import (
    CallbackErrorTrap,
    CheckCounters,
    CSpaceValidityChecker,
    ExactMotionValidator,
    FreeSpaceSampler,
)
from motionlab.planning.ompl.options import PlanOptions
from motionlab.planning.ompl.planners import PlannerSpec, planner_spec
from motionlab.planning.ompl.spaces import OmplSpace
from motionlab.planning.ompl.timed_solve import SolveRecord, timed_solve
from motionlab.planning.result import PlannerGraph, PlanResult, checked_planner_graph

logger = logging.getLogger(__name__)

_process_seed: list[int] = []


def _seed_ompl_once(seed: int | None) -> None:
    if seed is None:
        return
    if not _process_seed:
        ou.RNG.setSeed(seed)
        _process_seed.append(seed)
    elif _process_seed[0] != seed:
        raise SeedError(
            f"seed: OMPL was seeded with {_process_seed[0]} in this process and cannot be reseeded to {seed}; "
            "run each seeded plan in a fresh process, as `motionlab plan` and `motionlab bench` do"
        )


def validate_budget(time_limit: float, seed: int | None) -> None:
    """Raise ``InputError`` unless ``time_limit`` is a positive number of seconds and ``seed`` is None or in [0, 2^32)."""
    if isinstance(time_limit, bool) or not isinstance(time_limit, (int, float)) or not math.isfinite(time_limit) or time_limit <= 0:
        raise InputError(f"time_limit: expected a positive number of seconds, got {time_limit!r}")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < 2**32):
        raise InputError(f"seed: expected an integer in [0, 2^32), got {seed!r}")


class _Setup:
    """The OMPL objects of one planning call, wired to a C-space."""

    def __init__(self, cspace: CSpace, start: Array, goal: Array, spec: PlannerSpec, options: PlanOptions, seed: int | None) -> None:
        self.counters = CheckCounters()
        self.trap = CallbackErrorTrap()
        self.cspace = cspace
        self.space = OmplSpace(cspace.topology)
        self._samplers: list[FreeSpaceSampler] = []
        use_sampler = spec.free_space_sampler if options.free_space_sampler is None else options.free_space_sampler
        if use_sampler:
            self._sampler_rng = np.random.default_rng(seed)
            self.space.space.setStateSamplerAllocator(ob.StateSamplerAllocator(self._allocate_sampler))
        self.si = ob.SpaceInformation(self.space.space)
        self.validity = CSpaceValidityChecker(self.si, cspace, self.space, self.counters, self.trap)
        self.si.setStateValidityChecker(self.validity)
        self.motion_validator: ob.MotionValidator | None = None
        if options.motion_check == "exact":
            self.motion_validator = ExactMotionValidator(self.si, cspace, self.space, self.counters, self.trap)
            self.si.setMotionValidator(self.motion_validator)
        else:
            self.si.setStateValidityCheckingResolution(self.space.discrete_check_fraction(options.resolution))
        self.si.setup()
        self.pdef = ob.ProblemDefinition(self.si)
        self.pdef.addStartState(self._state(start))
        goals = ob.GoalStates(self.si)  # copies each state it is given
        for q in cspace.goal_configurations(goal):
            goals.addState(self._state(q))
        self.pdef.setGoal(goals)
        # No objective is set from Python: a Python-constructed objective is a Boost.Python
        # wrapper whose every cost call (thousands per graph search) looks up a Python
        # override. Each planner then allocates OMPL's path-length objective in C++, with
        # an infinite cost threshold (stop at the first solution) for the non-star planners.
        self.planner = spec.create(self.si)
        self.planner.setProblemDefinition(self.pdef)
        self.planner.setup()

    def _state(self, q: Array) -> ob.State:
        state = ob.State(self.space.space)
        self.space.write_state(q, state())
        return state

    def _allocate_sampler(self, state_space: ob.StateSpace) -> FreeSpaceSampler:
        sampler = FreeSpaceSampler(state_space, self.cspace, self.space, self._sampler_rng, self.counters, self.trap)
        self._samplers.append(sampler)  # OMPL holds a raw reference; keep the Python object alive
        return sampler

    def edge_checks(self) -> int:
        if self.motion_validator is not None:
            return self.counters.edge_checks
        return int(self.si.getCheckedMotionCount())

    def path_array(self, path: og.PathGeometric) -> Array:
        return np.array([self.space.to_array(path.getState(i)) for i in range(path.getStateCount())]).reshape(-1, self.space.dimension)

    def graph(self, record: bool) -> tuple[int, int, PlannerGraph | None]:
        """Roadmap or tree size, and the graph itself with its edges checked when ``record``."""
        data = ob.PlannerData(self.si)
        self.planner.getPlannerData(data)
        n = data.numVertices()
        if not record:
            return n, data.numEdges(), None
        vertices = np.array([self.space.to_array(data.getVertex(v).getState()) for v in range(n)]).reshape(-1, self.space.dimension)
        edges = []
        for v in range(n):
            out = ou.vectorUint()
            data.getEdges(v, out)
            edges.extend((v, int(w)) for w in out)
        graph = checked_planner_graph(self.cspace, vertices, np.array(edges, dtype=np.int64).reshape(-1, 2))
        return n, len(edges), graph


def _verify(cspace: CSpace, path: Array) -> bool:
    return all(cspace.is_valid(q) for q in path) and all(
        cspace.is_motion_valid(a, b) for a, b in zip(path[:-1], path[1:])
    )


@dataclass(frozen=True)
class _Paths:
    """What a solve returned: the raw and final paths, whether the final one passes the exact check, shortcut time."""

    solved: bool
    exact: bool
    raw: Array
    final: Array
    verified: bool
    simplify_s: float


def _returned_paths(setup: _Setup, planner: str, shortcut: bool, options: PlanOptions) -> _Paths:
    """The planner's path, verified exactly, then shortcut and re-verified when asked for."""
    solution = setup.pdef.getSolutionPath() if setup.pdef.hasSolution() else None
    exact = bool(setup.pdef.hasExactSolution()) and solution is not None
    solved = solution is not None and (exact or options.allow_approximate)
    empty = np.zeros((0, setup.space.dimension))
    if not solved:
        return _Paths(False, False, empty, empty, False, 0.0)
    raw = setup.path_array(solution)
    path, verified, simplify_s = raw, _verify(setup.cspace, raw), 0.0
    if options.motion_check == "exact" and not verified:
        raise PlanningError(f"{planner} returned a path that fails the exact check it was planned with")
    if shortcut:
        t0 = time.perf_counter()
        og.PathSimplifier(setup.si).simplifyMax(solution)
        simplify_s = time.perf_counter() - t0
        simplified = setup.path_array(solution)
        setup.trap.reraise()
        if _verify(setup.cspace, simplified):
            path, verified = simplified, True
        else:
            logger.warning("%s: shortcut path failed exact re-verification; keeping the raw path", planner)
    if not verified:
        logger.warning("%s: the path clips an obstacle between discretely checked states", planner)
    return _Paths(True, exact, raw, path, verified, simplify_s)


def _measured(setup: _Setup, paths: _Paths, record: SolveRecord, planner: str, name: str, seed: int | None, options: PlanOptions) -> PlanResult:
    """The ``PlanResult`` of a finished solve: paths, times, path metrics, graph size and check counts."""
    cspace, solved = setup.cspace, paths.solved
    raw_length = cspace.path_length(paths.raw) if solved else math.nan
    first = record.first if (solved and record.first is not None) else (math.nan, math.nan)
    vertices, edges, graph = setup.graph(options.record_graph)
    return PlanResult(
        planner=planner,
        scenario=name,
        seed=seed,
        path=paths.final,
        raw_path=paths.raw,
        solved=solved,
        exact=paths.exact and solved,
        verified=paths.verified,
        time_to_first_solution_s=first[0],
        total_time_s=record.total_s,
        simplify_time_s=paths.simplify_s,
        first_solution_cost=first[1],
        final_cost=raw_length,
        length=cspace.path_length(paths.final) if solved else math.nan,
        raw_length=raw_length,
        min_clearance=cspace.path_clearance(paths.final) if solved else math.nan,
        smoothness_rad=cspace.path_turning(paths.final) if solved else math.nan,
        roadmap_vertices=vertices,
        roadmap_edges=edges,
        state_checks=setup.counters.state_checks,
        edge_checks=setup.edge_checks(),
        sampled_states=setup.counters.sampled_states,
        progress=record.samples if solved else (),
        graph=graph,
    )


def solve(
    cspace: CSpace,
    start: Array,
    goal: Array,
    planner: str = "rrtconnect",
    time_limit: float = 5.0,
    seed: int | None = None,
    shortcut: bool = False,
    options: PlanOptions = PlanOptions(),
    name: str = "cspace",
) -> PlanResult:
    """Plan a collision-free path in ``cspace`` from ``start`` to ``goal`` with the registered ``planner``.

    Parameters
    ----------
    cspace
        Any ``CSpace``; ``start`` and ``goal`` must be valid in it
        (``motionlab.planning.cspace.protocol.require_valid_endpoints``).
    start, goal
        (d,) configurations; the goal may be partial where the C-space's
        ``goal_configurations`` completes it (a free heading).
    planner
        A name from ``motionlab.planning.ompl.planners.PLANNERS``.
    time_limit
        Budget in seconds. Feasible planners stop at their first solution;
        optimizing planners (``prmstar``, ``lazyprmstar``) use the whole budget.
    seed
        Seeds OMPL and the free-space sampler; see the module notes on determinism.
    shortcut
        Simplify the path with OMPL's ``PathSimplifier.simplifyMax`` and re-verify
        it exactly; an unverifiable simplification is discarded (logged).
    options
        Motion checking, sampling and recording options (``state_checker`` is not read here).
    name
        The problem's name in the result (``PlanResult.scenario``).

    Returns
    -------
    PlanResult
        The path (empty when no exact solution was found) and its metrics.

    Raises
    ------
    InputError
        Bad budget, seed or options (``UnknownPlannerError`` for an unknown planner).
    SeedError
        A different seed than the one this process's OMPL was seeded with.
    Exception
        Whatever a C-space callback raised during the solve, re-raised here.
    """
    spec = planner_spec(planner)
    validate_budget(time_limit, seed)
    if options.motion_check == "discrete" and cspace.discrete_motion_refusal is not None:
        raise InputError(cspace.discrete_motion_refusal)
    _seed_ompl_once(seed)
    setup = _Setup(cspace, np.asarray(start, dtype=float), np.asarray(goal, dtype=float), spec, options, seed)
    record = timed_solve(
        setup.planner,
        setup.pdef,
        spec.optimizing,
        float(time_limit),
        options.progress_interval,
        setup.trap,
        stop_at_first_solution=options.stop_at_first_solution,
    )
    setup.trap.reraise()
    paths = _returned_paths(setup, planner, shortcut, options)
    return _measured(setup, paths, record, planner, name, seed, options)
