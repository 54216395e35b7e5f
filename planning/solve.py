"""``plan``: solve a scenario with a registered OMPL planner and measure the result.

Seeds and determinism
---------------------
OMPL seeds its random generators once per process: ``ompl.util.RNG.setSeed``
only takes effect before the first sampler is created. ``plan`` therefore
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
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.validation import GeometryInputError, positive_float
from motionlab.planning._ompl import ob, og, ou
from motionlab.planning.cspace import CSpace, cspace_for
from motionlab.planning.fcl_disk_checker import FclDiskFleetCSpace
from motionlab.planning.ompl_adapters import (
    CallbackErrorTrap,
    CheckCounters,
    CSpaceValidityChecker,
    ExactMotionValidator,
    FreeSpaceSampler,
)
from motionlab.planning.planners import PlannerSpec, planner_spec
from motionlab.planning.problem import Scenario
from motionlab.planning.result import PlanResult, checked_planner_graph
from motionlab.planning.timed_solve import timed_solve
from motionlab.robots.disk_fleet import DiskFleet

logger = logging.getLogger(__name__)

MotionCheck = Literal["exact", "discrete"]
StateChecker = Literal["compiled", "fcl"]


@dataclass(frozen=True)
class PlanOptions:
    """Options for ``plan`` beyond planner, budget and seed.

    Attributes
    ----------
    motion_check
        ``"exact"``: one continuous check per edge (no tunnelling).
        ``"discrete"``: OMPL's ``DiscreteMotionValidator`` checking states every ``resolution``.
    resolution
        Step between checked states of the discrete motion check, per robot (workspace units).
    free_space_sampler
        Sample only collision-free states (batch numpy rejection); None uses the planner's default.
    allow_approximate
        Return OMPL's approximate solutions (paths that end short of the goal) with ``exact=False``.
    record_graph
        Keep the planner's roadmap or tree in ``PlanResult.graph``.
    progress_interval
        Seconds between best-cost samples for optimizing planners.
    stop_at_first_solution
        End optimizing planners at their first solution too (for time-to-first benchmarks).
    state_checker
        ``"compiled"``: the C-space's own exact kernels. ``"fcl"``: a per-state
        python-fcl query (disk fleets only; the baseline of ``bench_validators``).
    """

    motion_check: MotionCheck = "exact"
    resolution: float = 0.01
    free_space_sampler: bool | None = None
    allow_approximate: bool = False
    record_graph: bool = False
    progress_interval: float = 0.05
    state_checker: StateChecker = "compiled"
    stop_at_first_solution: bool = False

    def __post_init__(self) -> None:
        if self.motion_check not in ("exact", "discrete"):
            raise GeometryInputError(f"motion_check: expected 'exact' or 'discrete', got {self.motion_check!r}")
        positive_float(self.resolution, "resolution")
        if self.state_checker not in ("compiled", "fcl"):
            raise GeometryInputError(f"state_checker: expected 'compiled' or 'fcl', got {self.state_checker!r}")
        positive_float(self.progress_interval, "progress_interval")
        for flag in ("allow_approximate", "record_graph", "stop_at_first_solution"):
            if not isinstance(getattr(self, flag), bool):
                raise GeometryInputError(f"{flag}: expected True or False, got {getattr(self, flag)!r}")
        if self.free_space_sampler is not None and not isinstance(self.free_space_sampler, bool):
            raise GeometryInputError(f"free_space_sampler: expected True, False or None, got {self.free_space_sampler!r}")


class SeedError(RuntimeError):
    """A second, different seed was requested in a process whose OMPL RNG is already seeded."""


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


def _validate_budget(time_limit: float, seed: int | None) -> None:
    if isinstance(time_limit, bool) or not isinstance(time_limit, (int, float)) or not math.isfinite(time_limit) or time_limit <= 0:
        raise GeometryInputError(f"time_limit: expected a positive number of seconds, got {time_limit!r}")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < 2**32):
        raise GeometryInputError(f"seed: expected an integer in [0, 2^32), got {seed!r}")


class _Setup:
    """The OMPL objects of one planning call, wired to a C-space."""

    def __init__(self, scenario: Scenario, cspace: CSpace, spec: PlannerSpec, options: PlanOptions, seed: int | None) -> None:
        self.counters = CheckCounters()
        self.trap = CallbackErrorTrap()
        self.cspace = cspace
        self._samplers: list[FreeSpaceSampler] = []
        use_sampler = spec.free_space_sampler if options.free_space_sampler is None else options.free_space_sampler
        if use_sampler:
            rng = np.random.default_rng(seed)
            self._sampler_rng = rng
            cspace.space.setStateSamplerAllocator(ob.StateSamplerAllocator(self._allocate_sampler))
        self.si = ob.SpaceInformation(cspace.space)
        self.validity = CSpaceValidityChecker(self.si, cspace, self.counters, self.trap)
        self.si.setStateValidityChecker(self.validity)
        self.motion_validator: ob.MotionValidator | None = None
        if options.motion_check == "exact":
            self.motion_validator = ExactMotionValidator(self.si, cspace, self.counters, self.trap)
            self.si.setMotionValidator(self.motion_validator)
        else:
            self.si.setStateValidityCheckingResolution(cspace.discrete_check_fraction(options.resolution))
        self.si.setup()
        self.pdef = ob.ProblemDefinition(self.si)
        start = ob.State(cspace.space)
        cspace.write_state(scenario.start, start())
        self.pdef.addStartState(start)
        goals = ob.GoalStates(self.si)  # copies each state it is given
        for q in cspace.goal_configurations(scenario.goal):
            goal = ob.State(cspace.space)
            cspace.write_state(q, goal())
            goals.addState(goal)
        self.pdef.setGoal(goals)
        # No objective is set from Python: a Python-constructed objective is a Boost.Python
        # wrapper whose every cost call (thousands per graph search) looks up a Python
        # override. Each planner then allocates OMPL's path-length objective in C++, with
        # an infinite cost threshold (stop at the first solution) for the non-star planners.
        self.planner = spec.create(self.si)
        self.planner.setProblemDefinition(self.pdef)
        self.planner.setup()

    def _allocate_sampler(self, space: ob.StateSpace) -> FreeSpaceSampler:
        sampler = FreeSpaceSampler(space, self.cspace, self._sampler_rng, self.counters, self.trap)
        self._samplers.append(sampler)  # OMPL holds a raw reference; keep the Python object alive
        return sampler

    def edge_checks(self) -> int:
        if self.motion_validator is not None:
            return self.counters.edge_checks
        return int(self.si.getCheckedMotionCount())

    def path_array(self, path: og.PathGeometric) -> NDArray[np.float64]:
        return np.array([self.cspace.to_array(path.getState(i)) for i in range(path.getStateCount())]).reshape(-1, self.cspace.dimension)

    def graph(self, record: bool) -> tuple[int, int, PlannerGraph | None]:
        """Roadmap or tree size, and the graph itself with its edges checked when ``record``."""
        data = ob.PlannerData(self.si)
        self.planner.getPlannerData(data)
        n = data.numVertices()
        if not record:
            return n, data.numEdges(), None
        vertices = np.array([self.cspace.to_array(data.getVertex(v).getState()) for v in range(n)]).reshape(-1, self.cspace.dimension)
        edges = []
        for v in range(n):
            out = ou.vectorUint()
            data.getEdges(v, out)
            edges.extend((v, int(w)) for w in out)
        graph = checked_planner_graph(self.cspace, vertices, np.array(edges, dtype=np.int64).reshape(-1, 2))
        return n, len(edges), graph


def _verify(cspace: CSpace, path: NDArray[np.float64]) -> bool:
    return all(cspace.is_valid(q) for q in path) and all(
        cspace.is_motion_valid(a, b) for a, b in zip(path[:-1], path[1:])
    )


def plan(
    scenario: Scenario,
    planner: str = "rrtconnect",
    time_limit: float = 5.0,
    seed: int | None = None,
    shortcut: bool = False,
    options: PlanOptions = PlanOptions(),
) -> PlanResult:
    """Plan a collision-free path for ``scenario`` with the registered ``planner``.

    Parameters
    ----------
    scenario
        The problem; its start and goal must be valid.
    planner
        A name from ``planning.PLANNERS``.
    time_limit
        Budget in seconds. Feasible planners stop at their first solution;
        optimizing planners (``prmstar``, ``lazyprmstar``) use the whole budget.
    seed
        Seeds OMPL and the free-space sampler; see the module notes on determinism.
    shortcut
        Simplify the path with OMPL's ``PathSimplifier.simplifyMax`` and re-verify
        it exactly; an unverifiable simplification is discarded (logged).
    options
        Motion checking, sampling and recording options.

    Returns
    -------
    PlanResult
        The path (empty when no exact solution was found) and its metrics.

    Raises
    ------
    GeometryInputError
        Bad budget, seed or options, or an invalid start/goal (the message says what collides).
    UnknownPlannerError
        ``planner`` is not registered.
    Exception
        Whatever a C-space callback raised during the solve, re-raised here.
    """
    spec = planner_spec(planner)
    _validate_budget(time_limit, seed)
    cspace = cspace_for(scenario)
    if options.state_checker == "fcl":
        if not isinstance(scenario.robot, DiskFleet):
            raise GeometryInputError("state_checker: 'fcl' is available for disk fleets only")
        cspace = FclDiskFleetCSpace(scenario)
    _seed_ompl_once(seed)
    setup = _Setup(scenario, cspace, spec, options, seed)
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

    solution = setup.pdef.getSolutionPath() if setup.pdef.hasSolution() else None
    exact = bool(setup.pdef.hasExactSolution()) and solution is not None
    solved = solution is not None and (exact or options.allow_approximate)
    empty = np.zeros((0, cspace.dimension))
    raw_path, path, simplify_time = empty, empty, 0.0
    verified = False
    if solved:
        raw_path = setup.path_array(solution)
        path, verified = raw_path, _verify(cspace, raw_path)
        if options.motion_check == "exact" and not verified:
            raise RuntimeError(f"{planner} returned a path that fails the exact check it was planned with")
        if shortcut:
            t0 = time.perf_counter()
            og.PathSimplifier(setup.si).simplifyMax(solution)
            simplify_time = time.perf_counter() - t0
            simplified = setup.path_array(solution)
            setup.trap.reraise()
            if _verify(cspace, simplified):
                path, verified = simplified, True
            else:
                logger.warning("%s: shortcut path failed exact re-verification; keeping the raw path", planner)
        if not verified:
            logger.warning("%s: the path clips an obstacle between discretely checked states", planner)
    raw_length = cspace.path_length(raw_path) if solved else math.nan
    first = record.first if (solved and record.first is not None) else (math.nan, math.nan)
    vertices, edges, graph = setup.graph(options.record_graph)
    return PlanResult(
        planner=planner,
        scenario=scenario.name,
        seed=seed,
        path=path,
        raw_path=raw_path,
        solved=solved,
        exact=exact and solved,
        verified=verified,
        time_to_first_solution_s=first[0],
        total_time_s=record.total_s,
        simplify_time_s=simplify_time,
        first_solution_cost=first[1],
        final_cost=raw_length,
        length=cspace.path_length(path) if solved else math.nan,
        raw_length=raw_length,
        min_clearance=cspace.path_clearance(path) if solved else math.nan,
        smoothness_rad=cspace.path_turning(path) if solved else math.nan,
        roadmap_vertices=vertices,
        roadmap_edges=edges,
        state_checks=setup.counters.state_checks,
        edge_checks=setup.edge_checks(),
        sampled_states=setup.counters.sampled_states,
        progress=record.samples if solved else (),
        graph=graph,
    )
