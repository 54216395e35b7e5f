"""``solve``: plan on a C-space with a registered OMPL planner and measure the result.

``solve`` knows nothing of robots or scenarios: it takes any ``CSpace``, a
start and a goal, builds the OMPL state space from the C-space's topology
(``spaces``), wires the adapters, runs the timed solve and turns OMPL's
answer into a ``PlanResult``. The scenario-level ``plan``
(``motionlab.scenarios.problems.plan``) picks the C-space of a scenario and
calls it.

The budget
----------
Everything that is not planning happens before the clock starts and is
reported as ``setup_s``: building the OMPL objects, the self-tests of the
fast state access, and compiling (or loading from numba's cache) every
kernel the callbacks use, each called once on the start state. The clock is
a C++ termination condition, so the solve ends within one planner iteration
of ``time_limit``. A check budget (``PlanOptions.iterations``) ends it after
that many collision checks instead, which does not depend on machine load.

Solved means verified
---------------------
A path is reported as solved only when it passes the C-space's exact checks
(``motionlab.planning.cspace.verification``). OMPL's discrete motion check can
return a path that clips an obstacle between the states it checked; that
path comes back unsolved, as ``unverified_path`` with its ``first_collision``.

Seeds and determinism
---------------------
OMPL seeds its random generators once per process: ``ompl.util.RNG.setSeed``
only takes effect before the first sampler is created. ``solve`` therefore
seeds OMPL for the first seeded plan of a process and refuses every later
seeded plan (``SeedError``), the same seed included, since OMPL's generators
have moved on and the result would differ from a fresh process's. Run each
seeded plan in a fresh process: ``plan_isolated`` does so from Python, and
the CLI and the benchmark runner (``motionlab bench``) do so too. The batch free-space
sampler draws from a ``numpy.random.Generator`` seeded with the same seed.

Given a seed and a check budget, every planner except PRM and PRM* makes the
same checks and returns the same path on a busy and an idle machine; with a
time budget that holds for planners that stop at their first solution well
before the budget ends (``rrt``, ``rrtconnect``, ``lazyprmstar`` asked to
stop there). PRM and PRM* switch between growing and expanding their roadmap
on OMPL's own wall-clock schedule, so their results can vary with timing.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from motionlab.geometry.errors import InputError, SeedError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import described, numeric_array, short_repr
from motionlab.planning.cspace.metric import topology_path_length
from motionlab.planning.cspace.protocol import CSpace, FullCSpace, cut_short_when, full_cspace, length_value, require_valid_endpoints
from motionlab.planning.cspace.topology import RealVectorBlock
from motionlab.planning.cspace.verification import Collision, first_collision
from motionlab.planning.ompl import ob, og, ou
from motionlab.planning.ompl.adapters import LARGEST_BATCH, Checks, FreeSpaceSampler
from motionlab.planning.ompl.compiled_checks import SAMPLED_STATES
from motionlab.planning.ompl.first_connection import RoadmapConnectivity
from motionlab.planning.ompl.options import MAX_STATES_PER_EDGE, PlanOptions, validate_budget
from motionlab.planning.ompl.planner_params import ParamValue, effective_params
from motionlab.planning.ompl.planners import UNCOUNTED_GRAPH_CLASSES, PlannerSpec, cannot_plan, planner_spec
from motionlab.planning.ompl.progress import BestCostWatch
from motionlab.planning.ompl.python_planners import GOAL_TOLERANCE, PlanningProblem, run_python_planner
from motionlab.planning.ompl.python_overrides import detach_python_overrides
from motionlab.planning.ompl.quiet import ompl_silenced
from motionlab.planning.ompl.spaces import OmplSpace
from motionlab.planning.ompl.state_memory import StateMemory
from motionlab.planning.ompl.termination import Stopper
from motionlab.planning.ompl.timed_solve import SolveRecord, timed_solve
from motionlab.planning.result import PlannerGraph, PlanResult, checked_planner_graph

logger = logging.getLogger(__name__)

_process_seed: list[int] = []


def validate_request(time_limit: float, seed: int | None, shortcut: bool, options: PlanOptions) -> None:
    """Raise ``InputError`` naming the argument unless the budget and seed are valid (``validate_budget``),
    ``shortcut`` is True or False and ``options`` is a ``PlanOptions``."""
    validate_budget(time_limit, seed)
    if not isinstance(shortcut, (bool, np.bool_)):
        raise InputError(f"shortcut: expected True or False, got {short_repr(shortcut)}")
    if not isinstance(options, PlanOptions):
        raise InputError(f"options: expected a PlanOptions, got {type(options).__name__}")


def _seed_ompl_once(seed: int | None) -> None:
    """Seed OMPL for the first seeded plan of the process; refuse any later seeded plan.

    OMPL seeds its generators once per process and they advance with every
    plan, so a second plan with any seed, the same one included, would not
    repeat what that seed gave in a fresh process.
    """
    if seed is None:
        return
    if _process_seed:
        raise SeedError(
            f"seed: this process already ran a plan seeded with {_process_seed[0]}, and OMPL's generators cannot be "
            f"reseeded, so seed {seed} would not give what it gives in a fresh process; use plan_isolated, "
            "or run each seeded plan in a fresh process, as `motionlab plan` and `motionlab bench` do"
        )
    # OMPL logs an error when some generator was made before the seed (the probe ``planner_spec`` builds of an
    # OMPL class named by the user makes one). The seed still governs every generator made after it, which
    # includes all of this plan's, so that message would only alarm.
    with ompl_silenced():
        ou.RNG.setSeed(seed)
    _process_seed.append(seed)


def _check_resolution(space: OmplSpace, resolution: float) -> float:
    """OMPL's segment fraction for a discrete check every ``resolution``, refused when out of range."""
    fraction = space.discrete_check_fraction(resolution)
    longest = max((f.extent for f in space.topology if isinstance(f, RealVectorBlock)), default=0.0)
    if not 0.0 < fraction < 1.0:
        raise InputError(f"resolution: expected a step in (0, {longest:g}) for this space, got {resolution:g}")
    if 1.0 / fraction > MAX_STATES_PER_EDGE:
        finest = longest / MAX_STATES_PER_EDGE
        raise InputError(
            f"resolution: {resolution:g} would check up to {1.0 / fraction:.3g} states per edge "
            f"(at most {MAX_STATES_PER_EDGE:,}); use a step of at least {finest:.3g}"
        )
    return fraction


WARM_UP_CALLS = 10
"""How often ``_Setup._warm_up`` runs each callback (state check, edge check, unchecked and free sampler batches)
before the clock. CPython specialises a function's bytecode only after it has run a few times (its adaptive
interpreter), so a callback first run inside the budget ran its first calls unspecialised. On ``crossing-open``,
whose solves make a few dozen calls, 10 calls each instead of one or two took the first solutions of ``prm``,
``rrt`` and ``rrtconnect`` to 0.84x, 0.90x and 0.97x (geometric means over two paired benchmark sweeps of its 50
evaluation problems; Klampt's, in the same sweeps, 0.96-1.00x), with the same draws and checks (README)."""


class _Setup:
    """The OMPL objects of one planning call, wired to a C-space, with every kernel compiled."""

    def __init__(
        self, cspace: FullCSpace, start: Array, goal: Array, spec: PlannerSpec, options: PlanOptions,
        seed: int | None, params: Mapping[str, ParamValue],
    ) -> None:
        self.cspace = cspace
        self.spec = spec
        self.start = start
        self.goals = _goal_configurations(cspace, goal)
        self.space = OmplSpace(cspace.topology)
        fraction = _check_resolution(self.space, options.resolution) if options.motion_check == "discrete" else None
        self.memory = StateMemory.for_space(self.space)
        self.stopper = Stopper(options.iterations)
        cut_short_when(cspace, lambda: self.stopper.expired)
        self._samplers: list[FreeSpaceSampler] = []
        self._spare_sampler: FreeSpaceSampler | None = None
        """The planner's first sampler, built before the clock starts (``_allocate_sampler``)."""
        self.sample_observers: list[Callable[[], None]] = []
        """Called after every sample our sampler hands OMPL (see ``progress``)."""
        self.sampler = spec.sampler if options.sampler is None else options.sampler
        self.reuse = spec.reuse.overridden(options) if self.sampler == "reuse" else None
        self.unchecked_lead = spec.unchecked_lead if options.unchecked_lead is None else options.unchecked_lead
        if self.sampler != "uniform":
            self._sampler_rng = np.random.default_rng(seed)
            self.space.space.setStateSamplerAllocator(ob.StateSamplerAllocator(self._allocate_sampler))
        self.si = ob.SpaceInformation(self.space.space)
        self.checks = Checks(self.si, cspace, self.memory, self.stopper)
        self.si.setStateValidityChecker(self.checks.validity)
        self.discrete = fraction is not None
        if fraction is None:
            self.si.setMotionValidator(self.checks.motion)
        else:
            self.si.setStateValidityCheckingResolution(fraction)
        self.si.setup()
        self.pdef = ob.ProblemDefinition(self.si)
        self.pdef.addStartState(self._state(start))
        goals = ob.GoalStates(self.si)  # copies each state it is given
        for q in self.goals:
            goals.addState(self._state(q))
        detach_python_overrides(goals)
        self.pdef.setGoal(goals)
        self.stops_at_first = not spec.optimizing or options.stop_at_first_solution
        # No objective is set from Python: a Python-built objective is a wrapper whose
        # every cost comparison in a graph search pays for a Python-override check.
        # Each planner allocates OMPL's path-length objective in C++ (with an infinite
        # cost threshold, stop at the first solution, for the non-star planners); the
        # star planners are stopped at their first solution by the monitors in solve.
        self.planner = spec.create(self.si, params)
        self.is_python = not isinstance(self.planner, ob.Planner)
        self.params: dict[str, str] = {}
        if not self.is_python:
            self.planner.setProblemDefinition(self.pdef)
            try:
                with ompl_silenced():  # a refusal is logged by OMPL and raised; the InputError below reports it
                    self.planner.setup()
            except RuntimeError as error:  # OMPL refuses the space (e.g. an informed sampler on a compound space)
                raise cannot_plan(spec.name, error) from None
            with ompl_silenced():  # reading BIT*'s deprecated parameters makes OMPL warn that they do nothing
                self.params = effective_params(self.planner)
        self._warm_up(start, self.sampler != "uniform")

    def _state(self, q: Array) -> ob.State:
        state = ob.State(self.space.space)
        self.memory.write(q, state())
        return state

    def _free_space_sampler(
        self, state_space: ob.StateSpace, rng: np.random.Generator, lead: int, batch: int = LARGEST_BATCH
    ) -> FreeSpaceSampler:
        """A free-space sampler on ``state_space`` drawing from ``rng``, its first ``lead`` draws unchecked, batches of at most ``batch``."""
        references = np.concatenate([self.start[None, :], self.goals])
        return FreeSpaceSampler(
            state_space, self.cspace, self.memory, rng, self.checks.buffers, self.stopper, references, self.reuse, self.sample_observers,
            lead=lead, batch=batch,
        )

    def _allocate_sampler(self, state_space: ob.StateSpace) -> FreeSpaceSampler:
        """The sampler OMPL asks for, on the planning generator: the one ``_warm_up`` built, the first time.

        The built-in planners are primed (``_prime``) and ask before the clock starts; an OMPL planner given
        by name (``RRTstar``, ``EST``, ...) asks inside its first ``solve``, on the clock, and building one
        costs about 0.17 ms (0.7 ms the first time in a process). Building it draws nothing, so the one
        built early draws what one built here would.
        """
        sampler = self._spare_sampler or self._free_space_sampler(state_space, self._sampler_rng, self.unchecked_lead)
        self._spare_sampler = None
        self._samplers.append(sampler)  # OMPL holds a raw reference; keep the Python object alive
        return sampler

    def _warm_up(self, start: Array, sampling: bool) -> None:
        """Pay every first-call cost before the clock starts, then zero the counters.

        The kernels compile (or load from numba's cache) on their first call;
        the checks are called through OMPL, so its C++-to-Python dispatch is
        warm too; a throwaway sampler on its own generator draws unchecked and
        free batches, so the first batches inside the budget find numpy and
        the kernels warm (the planner's generator is untouched); each of these
        runs ``WARM_UP_CALLS`` times; the planner's first sampler is built,
        unused, for ``_allocate_sampler``; and ``_prime`` runs the planner's
        own set-up.
        """
        with self.stopper.budget_paused():  # none of these checks is the solve's
            handle = self._state(start)
            state = handle()
            for _ in range(WARM_UP_CALLS):
                self.si.isValid(state)
                self.si.checkMotion(state, state)
            if self.is_python:  # a Python planner calls the C-space's own hooks, whose kernels compile on first use
                self.cspace.is_valid(start)
                self.cspace.is_motion_valid(start, start)
            if sampling:
                throwaway = self._free_space_sampler(self.space.space, np.random.default_rng(0), lead=WARM_UP_CALLS, batch=1)
                for _ in range(2 * WARM_UP_CALLS):  # the lead's draws one at a time, then as many free batches of one
                    throwaway.sampleUniform(state)
                self._spare_sampler = self._free_space_sampler(self.space.space, self._sampler_rng, self.unchecked_lead)
            self.stopper.reraise()
            if self.spec.resumable:
                self._prime()
        self.checks.buffers.counts[:] = 0

    def _prime(self) -> None:
        """Run a resumable planner's set-up inside ``solve`` with an already-terminated condition.

        A planner's first ``solve`` call takes its start and goal states and
        allocates its sampler and data structures before it looks at the
        condition, about 1 ms the first time in a process. A call whose
        condition has already fired does exactly that and returns; the
        approximate path it may leave is cleared. PRM adds one goal per call
        (and one more per roadmap phase, 0.05-0.1 s), so with many goal
        states (a free heading) most would arrive late: it is given one call
        per goal.
        """
        stop_now = ob.timedPlannerTerminationCondition(0.0)
        stop_now.terminate()
        for _ in range(len(self.goals) if self.spec.roadmap_phases else 1):
            self.planner.solve(stop_now)
        self.pdef.clearSolutionPaths()
        self.stopper.reraise()

    def cost(self, path: Array) -> float:
        """Length of a (k, d) path in the metric the planner plans and prices its solutions in.

        An OMPL planner: its state space's (``metric``), also when the C-space
        gives a ``distance`` of its own, so ``final_cost`` compares with the
        first solution's cost and the progress OMPL reports. A Python planner:
        the C-space's ``path_length``, through the hooks it plans with.
        """
        return _length(self.cspace, path) if self.is_python else topology_path_length(self.cspace.topology, path)

    def ompl_path(self, path: Array) -> og.PathGeometric:
        """``path`` (k, d) as an OMPL path on this space (for OMPL's simplifier)."""
        geometric = og.PathGeometric(self.si)
        for q in path:
            state = self._state(q)
            geometric.append(state())  # copies the state
        return geometric

    def graph(self, record: bool) -> tuple[int | None, int | None, PlannerGraph | None]:
        """Roadmap or tree size, and the graph itself with its edges checked when ``record``.

        Without ``record``, the PRM family is counted by its own milestone and
        edge counters (each edge twice, once per direction, as ``PlannerData``
        lists it): copying a 1 s roadmap into ``PlannerData`` just to count it
        took 60 ms, all of it after the budget. The ``UNCOUNTED_GRAPH_CLASSES``
        are not counted (None), and other planners are counted there.
        """
        if self.is_python:
            return 0, 0, None
        if not record and self.spec.ompl_name in UNCOUNTED_GRAPH_CLASSES:
            return None, None, None
        if not record and hasattr(self.planner, "milestoneCount") and hasattr(self.planner, "edgeCount"):  # SPARS has no edgeCount
            return int(self.planner.milestoneCount()), 2 * int(self.planner.edgeCount()), None
        data = ob.PlannerData(self.si)
        self.planner.getPlannerData(data)
        n = data.numVertices()
        if not record:
            return n, data.numEdges(), None
        vertices = np.array([self.memory.to_array(data.getVertex(v).getState()) for v in range(n)]).reshape(-1, self.space.dimension)
        edges: list[tuple[int, int]] = []
        for v in range(n):
            out = ou.vectorUint()
            data.getEdges(v, out)
            edges.extend((v, int(w)) for w in out)
        graph = checked_planner_graph(self.cspace, vertices, np.array(edges, dtype=np.int64).reshape(-1, 2))
        return n, len(edges), graph

    def path_array(self, path: og.PathGeometric) -> Array:
        states = [path.getState(i) for i in range(path.getStateCount())]  # held while their addresses are read
        return np.array([self.memory.to_array(s) for s in states]).reshape(-1, self.space.dimension)


@dataclass(frozen=True)
class _Paths:
    """What a solve returned: the raw and final paths, the exact check's verdict, shortcut time."""

    solved: bool
    exact: bool
    raw: Array
    final: Array
    verified: bool
    simplify_s: float
    unverified: Array
    collision: Collision | None


def _start_at_a_goal(setup: _Setup) -> _Paths | None:
    """The path of no motion when the start is a goal configuration (to ``GOAL_TOLERANCE``), checked exactly; else None.

    No planner is run: several OMPL planners (RRT*, LBTRRT, ...) never
    report a zero-length solution and spend the whole budget, and AIT* raises.
    """
    near = np.flatnonzero(np.all(np.abs(setup.goals - setup.start) <= GOAL_TOLERANCE, axis=1))
    if not len(near):
        return None
    path = np.array([setup.start, setup.goals[near[0]]])
    if first_collision(setup.cspace, path) is not None:
        return None
    empty = np.zeros((0, setup.space.dimension))
    return _Paths(True, True, path, path, True, 0.0, empty, None)


def _why_unverified(setup: _Setup, planner: str, options: PlanOptions) -> str:
    """What the warning about an unverified path adds: why an OMPL planner's own exact checks let it through."""
    if options.motion_check != "exact" or setup.is_python:
        return ""
    if setup.checks.edge_checks == 0:  # EIT*, for one, checks its edges by states of its own
        return f"; {planner} never called is_motion_valid: it checks edges by discrete states, which can miss thin obstacles"
    return "; the C-space passed it while planning: is_motion_valid(a, b) must not depend on the direction or the call"


def _ompl_solution(setup: _Setup) -> tuple[og.PathGeometric | None, bool]:
    """The OMPL planner's path, and whether it reaches the goal."""
    solution = setup.pdef.getSolutionPath() if setup.pdef.hasSolution() else None
    return solution, bool(setup.pdef.hasExactSolution()) and solution is not None


def _python_solution(setup: _Setup, path: Array | None) -> tuple[og.PathGeometric | None, bool]:
    """A Python planner's path as an OMPL path, and whether it runs from the start to a goal."""
    if path is None:
        return None, False
    reaches = bool(np.allclose(path[0], setup.start, rtol=0.0, atol=GOAL_TOLERANCE)) and bool(
        np.any(np.all(np.abs(setup.goals - path[-1]) <= GOAL_TOLERANCE, axis=1))
    )
    return setup.ompl_path(path), reaches


def _returned_paths(
    setup: _Setup, planner: str, solution: og.PathGeometric | None, exact: bool, shortcut: bool, options: PlanOptions, time_limit: float
) -> _Paths:
    """The planner's path checked exactly, then shortcut (within ``time_limit``) and re-checked when asked for."""
    empty = np.zeros((0, setup.space.dimension))
    if solution is None or not (exact or options.allow_approximate):
        return _Paths(False, False, empty, empty, False, 0.0, empty, None)
    raw = setup.path_array(solution)
    collision = first_collision(setup.cspace, raw)
    path, simplify_s = raw, 0.0
    if shortcut:
        t0 = time.perf_counter()
        og.PathSimplifier(setup.si).simplify(solution, float(time_limit))
        simplify_s = time.perf_counter() - t0
        setup.stopper.reraise()
        simplified = setup.path_array(solution)
        simplified_collision = first_collision(setup.cspace, simplified)
        if simplified_collision is None:
            path, collision = simplified, None
        else:
            logger.warning("%s: shortcut path failed exact re-verification; keeping the raw path", planner)
    if collision is not None:
        logger.warning("%s: the path fails the exact check (%s); not solved%s", planner, collision.what, _why_unverified(setup, planner, options))
        return _Paths(False, exact, raw, empty, False, simplify_s, path, collision)
    return _Paths(True, exact, raw, path, True, simplify_s, empty, None)


def _length(cspace: FullCSpace, path: Array) -> float:
    """``cspace.path_length(path)``, or ``InputError`` naming the hook unless it is a finite length >= 0."""
    return length_value(cspace.path_length(path), "path_length")


def _measured(
    setup: _Setup, paths: _Paths, record: SolveRecord, planner: str, name: str, seed: int | None, setup_s: float, options: PlanOptions,
) -> PlanResult:
    """The ``PlanResult`` of a finished solve: paths, times, path metrics, graph size and check counts."""
    solved = paths.solved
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
        final_cost=setup.cost(paths.raw) if solved else math.nan,
        length=_length(setup.cspace, paths.final) if solved else math.nan,
        raw_length=_length(setup.cspace, paths.raw) if solved else math.nan,
        min_clearance=setup.cspace.path_clearance(paths.final) if solved else math.nan,
        smoothness_rad=setup.cspace.path_turning(paths.final) if solved else math.nan,
        roadmap_vertices=vertices,
        roadmap_edges=edges,
        state_checks=setup.checks.state_checks,
        edge_checks=int(setup.si.getCheckedMotionCount()) if setup.discrete else setup.checks.edge_checks,
        sampled_states=int(setup.checks.buffers.counts[SAMPLED_STATES]),
        optimizing=setup.spec.optimizing and not setup.stops_at_first,
        setup_s=setup_s,
        params=setup.params,
        progress=record.samples if solved else (),
        unverified_path=paths.unverified,
        first_collision=paths.collision,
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
    params: Mapping[str, ParamValue] | None = None,
) -> PlanResult:
    """Plan a collision-free path in ``cspace`` from ``start`` to ``goal`` with the registered ``planner``.

    Parameters
    ----------
    cspace
        Any ``CSpace`` (``motionlab.planning.cspace.protocol``): its optional
        members default as ``full_cspace`` says; ``start`` and ``goal`` must be
        valid in it.
    start, goal
        (d,) configurations; the goal may be partial where the C-space's
        ``goal_configurations`` completes it (a free heading).
    planner
        A name from ``motionlab.planning.ompl.planners.PLANNERS``.
    time_limit
        Budget in seconds, set-up excluded (module notes). Feasible planners
        stop at their first solution; optimizing planners (``prmstar``,
        ``lazyprmstar``) use the whole budget unless
        ``options.stop_at_first_solution``. A shortcut step gets at most the
        same time again.
    seed
        Seeds OMPL and the free-space sampler; see the module notes on determinism.
    shortcut
        Simplify the path with OMPL's ``PathSimplifier`` and re-verify it
        exactly; an unverifiable simplification is discarded (logged).
    options
        Motion checking, sampling, recording and check-budget options
        (``state_checker`` is not read here).
    name
        The problem's name in the result (``PlanResult.scenario``).
    params
        OMPL parameters of the planner by name (e.g. ``{"range": 0.3}``),
        checked against the planner's own parameter list.

    Returns
    -------
    PlanResult
        The verified path (empty when none was found) and its metrics.

    Raises
    ------
    InputError
        Bad budget, seed, options or parameters (``UnknownPlannerError`` for an unknown planner).
    SeedError
        A different seed than the one this process's OMPL was seeded with.
    PlanningError
        A Python planner returned something that is not a (k, d) path.
    Exception
        Whatever a C-space callback raised during the solve, re-raised here.
    """
    spec = planner_spec(planner)
    validate_request(time_limit, seed, shortcut, options)
    seed = None if seed is None else int(seed)  # a numpy integer too: OMPL's RNG.setSeed takes a Python int only
    setup_start = time.perf_counter()
    full = full_cspace(cspace)
    if options.motion_check == "discrete" and full.discrete_motion_refusal is not None:
        raise InputError(full.discrete_motion_refusal)
    q_start, q_goal = _endpoint(start, "start", full), _endpoint(goal, "goal", full)
    require_valid_endpoints(full, name, q_start, q_goal)
    _seed_ompl_once(seed)
    setup = _Setup(full, q_start, q_goal, spec, options, seed, {} if params is None else params)
    clock_start = time.perf_counter()
    setup_s = clock_start - setup_start
    at_goal = _start_at_a_goal(setup)
    if at_goal is not None:
        return _measured(setup, at_goal, SolveRecord(True, 0.0, (0.0, 0.0), ((0.0, 0.0),)), planner, name, seed, setup_s, options)
    if setup.is_python:
        return _solve_python(setup, planner, float(time_limit), seed, shortcut, options, name, setup_s)
    connectivity, watch = _monitors(setup, options, clock_start)
    one_call = setup.stops_at_first or options.iterations is not None or (watch is not None and watch.reads_property and setup.sampler != "uniform")
    record = timed_solve(setup.planner, setup.pdef, setup.stopper, float(time_limit), one_call, options.progress_interval)
    setup.stopper.reraise()
    solution, exact = _ompl_solution(setup)
    paths = _returned_paths(setup, planner, solution, exact, shortcut, options, float(time_limit))
    return _measured(setup, paths, _with_monitors(record, connectivity, watch, setup.stops_at_first), planner, name, seed, setup_s, options)


def _solve_python(
    setup: _Setup, planner: str, time_limit: float, seed: int | None, shortcut: bool, options: PlanOptions, name: str, setup_s: float
) -> PlanResult:
    """Run a registered Python planner on the C-space's counted hooks and measure it like an OMPL one."""
    problem = PlanningProblem(setup.cspace, setup.start, setup.goals, np.random.default_rng(seed), time_limit, options.iterations)
    path, took = run_python_planner(setup.planner, problem, planner)
    solution, exact = _python_solution(setup, path)
    paths = _returned_paths(setup, planner, solution, exact, shortcut, options, time_limit)
    first = (took, setup.cost(paths.raw)) if paths.solved else None
    record = SolveRecord(paths.solved, took, first, () if first is None else (first,))
    setup.checks.buffers.counts[0], setup.checks.buffers.counts[1] = problem.state_checks, problem.edge_checks
    return _measured(setup, paths, record, planner, name, seed, setup_s, options)


def _endpoint(q: object, field: str, cspace: FullCSpace) -> Array:
    """``q`` as a (d,) float array, or ``InputError`` naming ``field`` (booleans and text too); NaN is allowed (a free heading)."""
    array = numeric_array(q, field).reshape(-1)
    if array.shape != (cspace.dimension,) or np.any(np.isinf(array)):
        raise InputError(f"{field}: expected {cspace.dimension} finite numbers, got {array.size} values")
    return array


def _goal_configurations(cspace: FullCSpace, goal: Array) -> Array:
    """The (k, d) goal states of ``goal``: ``cspace.goal_configurations(goal)``, checked, since a user's C-space may give its own.

    Raises
    ------
    InputError
        ``goal: ...`` if a NaN of the goal is left in (nothing completed it);
        ``goal_configurations: ...`` unless the answer is a (k, d) array of
        finite numbers, k >= 1, every row within the C-space's ``low`` and ``high``.
    """
    answer = cspace.goal_configurations(goal)
    goals = numeric_array(answer, "goal_configurations")
    d = len(goal)
    if goals.ndim != 2 or goals.shape[1] != d or len(goals) == 0:
        shape = described(answer) if goals.ndim == 0 else f"shape {goals.shape}"
        raise InputError(f"goal_configurations: expected an array of shape (k, {d}) with k >= 1, got {shape}")
    if not np.all(np.isfinite(goals)):
        if np.any(np.isnan(goal)):
            raise InputError(
                f"goal: expected finite numbers, got {short_repr(goal.tolist())}; a NaN is allowed only where the C-space "
                "completes the goal (the heading of an SE(2) goal)"
            )
        row = int(np.flatnonzero(~np.isfinite(goals).all(axis=1))[0])
        raise InputError(f"goal_configurations: expected finite numbers, got {short_repr(goals[row].tolist())} at row {row}")
    low, high = np.asarray(cspace.low, dtype=float), np.asarray(cspace.high, dtype=float)
    outside = np.flatnonzero(((goals < low) | (goals > high)).any(axis=1))
    if len(outside):
        row = int(outside[0])
        raise InputError(f"goal_configurations: expected configurations within low and high, got {short_repr(goals[row].tolist())} at row {row}")
    return goals


def _monitors(setup: _Setup, options: PlanOptions, clock_start: float) -> tuple[RoadmapConnectivity | None, BestCostWatch | None]:
    """The first-solution monitors that apply: PRM's roadmap connectivity, an optimizing planner's best cost."""
    connectivity = None
    if setup.spec.roadmap_phases:
        connectivity = setup.checks.watch_connectivity(setup.start, setup.goals, clock_start, stop_when_connected=setup.stops_at_first)
    watch = None
    if setup.spec.optimizing:
        watch = BestCostWatch.of(setup.planner, clock_start, options.progress_interval, setup.stops_at_first, setup.stopper)
        setup.pdef.setIntermediateSolutionCallback(ob.ReportIntermediateSolutionFn(watch.solution_reported))
        if watch.reads_property and setup.sampler != "uniform":
            setup.sample_observers.append(watch.observe)
    return connectivity, watch


def _with_monitors(
    record: SolveRecord, connectivity: RoadmapConnectivity | None, watch: BestCostWatch | None, stopped_at_first: bool
) -> SolveRecord:
    """``record`` with the first-solution time and cost samples the monitors saw (they see them earlier).

    The roadmap monitor knows when start and goal first connected, not the cost of the path then: when the
    planner went on optimizing after that (``stopped_at_first`` false), that cost is unknown (NaN), where
    the path the planner returned at the end would overstate how good its first solution was.

    The best-cost watch reads at most once per interval, so a better path found after its last read would
    be missing: the solve's own read at its end (the cost of the path returned) closes the samples then.
    """
    samples = record.samples
    if watch is not None and watch.samples:
        samples = tuple(watch.samples)
        if record.samples and record.samples[-1][1] < samples[-1][1]:
            samples += ((max(record.total_s, samples[-1][0]), record.samples[-1][1]),)
    first = samples[0] if samples else record.first
    if first is not None and connectivity is not None and connectivity.connected_at is not None and connectivity.connected_at < first[0]:
        first = (connectivity.connected_at, first[1] if stopped_at_first else math.nan)
    if first is not None:  # the monitors' clock starts a few microseconds before the solve's own
        first = (min(first[0], record.total_s), first[1])
    return SolveRecord(record.solved, record.total_s, first, samples)
