"""Klampt, both ways: motionlab C-spaces for Klampt's planners, and Klampt CSpaces for motionlab's.

- ``to_klampt(cspace, rng)`` gives a ``klampt.plan.cspace.CSpace`` whose
  ``feasible``/``visible`` are the C-space's own (compiled, for the built-ins)
  ``is_valid``/``is_motion_valid``, with bounds from ``low``/``high`` and a
  sampler seeded through ``rng``, ready for Klampt's ``MotionPlan``.
- ``from_klampt(space)`` takes a user's Klampt ``CSpace`` subclass, the
  course's pattern (``feasible``, optionally ``visible``, ``sample``, bounds in
  ``bound``), and returns a motionlab C-space that ``plan`` runs OMPL's
  planners on. Without ``visible``, edges are checked the way Klampt checks
  them: states every ``eps`` along the straight line.
- ``klampt_solve`` runs one of Klampt's planners (``KLAMPT_PLANNERS``) on a
  motionlab C-space under motionlab's budget, and returns a ``PlanResult``
  whose path passed the same exact check as motionlab's own.

Klampt's planner options are module-wide settings that apply to the next
``MotionPlan`` built (``MotionPlan.setOptions``), so ``klampt_solve`` sets
every option it relies on right before building its plan.

Reference: Hauser, K., Klampt (Kris' Locomotion and Manipulation Planning Toolbox).
"""

from __future__ import annotations

import math
import random
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from motionlab.geometry.errors import InputError, PlanningError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_array, short_repr
from motionlab.planning.cspace.protocol import FullCSpace, full_cspace, require_valid_endpoints, verdict
from motionlab.planning.cspace.sampling import require_generator
from motionlab.planning.cspace.verification import first_collision
from motionlab.planning.ompl.options import MAX_STATES_PER_EDGE, validate_budget
from motionlab.planning.result import PlanResult

try:
    from klampt.plan import motionplanning
    from klampt.plan.cspace import CSpace as KlamptCSpace
    from klampt.plan.cspace import MotionPlan
except ImportError as error:  # pragma: no cover - exercised only without the extra
    raise ImportError("motionlab.planning.interop.klampt needs Klampt: pip install 'motionlab[peers]'") from error

CHUNK_S = 0.005
"""Target time (s) of one ``planMore`` call between two looks for a path and at the clock.

The number of iterations per call starts at one and doubles or halves to
stay near it: a look (``getPath``) costs a graph search, and an iteration
of a lazy planner can take long, so a fixed count is either slow or overruns.
"""


@dataclass(frozen=True)
class KlamptPlanner:
    """One of Klampt's planners as motionlab runs it.

    Attributes
    ----------
    name
        The name motionlab uses, e.g. ``"klampt:rrt"``.
    plan_type
        Klampt's ``MotionPlan`` type, e.g. ``"rrt"``.
    options
        Klampt options set before the plan is built.
    optimizing
        True if it keeps improving its path until the budget ends.
    edge_stat
        The statistic (``MotionPlan.getStats``) that counts the roadmap's
        edges, or None: the roadmap is then fetched to count them.
    """

    name: str
    plan_type: str
    options: tuple[tuple[str, float], ...]
    optimizing: bool
    edge_stat: str | None = None


KLAMPT_PLANNERS: dict[str, KlamptPlanner] = {
    planner.name: planner
    for planner in (
        KlamptPlanner("klampt:prm", "prm", (("knn", 10.0),), False),
        KlamptPlanner("klampt:rrt", "rrt", (("bidirectional", 1.0),), False),
        KlamptPlanner("klampt:lazyprm*", "lazyprm*", (), True, "numLazyEdges"),
        KlamptPlanner("klampt:lazyrrg*", "lazyrrg*", (), True, "numLazyEdges"),
    )
}
"""Klampt planners by motionlab name; ``+shortcut`` adds Klampt's own shortcutting."""


def klampt_planner(name: str) -> KlamptPlanner:
    """The Klampt planner called ``name``; ``InputError`` listing the valid names otherwise."""
    try:
        return KLAMPT_PLANNERS[name]
    except KeyError:
        raise InputError(f"planner: unknown Klampt planner {name!r}; expected one of: {', '.join(KLAMPT_PLANNERS)}") from None


@dataclass
class _Counted:
    """Counts the checks Klampt makes through the bridge."""

    state_checks: int = 0
    edge_checks: int = 0


def to_klampt(cspace: object, rng: np.random.Generator | None = None) -> KlamptCSpace:
    """A Klampt ``CSpace`` over ``cspace``: its bounds, its exact checks, a sampler drawing from ``rng``.

    Raises
    ------
    InputError
        If ``cspace`` lacks a required member (see ``full_cspace``), or ``rng`` is neither None
        nor a ``numpy.random.Generator``.
    """
    full = full_cspace(cspace)
    draw = np.random.default_rng() if rng is None else require_generator(rng)
    counts = _Counted()

    class MotionlabSpace(KlamptCSpace):
        """Klampt's view of a motionlab C-space (counts in ``self.counts``)."""

        def __init__(self) -> None:
            super().__init__()
            self.setBounds(list(zip(full.low.tolist(), full.high.tolist())))
            self.counts = counts

        def feasible(self, q: list[float]) -> bool:
            counts.state_checks += 1
            return full.is_valid(np.asarray(q, dtype=float))

        def visible(self, a: list[float], b: list[float]) -> bool:
            counts.edge_checks += 1
            return full.is_motion_valid(np.asarray(a, dtype=float), np.asarray(b, dtype=float))

        def sample(self) -> list[float]:
            return draw.uniform(full.low, full.high).tolist()

    return MotionlabSpace()


def _edge_resolution(eps: object, diagonal: float) -> float:
    """A Klampt space's ``eps`` (its edge-check step) as a float, refused unless it is a positive number
    that puts at most ``MAX_STATES_PER_EDGE`` states on the longest edge, the bounds' ``diagonal``.

    Raises
    ------
    InputError
        Naming ``space.eps``: ``"a"`` raised ``float()``'s own error, and ``1e-12`` made one edge check run for hours.
    """
    if isinstance(eps, (bool, np.bool_)) or not isinstance(eps, (int, float, np.integer, np.floating)) or not 0.0 < float(eps) < math.inf:
        raise InputError(f"space.eps: expected a positive edge-check resolution, got {short_repr(eps)}")
    if math.isfinite(diagonal) and diagonal / float(eps) > MAX_STATES_PER_EDGE:  # bounds that are not finite are refused by name later
        raise InputError(
            f"space.eps: {float(eps):g} would check up to {diagonal / float(eps):.3g} states on an edge across the bounds "
            f"(at most {MAX_STATES_PER_EDGE:,}); use an eps of at least {diagonal / MAX_STATES_PER_EDGE:.3g}"
        )
    return float(eps)


class KlamptBackedCSpace:
    """A motionlab C-space over a user's Klampt ``CSpace`` (see ``from_klampt``)."""

    def __init__(self, space: Any) -> None:
        bound = getattr(space, "bound", None)
        try:
            box = np.asarray(bound, dtype=float)
        except (TypeError, ValueError):
            box = np.zeros((0,))
        if box.ndim != 2 or box.shape[1] != 2 or len(box) == 0:
            raise InputError(f"space.bound: expected a list of (low, high) pairs, got {bound!r}")
        self.space = space
        self.low, self.high = box[:, 0].copy(), box[:, 1].copy()
        self.eps = _edge_resolution(getattr(space, "eps", 1e-3), float(np.linalg.norm(self.high - self.low)))
        self._visible = getattr(space, "visible", None)

    def is_valid(self, q: Array) -> bool:
        """The user's ``feasible(q)``."""
        return verdict(self.space.feasible(np.asarray(q, dtype=float).tolist()), "feasible")

    def is_motion_valid(self, q0: Array, q1: Array) -> bool:
        """The user's ``visible(a, b)``, or Klampt's own rule: states every ``eps`` along the line are feasible."""
        a, b = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
        if self._visible is not None:
            return verdict(self._visible(a.tolist(), b.tolist()), "visible")
        steps = max(1, int(math.ceil(float(np.linalg.norm(b - a)) / self.eps)))
        return all(self.is_valid(a + (b - a) * (k / steps)) for k in range(steps + 1))

    def sample(self, rng: np.random.Generator) -> Array:
        """The user's ``sample()`` if they defined one (Klampt's default draws with Python's ``random``, seeded from ``rng``), else uniform in the bounds."""
        if type(self.space).sample is KlamptCSpace.sample:
            return rng.uniform(self.low, self.high)
        random.seed(int(rng.integers(0, 2**63)))
        return np.asarray(self.space.sample(), dtype=float)


def from_klampt(space: KlamptCSpace) -> KlamptBackedCSpace:
    """A motionlab C-space over a Klampt ``CSpace`` (``feasible``, optional ``visible`` and ``sample``, ``bound``).

    Raises
    ------
    InputError
        If the space has no ``feasible`` or its ``bound`` is not a list of pairs.
    """
    if not callable(getattr(space, "feasible", None)):
        raise InputError(f"space: {type(space).__name__} has no feasible(q) method")
    return KlamptBackedCSpace(space)


def _path_cost(cspace: FullCSpace, path: list[list[float]]) -> float:
    return cspace.path_length(np.asarray(path, dtype=float))


def klampt_solve(
    cspace: object,
    start: Array,
    goal: Array,
    planner: str = "klampt:rrt",
    time_limit: float = 5.0,
    seed: int | None = None,
    shortcut: bool = False,
    name: str = "cspace",
    stop_at_first: bool = False,
) -> PlanResult:
    """Plan with one of Klampt's planners on a motionlab C-space and verify the path exactly.

    The feasible planners stop at their first path; the optimizing ones
    (``klampt:lazyprm*``, ``klampt:lazyrrg*``) and ``shortcut`` runs keep
    planning until ``time_limit`` (s) and return their best path. Klampt's
    iterations cannot be interrupted, so a run may end after ``time_limit``;
    a path that appears after it is not counted. ``stop_at_first`` ends
    every planner at its first path. A path
    is solved only when it passes ``cspace``'s exact checks and starts and
    ends at ``start`` and ``goal``. The result's ``params`` are the Klampt options the
    planner ran with (``KlamptPlanner.options`` and ``restart``); ``shortcut`` is not among
    them, since it is this call's own argument (a benchmark records it once, as the run's).
    Klampt shortcuts between its planning iterations and returns only its best path, so with
    ``shortcut`` the result has no ``raw_path`` (0 rows), and ``raw_length`` and
    ``simplify_time_s`` are NaN: not measured, rather than a raw length equal to the
    shortcut one and 0 s of shortcutting.

    Raises
    ------
    InputError
        For an unknown planner, a bad budget, a ``shortcut`` or ``stop_at_first`` that is not True
        or False, a ``name`` that is not a string, or a start or goal that is not
        ``dimension`` finite numbers, lies outside the bounds or is invalid
        (Klampt plans to one goal configuration: no free heading).
    """
    spec = klampt_planner(planner)
    validate_budget(time_limit, seed)
    for flag, value in (("shortcut", shortcut), ("stop_at_first", stop_at_first)):
        verdict(value, flag)
    if not isinstance(name, str):
        raise InputError(f"name: expected a string, got {short_repr(name)}")
    setup_start = time.perf_counter()
    full = full_cspace(cspace)
    q_start, q_goal = finite_array(start, "start", (full.dimension,)), finite_array(goal, "goal", (full.dimension,))
    require_valid_endpoints(full, name, q_start, q_goal)
    rng = np.random.default_rng(seed)
    if seed is not None:
        motionplanning.set_random_seed(int(seed))
        random.seed(int(seed))
    space = to_klampt(full, rng)
    options = dict(spec.options, restart=0.0)  # the result's params; shortcut is recorded as the caller's own setting
    MotionPlan.setOptions(type=spec.plan_type, shortcut=1.0 if shortcut else 0.0, **options)
    plan = MotionPlan(space)
    try:
        plan.setEndpoints(q_start.tolist(), q_goal.tolist())
        clock = time.perf_counter()
        setup_s = clock - setup_start
        keep_going = (spec.optimizing or shortcut) and not stop_at_first
        first: tuple[float, float] | None = None
        progress: list[tuple[float, float]] = []
        path: list[list[float]] = []
        iterations = 1
        while time.perf_counter() - clock < time_limit:
            before = time.perf_counter()
            plan.planMore(iterations)
            took = time.perf_counter() - before
            iterations = iterations * 2 if took < CHUNK_S / 2 else max(1, iterations // 2) if took > 2 * CHUNK_S else iterations
            found = plan.getPath()
            t = time.perf_counter() - clock
            if found and t > time_limit:  # Klampt cannot be interrupted: a path that came after the budget does not count
                break
            if found:
                cost = _path_cost(full, found)
                if first is None:
                    first = (t, cost)
                if not progress or cost < progress[-1][1]:
                    progress.append((t, cost))
                path = found
                if not keep_going:
                    break
        total_s = time.perf_counter() - clock
        roadmap = _roadmap_size(plan, spec)
    finally:
        plan.close()
        space.close()
    return _result(
        full, spec.name, name, seed, q_start, q_goal, path, first, tuple(progress), total_s, setup_s, roadmap, space.counts, options, keep_going, shortcut,
    )


def _roadmap_size(plan: MotionPlan, spec: KlamptPlanner) -> tuple[int, int]:
    """The planner's roadmap size: (vertices, edges), each edge counted twice, once per direction, as ``getRoadmap`` lists it.

    Klampt's own counters where it keeps them (``KlamptPlanner.edge_stat``):
    ``getRoadmap`` copies the graph into Python lists, which took 100 ms
    after a 1 s ``klampt:lazyprm*`` run (3,300 vertices, 200,000 listed
    edges), all of it after the budget; ``getStats`` took 6 ms.
    """
    if spec.edge_stat is None:
        vertices, edges = plan.getRoadmap()
        return len(vertices), len(edges)
    stats = plan.getStats()
    return int(stats["numMilestones"]), 2 * int(stats[spec.edge_stat])


def _result(
    cspace: FullCSpace, planner: str, name: str, seed: int | None, start: Array, goal: Array, found: list[list[float]],
    first: tuple[float, float] | None, progress: tuple[tuple[float, float], ...], total_s: float, setup_s: float,
    roadmap: tuple[int, int], counts: _Counted, options: dict[str, float], optimizing: bool, shortcut: bool,
) -> PlanResult:
    """The ``PlanResult`` of a finished Klampt plan; with ``shortcut``, the path before shortcutting and the time the
    shortcutting took are unknown (Klampt shortcuts between its planning iterations and returns only its best path)."""
    path = np.asarray(found, dtype=float).reshape(-1, cspace.dimension)
    reaches = len(path) >= 1 and np.allclose(path[0], start, rtol=0.0, atol=1e-9) and np.allclose(path[-1], goal, rtol=0.0, atol=1e-9)
    collision = first_collision(cspace, path) if len(path) else None
    solved = bool(len(path)) and reaches and collision is None
    if len(path) and not reaches:
        raise PlanningError(f"{planner} returned a path that does not run from start to goal")
    empty = np.zeros((0, cspace.dimension))
    final = path if solved else empty
    raw = empty if shortcut else final
    nan = math.nan
    first_t, first_cost = first if (solved and first is not None) else (nan, nan)
    vertices, edges = roadmap
    return PlanResult(
        planner=planner,
        scenario=name,
        seed=seed,
        path=final,
        raw_path=raw,
        solved=solved,
        exact=solved,
        verified=solved,
        time_to_first_solution_s=first_t,
        total_time_s=total_s,
        simplify_time_s=nan if shortcut else 0.0,
        first_solution_cost=first_cost,
        final_cost=cspace.path_length(final) if solved else nan,
        length=cspace.path_length(final) if solved else nan,
        raw_length=cspace.path_length(raw) if solved and not shortcut else nan,
        min_clearance=cspace.path_clearance(final) if solved else nan,
        smoothness_rad=cspace.path_turning(final) if solved else nan,
        roadmap_vertices=vertices,
        roadmap_edges=edges,
        state_checks=counts.state_checks,
        edge_checks=counts.edge_checks,
        sampled_states=0,
        optimizing=optimizing,
        setup_s=setup_s,
        params={key: repr(value) for key, value in sorted(options.items())},
        progress=progress if solved else (),
        unverified_path=path if (len(path) and not solved) else empty,
        first_collision=collision,
    )
