"""Thin adapters at the OMPL boundary: a validity checker, a motion validator and a sampler.

They hold no geometry. Each delegates to a check built by ``compiled_checks``
(a single compiled call for the built-in C-spaces) or to the C-space's
sampler, and converts states with ``state_memory``.

Exceptions raised inside a callback are caught here, because letting them
cross into OMPL's C++ frames would abort the process or be reported as an
invalid state. The ``Stopper`` keeps the first one and ends the solve;
``solve`` re-raises it in the caller.

``Checks.watch_connectivity`` follows a PRM roadmap's components through the
edge checks (``first_connection``).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.compiled_random import seed_from, uniform_box
from motionlab.geometry.errors import InputError, SamplingError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import numeric_array
from motionlab.planning.cspace.protocol import FullCSpace
from motionlab.planning.ompl import ob
from motionlab.planning.ompl.compiled_checks import (
    EDGE_CHECKS,
    SAMPLED_STATES,
    STATE_CHECKS,
    CheckBuffers,
    MotionCheck,
    StateCheck,
    motion_check,
    state_check,
)
from motionlab.planning.ompl.first_connection import RoadmapConnectivity
from motionlab.planning.ompl.options import Reuse
from motionlab.planning.ompl.reuse_kernel import mix_references
from motionlab.planning.ompl.state_memory import StateMemory, write_python_state
from motionlab.planning.ompl.termination import Stopper, StopReason

PARKED_TOLERANCE = 1e-9
"""Largest difference (C-space units) between a factor's start and goal coordinates for it to count as parked."""
REFERENCE_POOL = 2048
"""Most reference configurations a reusing ``FreeSpaceSampler`` keeps (the newest samples after the start and goals)."""

FIRST_BATCH = 32
"""States in a ``FreeSpaceSampler``'s first free batch (after its unchecked lead); each later batch doubles, up to its ``batch``.

Problems that outlast the lead may still need few samples, and drawing
(and mixing) 256 would cost a good part of their solve, so batches start
small and grow; the largest batches amortise the per-call cost on problems
that need thousands.
"""
LARGEST_BATCH = 256
"""States in a ``FreeSpaceSampler``'s largest batch, by default."""


class ValidityChecker(ob.StateValidityChecker):
    """``isValid`` runs ``check``; an exception stops the solve instead of entering C++."""

    def __init__(self, si: ob.SpaceInformation, check: StateCheck, stopper: Stopper) -> None:
        super().__init__(si)
        self.check = check
        self._stopper = stopper

    def isValid(self, state: ob.State) -> bool:  # noqa: N802 (OMPL's name)
        try:
            return self.check(state)
        except BaseException as error:  # noqa: BLE001 - must not cross into C++
            self._stopper.fail(error)
            return False


class LastValid(Protocol):
    """OMPL's ``std::pair<State*, double>`` out-parameter of ``checkMotion``: last valid state and its fraction of the motion."""

    first: ob.State | None
    second: float


class MotionValidator(ob.MotionValidator):
    """``checkMotion`` runs ``check``; an exception stops the solve instead of entering C++."""

    def __init__(self, si: ob.SpaceInformation, check: MotionCheck, stopper: Stopper) -> None:
        super().__init__(si)
        self._si = si
        self.check = check
        self._stopper = stopper

    def checkMotion(self, s1: ob.State, s2: ob.State, last_valid: LastValid | None = None) -> bool:  # noqa: N802
        try:
            valid = self.check(s1, s2)
            if last_valid is None:
                return valid
            if not valid:
                # Conservative answer for OMPL's (state, fraction) out-parameter: s1 is valid.
                if last_valid.first is not None:
                    self._si.copyState(last_valid.first, s1)
                last_valid.second = 0.0
            return valid
        except BaseException as error:  # noqa: BLE001 - must not cross into C++
            self._stopper.fail(error)
            return False


class Checks:
    """The validity checker and motion validator of one planning call, wired to a C-space.

    Parameters
    ----------
    si
        The space information they are installed on.
    cspace
        The C-space whose checks they run.
    memory
        State conversion for the space.
    stopper
        Ends the solve on a callback error or a spent check budget.
    """

    def __init__(self, si: ob.SpaceInformation, cspace: FullCSpace, memory: StateMemory, stopper: Stopper) -> None:
        self.buffers = CheckBuffers(memory.space.dimension)
        self._stopper = stopper
        state, motion = state_check(cspace, memory, self.buffers, stopper), motion_check(cspace, memory, self.buffers, stopper)
        if stopper.check_budget is not None:
            state, motion = self._budgeted_state(state), self._budgeted_motion(motion)
        self.validity = ValidityChecker(si, state, stopper)
        self.motion = MotionValidator(si, motion, stopper)

    def _budgeted_state(self, check: StateCheck) -> StateCheck:
        counts, spend = self.buffers.counts, self._stopper.spend

        def budgeted(state: ob.State) -> bool:
            valid = check(state)
            spend(int(counts[STATE_CHECKS] + counts[EDGE_CHECKS]))
            return valid

        return budgeted

    def _budgeted_motion(self, check: MotionCheck) -> MotionCheck:
        counts, spend = self.buffers.counts, self._stopper.spend

        def budgeted(a: ob.State, b: ob.State) -> bool:
            valid = check(a, b)
            spend(int(counts[STATE_CHECKS] + counts[EDGE_CHECKS]))
            return valid

        return budgeted

    def watch_connectivity(self, start: Array, goals: Array, clock_start: float, stop_when_connected: bool) -> RoadmapConnectivity:
        """Follow the roadmap's components through the successful edge checks (see ``first_connection``).

        With ``stop_when_connected`` the solve is stopped at the edge that
        connects start and goal, so the planner extracts its path at once.
        """
        connectivity = RoadmapConnectivity(start, goals, clock_start)
        check, rows, stopper = self.motion.check, self.buffers.rows, self._stopper

        def watched(a: ob.State, b: ob.State) -> bool:
            valid = check(a, b)
            if valid and connectivity.add_edge(rows[0], rows[1]) and stop_when_connected:
                stopper.stop(StopReason.FIRST_SOLUTION)
            return valid

        self.motion.check = watched
        return connectivity

    @property
    def state_checks(self) -> int:
        """State checks made so far."""
        return int(self.buffers.counts[STATE_CHECKS])

    @property
    def edge_checks(self) -> int:
        """Edge checks made so far."""
        return int(self.buffers.counts[EDGE_CHECKS])


def parked_factors(references: Array, factor_columns: NDArray[np.int64]) -> NDArray[np.bool_]:
    """Which factors the start (row 0 of ``references``) and every goal (the other rows) place alike: disks that need not move.

    ``factor_columns[f]:factor_columns[f + 1]`` are factor ``f``'s columns.
    With no goal row nothing is parked.
    """
    factors = len(factor_columns) - 1
    if len(references) < 2:
        return np.zeros(factors, dtype=bool)
    same = np.all(np.abs(references[1:] - references[0]) <= PARKED_TOLERANCE, axis=0)
    return np.array([bool(same[factor_columns[f] : factor_columns[f + 1]].all()) for f in range(factors)])


def _answered_rows(answer: object, hook: str, rows: int, columns: int | None) -> Array:
    """A C-space hook's batch answer as floats of shape (rows, columns), or (rows,) when ``columns`` is None.

    The sampler writes these rows straight into OMPL's states (``write_python_state`` reads
    ``columns`` numbers per row unchecked), so a user's hook answering another shape is refused,
    naming it, rather than read past its end.
    """
    array = numeric_array(answer, hook)
    shape = (rows,) if columns is None else (rows, columns)
    if array.shape != shape:
        raise InputError(f"{hook}: expected an array of shape {shape}, got shape {array.shape}")
    return array


class FreeSpaceSampler(ob.StateSampler):
    """Hands OMPL collision-free states drawn in batches by the C-space's ``sample_free``.

    OMPL's default sampler draws uniformly in the bounds. In a cluttered C-space
    most such draws collide, which starves planners that add unchecked samples
    to their roadmap (LazyPRM*) and sends tree planners toward states they can
    never reach. This sampler writes rows of a batch straight into OMPL's
    states. When the C-space finds fewer free states than a batch asks for
    (``SamplingError``), the shortfall is filled with uniform draws, which the
    planner then checks as usual. The first ``lead`` draws skip the free-space
    filter: uniform in the bounds, mixed from the references like the others
    (with ``reuse``), and checked by the planner. They cost one or two
    compiled calls where a free batch costs three and the filtering, about
    0.15 ms in all the first time inside a solve: on a problem solved
    within a few dozen samples that is a good part of the solve.

    With ``reuse`` (for C-spaces of several factors, such as one plane per
    disk) each draw starts from a reference configuration: the start or a goal
    (with probability ``reuse.anchor``), else any of the start, the goals and
    the earlier samples. Each factor keeps the reference's coordinates with
    probability ``reuse.keep_rows(parked)`` gives it (at least one factor changes; in half the draws a parked
    factor, placed alike by the start and every goal, changes ``reuse.parked`` times as often as the others);
    otherwise, with probability ``reuse.local``,
    it moves to a Gaussian neighbour of them (standard deviation
    ``reuse.scale`` times the factor's extent), and else it takes a uniform
    free draw. Draws that are no longer free are replaced by uniform free
    ones. The nearest neighbours of such samples differ in few factors, and
    by short moves, so the edges planners try between them move few robots a
    short way, and far more of them are collision-free than between uniform
    samples. The uniform draws keep every free configuration within reach.

    Parameters
    ----------
    state_space
        The OMPL space being sampled.
    cspace
        Supplies ``sample_free(rng, count)``, ``state_clearance``, ``low`` and ``high``.
    memory
        State conversion for the space.
    rng
        The seeded generator every draw comes from.
    buffers
        ``counts[SAMPLED_STATES]`` counts the states drawn.
    stopper
        Ends the solve if drawing raises.
    references
        (k, d) initial reference configurations (start and goals) for ``reuse``.
    reuse
        How draws reuse references, or None for plain free sampling.
    observers
        Functions called after every sample (on the planning thread, between
        planner iterations); the list may grow after construction.
    batch
        Most states drawn per ``sample_free`` call (fewer if the C-space's
        optional ``free_batch_limit`` says so, to keep one call short): the
        first call draws ``FIRST_BATCH`` (or that most, if smaller) and each
        later one twice as many.
    lead
        Unchecked draws handed out before the first free batch, in batches of at most ``batch``.
    """

    def __init__(
        self,
        state_space: ob.StateSpace,
        cspace: FullCSpace,
        memory: StateMemory,
        rng: np.random.Generator,
        buffers: CheckBuffers,
        stopper: Stopper,
        references: Array,
        reuse: Reuse | None = None,
        observers: list[Callable[[], None]] | None = None,
        batch: int = LARGEST_BATCH,
        lead: int = 0,
    ) -> None:
        super().__init__(state_space)
        self._cspace, self._memory, self._rng, self._buffers, self._stopper = cspace, memory, rng, buffers, stopper
        limit = getattr(cspace, "free_batch_limit", None)
        self._largest_batch = batch if limit is None else min(batch, limit)
        self._batch_size = min(FIRST_BATCH, self._largest_batch)
        dimension = memory.space.dimension
        self._low, self._high = np.ascontiguousarray(cspace.low, dtype=float), np.ascontiguousarray(cspace.high, dtype=float)
        self._lead = lead
        self._batch = np.zeros((0, dimension))
        self._next = 0
        self._reuse = reuse
        self._observers = [] if observers is None else observers
        self._references = np.asarray(references, dtype=float).reshape(-1, dimension)
        self._fixed_references = len(self._references)
        self._pending: list[Array] = []
        self._pending_count = 0
        topology = memory.space.topology
        widths = [factor.dimension for factor in topology]
        self._factor_columns = np.concatenate([[0], np.cumsum(widths)]).astype(np.int64)
        self._factor_extents = np.array([float(np.linalg.norm(np.subtract(f.high, f.low))) for f in topology])
        parked = parked_factors(self._references, self._factor_columns)
        self._keep_rows = np.zeros((1, len(widths))) if reuse is None else reuse.keep_rows(parked)
        must_move = ~parked if not parked.all() else np.ones_like(parked)  # start = goal: any factor may change
        self._movers = np.flatnonzero(must_move).astype(np.int64)
        self._stations = 0.0 if reuse is None else reuse.station_share(int(np.count_nonzero(~parked)))

    def _free_draws(self, count: int) -> Array:
        try:
            return _answered_rows(self._cspace.sample_free(self._rng, count), "sample_free", count, self._memory.space.dimension)
        except SamplingError as shortfall:
            found = np.asarray(shortfall.found, dtype=float).reshape(-1, self._memory.space.dimension)
            uniform = self._rng.uniform(self._cspace.low, self._cspace.high, size=(count - len(found), len(self._cspace.low)))
            return np.concatenate([found, uniform])

    def _reused(self, draws: Array, spare: Array, reuse: Reuse) -> Array:
        """Draws built from references and ``draws`` (see the class notes), the ones still free, topped up from ``spare``.

        Every row differs from its reference in at least one factor, by a
        fresh draw or a Gaussian move, so no two rows coincide.
        """
        mixed = self._mixed(draws, reuse)
        free = mixed[_answered_rows(self._cspace.state_clearance(mixed), "state_clearance", len(mixed), None) >= 0.0]
        self._remember(free, len(draws))
        return np.concatenate([free, spare[: len(draws) - len(free)]])

    def _remember(self, samples: Array, drawn: int) -> None:
        """Keep up to ``REFERENCE_POOL`` references: the fixed ones, then the newest samples.

        ``samples`` (the free ones of ``drawn`` rows) join the pool once
        ``batch`` rows have been drawn since the last time, as they would with
        full batches from the start: growing batches change the cost of the
        first draws, not which references they use.
        """
        self._pending.append(samples)
        self._pending_count += drawn
        if self._pending_count < self._largest_batch:
            return
        pool = np.concatenate([self._references, *self._pending])
        self._pending, self._pending_count = [], 0
        if len(pool) > REFERENCE_POOL:
            pool = np.concatenate([pool[: self._fixed_references], pool[-(REFERENCE_POOL - self._fixed_references) :]])
        self._references = pool

    def _refill(self) -> None:
        if self._stopper.expired:
            # The clock ran out inside a planner loop that keeps sampling until it finds a valid state (OMPL's
            # valid-state samplers try 100 times between termination checks): cheap unchecked draws let it
            # return at once, where a free batch could cost milliseconds per try with many disks.
            self._batch = uniform_box(seed_from(self._rng), 1, self._low, self._high)
            self._next = 0
            return
        if self._lead:
            size = min(self._lead, self._largest_batch)
            self._batch, self._lead = self._unchecked_batch(size), self._lead - size
        else:
            self._batch = np.ascontiguousarray(self._free_batch(), dtype=float)
        self._buffers.counts[SAMPLED_STATES] += len(self._batch)
        self._next = 0

    def _mix_settings(self) -> Reuse | None:
        """The reuse settings when draws are mixed from references (several factors, some references), else None."""
        return self._reuse if self._reuse is not None and len(self._factor_extents) > 1 and len(self._references) else None

    def _mixed(self, draws: Array, reuse: Reuse) -> Array:
        return mix_references(
            seed_from(self._rng), self._references, self._fixed_references, draws, self._factor_columns, self._factor_extents, self._low, self._high,
            self._keep_rows, self._movers, reuse.local, reuse.scale, reuse.anchor, self._stations,
        )

    def _unchecked_batch(self, size: int) -> Array:
        """The lead: ``size`` draws uniform in the bounds, mixed from the references with ``reuse``; they do not join the pool (some collide)."""
        uniform = uniform_box(seed_from(self._rng), size, self._low, self._high)
        reuse = self._mix_settings()
        return uniform if reuse is None else self._mixed(uniform, reuse)

    def _free_batch(self) -> Array:
        size = self._batch_size
        self._batch_size = min(2 * size, self._largest_batch)
        reuse = self._mix_settings()
        if reuse is None:
            return self._free_draws(size)
        draws = self._free_draws(2 * size)  # one call: the rows to mix, then the spares that replace mixed rows that collide
        return self._reused(draws[:size], draws[size:], reuse)

    def sampleUniform(self, state: ob.State) -> None:  # noqa: N802
        try:
            if self._next >= len(self._batch):
                self._refill()
            if self._memory.fast:
                write_python_state(id(state), self._memory.layout, self._batch, self._next)
            else:
                self._memory.write(self._batch[self._next], state)
            self._next += 1
            for observe in self._observers:
                observe()
        except BaseException as error:  # noqa: BLE001 - must not cross into C++
            self._stopper.fail(error)

    def _write_near(self, state: ob.State, centre_state: ob.State, offsets: Array) -> None:
        centre = self._memory.to_array(centre_state)
        self._memory.write(np.clip(centre + offsets, self._cspace.low, self._cspace.high), state)

    def sampleUniformNear(self, state: ob.State, near: ob.State, distance: float) -> None:  # noqa: N802
        try:
            self._write_near(state, near, self._rng.uniform(-distance, distance, size=len(self._cspace.low)))
        except BaseException as error:  # noqa: BLE001 - must not cross into C++
            self._stopper.fail(error)

    def sampleGaussian(self, state: ob.State, mean: ob.State, std_dev: float) -> None:  # noqa: N802
        try:
            self._write_near(state, mean, self._rng.normal(0.0, std_dev, size=len(self._cspace.low)))
        except BaseException as error:  # noqa: BLE001 - must not cross into C++
            self._stopper.fail(error)
