"""``PlanOptions``: how a planning call checks, samples and records (plain data, no OMPL)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.errors import InputError

from motionlab.geometry.validation import integer, positive_float

MotionCheck = Literal["exact", "discrete"]
Sampler = Literal["uniform", "free", "reuse"]
SAMPLERS: tuple[Sampler, ...] = ("uniform", "free", "reuse")
StateChecker = Literal["compiled", "fcl"]

MAX_STATES_PER_EDGE = 1_000_000
"""Most states a discrete edge check may visit (OMPL's, or ``from_klampt``'s every ``eps``): finer steps are refused, since one check cannot be interrupted."""

MAX_UNCHECKED_LEAD = 1_000_000
"""Largest ``unchecked_lead`` accepted (the lead is drawn batch by batch, like free draws)."""
MOVED_FACTORS = 2.0
"""Factors (disks) a reuse draw changes on average when ``Reuse.keep`` is not given, with at least half kept."""
PARKED_WEIGHT = 0.1
"""``Reuse.parked``'s default: a parked disk changes a tenth as often as one that must move (README "planner defaults")."""
STATION_SHARE = 0.5
"""``Reuse.stations``'s default from ``STATION_MOVERS`` factors that must move on (README "planner defaults", stage 14)."""
STATION_MOVERS = 5
"""The number of factors that must move (five disks) from which half the reuse draws are stations."""


@dataclass(frozen=True)
class Reuse:
    """How the ``"reuse"`` sampler builds draws from reference configurations (``adapters.FreeSpaceSampler``).

    Attributes
    ----------
    keep
        Chance that a factor that must move keeps the reference's
        coordinates, in [0, 1). None: so that a draw changes
        ``MOVED_FACTORS`` factors on average and keeps at least half of them
        (``keeps``).
    local
        Chance that a factor not kept moves to a Gaussian neighbour of the
        reference instead of a uniform free draw, in [0, 1].
    scale
        Standard deviation of that move, as a fraction of the factor's extent (> 0).
    anchor
        Chance that the reference is the start or a goal rather than any
        configuration of the pool, in [0, 1]. At 0 they are drawn like every
        other reference, so once the pool holds thousands of samples they are
        almost never used again.
    stations
        Chance that a draw puts every factor at its own start or goal, each
        drawn alone, and one factor that must move anywhere free: the
        configurations a plan that moves one factor at a time passes
        through, in [0, 1]. The other settings shape the remaining draws.
        None: ``STATION_SHARE`` from ``STATION_MOVERS`` factors that must
        move on, else 0 (``station_share``).
    parked
        How often a parked factor (one the start and every goal place alike:
        a disk that need not move) changes, relative to a factor that must
        move, in [0, 1]. At 1 every factor is alike; lower, the draws move
        mostly the disks that have somewhere to go, and the parked ones only
        now and then, to make way.

    Raises
    ------
    InputError
        Naming the field (as ``reuse_<field>``, the ``PlanOptions`` name) that is out of range.
    """

    keep: float | None = None
    local: float = 0.5
    scale: float = 0.1
    anchor: float = 0.0
    stations: float | None = None
    parked: float = PARKED_WEIGHT

    def __post_init__(self) -> None:
        for field, high, closed in (("keep", 1.0, False), ("local", 1.0, True), ("anchor", 1.0, True), ("stations", 1.0, True), ("parked", 1.0, True)):
            value = getattr(self, field)
            if field in ("keep", "stations") and value is None:
                continue
            inside = isinstance(value, (int, float)) and not isinstance(value, bool) and 0.0 <= value and (value <= high if closed else value < high)
            if not inside:
                raise InputError(f"reuse_{field}: expected a number in [0, {high:g}{']' if closed else ')'}, got {value!r}")
        positive_float(self.scale, "reuse_scale")

    def keeps(self, parked: NDArray[np.bool_]) -> NDArray[np.float64]:
        """Each factor's chance of keeping the reference's coordinates, given which factors are ``parked``.

        A factor's weight is 1, or ``parked`` if it is parked; its chance of
        changing is ``1 - keep`` times its weight over the largest, or, with
        ``keep`` None, min(1/2, ``MOVED_FACTORS`` x its weight / the sum of
        the weights). With no factor parked that is max(1/2, 1 - 2/factors)
        for every factor: half the factors suit four disks (tuned there,
        README "planner defaults"); with more disks that would move more of
        them at once, and an edge that moves more disks collides more often.
        With every factor parked (the start is the goal), all are alike.
        """
        mask = np.asarray(parked, dtype=bool).reshape(-1)
        integer(len(mask), "factors", 1, "a positive whole number of factors")
        weights = np.where(mask, self.parked, 1.0) if not mask.all() else np.ones(len(mask))
        if self.keep is not None:
            return 1.0 - (1.0 - self.keep) * weights / weights.max()
        return 1.0 - np.minimum(0.5, MOVED_FACTORS * weights / weights.sum())

    def station_share(self, movers: int) -> float:
        """The chance that a draw is a station when ``movers`` factors must move (not parked): ``stations`` if given.

        Otherwise ``STATION_SHARE`` from ``STATION_MOVERS`` movers on, and 0
        below. With five and six disks half the draws as stations solved
        more of the tuning problems, and sooner, for every built-in planner
        (stage 14); with four disks every planner solved as much without.
        """
        integer(movers, "movers", 0, "a whole number of factors that must move")
        if self.stations is not None:
            return self.stations
        return STATION_SHARE if movers >= STATION_MOVERS else 0.0

    def keep_rows(self, parked: NDArray[np.bool_]) -> NDArray[np.float64]:
        """(K, factors) keep chances a draw picks one row of uniformly: ``keeps(parked)``, and when some factor is
        parked and ``parked`` < 1, also the chances with every factor alike, so half the draws treat parked
        factors like the others (a parked disk in the way must still move)."""
        mask = np.asarray(parked, dtype=bool).reshape(-1)
        weighted = self.keeps(mask)
        if not mask.any() or mask.all() or self.parked == 1.0:
            return weighted[None, :]
        return np.vstack([weighted, replace(self, parked=1.0).keeps(mask)])

    def overridden(self, options: PlanOptions) -> Reuse:
        """These settings with every ``options.reuse_<field>`` that is not None in its place."""
        given = {f.name: getattr(options, f"reuse_{f.name}") for f in fields(self)}
        return replace(self, **{name: value for name, value in given.items() if value is not None})


@dataclass(frozen=True)
class PlanOptions:
    """Options of a planning call (``solve``, and the scenario-level ``plan``) beyond planner, budget and seed.

    Attributes
    ----------
    motion_check
        ``"exact"``: one continuous check per edge (no tunnelling).
        ``"discrete"``: OMPL's ``DiscreteMotionValidator`` checking states every ``resolution``.
    resolution
        Step between checked states of the discrete motion check, per robot (workspace units).
    sampler
        Where the planner's samples come from: ``"uniform"``, OMPL's own sampler
        (uniform in the bounds); ``"free"``, collision-free states drawn in
        batches by the C-space's ``sample_free``; ``"reuse"``, free states in
        which each factor (each disk) may be put back where the start, a goal
        or an earlier sample has it (``adapters.FreeSpaceSampler``). Both
        begin with ``unchecked_lead`` unchecked draws. None: the planner's default
        (``PlannerSpec.sampler``).
    reuse_keep, reuse_local, reuse_scale, reuse_anchor, reuse_stations, reuse_parked
        For the ``"reuse"`` sampler (``Reuse``): the chance that a factor
        keeps a reference configuration's coordinates, in [0, 1); the chance
        that one not kept moves to a Gaussian neighbour of them, in [0, 1];
        that move's standard deviation as a fraction of the factor's extent,
        > 0; the chance that the reference is the start or a goal rather
        than any earlier sample, in [0, 1]; the chance that a draw is a
        station (every factor at its own start or goal but one), in [0, 1];
        and how often a parked factor
        changes relative to one that must move, in [0, 1]. None (each): the
        planner's own setting (``PlannerSpec.reuse``); the built-in planners
        keep each factor with chance max(1/2, 1 - 2/factors) when none is
        parked (``Reuse.keeps``), and make half the draws stations from
        five factors that must move on (``Reuse.station_share``).
    unchecked_lead
        The ``"free"`` and ``"reuse"`` samplers' first this many draws skip
        the free-space filter: drawn uniformly in the bounds (and mixed from
        the start and goals, for ``"reuse"``) in one or two compiled calls,
        they cost a fraction of a free batch, and the planner checks them
        itself. 0: every draw is free. None: the planner's own setting
        (``PlannerSpec.unchecked_lead``).
    allow_approximate
        Return OMPL's approximate solutions (paths that end short of the goal) with ``exact=False``.
    record_graph
        Keep the planner's roadmap or tree in ``PlanResult.graph``.
    progress_interval
        Seconds between best-cost samples for optimizing planners.
    stop_at_first_solution
        End optimizing planners at their first solution too (for time-to-first benchmarks).
    iterations
        A budget of planner work that does not depend on machine load: the
        solve ends after this many collision checks (state checks plus edge
        checks), or at the time limit, whichever comes first. None: time only.
    state_checker
        ``"compiled"``: the C-space's own exact kernels. ``"fcl"``: a per-state
        python-fcl query (disk fleets only; the baseline of ``scenarios.disks.bench``).
        Read by the scenario-level ``plan``, which picks the C-space; ``solve``
        plans the C-space it is given.
    """

    motion_check: MotionCheck = "exact"
    resolution: float = 0.01
    sampler: Sampler | None = None
    reuse_keep: float | None = None
    reuse_local: float | None = None
    reuse_scale: float | None = None
    reuse_anchor: float | None = None
    reuse_stations: float | None = None
    reuse_parked: float | None = None
    unchecked_lead: int | None = None
    allow_approximate: bool = False
    record_graph: bool = False
    progress_interval: float = 0.05
    state_checker: StateChecker = "compiled"
    stop_at_first_solution: bool = False
    iterations: int | None = None

    def __post_init__(self) -> None:
        if self.motion_check not in ("exact", "discrete"):
            raise InputError(f"motion_check: expected 'exact' or 'discrete', got {self.motion_check!r}")
        positive_float(self.resolution, "resolution")
        if self.state_checker not in ("compiled", "fcl"):
            raise InputError(f"state_checker: expected 'compiled' or 'fcl', got {self.state_checker!r}")
        positive_float(self.progress_interval, "progress_interval")
        for flag in ("allow_approximate", "record_graph", "stop_at_first_solution"):
            if not isinstance(getattr(self, flag), bool):
                raise InputError(f"{flag}: expected True or False, got {getattr(self, flag)!r}")
        if self.iterations is not None and (isinstance(self.iterations, bool) or not isinstance(self.iterations, int) or self.iterations < 1):
            raise InputError(f"iterations: expected a positive whole number of collision checks, got {self.iterations!r}")
        if self.unchecked_lead is not None:
            expected = f"a whole number of draws in [0, {MAX_UNCHECKED_LEAD:,}]"
            if integer(self.unchecked_lead, "unchecked_lead", minimum=0, expected=expected) > MAX_UNCHECKED_LEAD:
                raise InputError(f"unchecked_lead: expected {expected}, got {self.unchecked_lead!r}")
        Reuse().overridden(self)  # each reuse_* given is checked as Reuse checks it
        if self.sampler is not None and self.sampler not in SAMPLERS:
            raise InputError(f"sampler: expected one of {', '.join(SAMPLERS)}, got {self.sampler!r}")


MAX_TIME_LIMIT_S = 1e6
"""Largest time budget accepted, seconds (about 11.6 days).

OMPL turns a budget into an end time: ``ompl::time::seconds`` converts it to
``std::chrono::system_clock`` nanoseconds (a signed 64-bit count) and adds
the current time since 1970. From about 7.4e9 s (in 2026; less every year)
that sum overflows, and so does the conversion from about 9.2e9 s: the
planner then stops at once and reports no solution. 1e6 s stays more than
7,000 times below it.
"""


def validate_time_limit(time_limit: float, field: str = "time_limit") -> float:
    """``time_limit`` as a float of seconds in (0, ``MAX_TIME_LIMIT_S``]; ``InputError`` naming ``field`` otherwise."""
    number = time_limit if isinstance(time_limit, (int, float)) and not isinstance(time_limit, bool) else math.nan
    if not 0.0 < number <= MAX_TIME_LIMIT_S:  # NaN compares False
        raise InputError(f"{field}: expected a positive number of seconds, at most {MAX_TIME_LIMIT_S:,.0f}, got {time_limit!r}")
    return float(number)


def validate_budget(time_limit: float, seed: int | None) -> None:
    """Raise ``InputError`` unless ``time_limit`` is a positive number of seconds up to ``MAX_TIME_LIMIT_S`` and ``seed`` is None or in [0, 2^32)."""
    validate_time_limit(time_limit)
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < 2**32):
        raise InputError(f"seed: expected an integer in [0, 2^32), got {seed!r}")
