"""What planning needs from a C-space: the ``CSpace`` protocol, in plain Python and numpy.

A user's C-space implements the *required* members of ``CSpace``: bounds
``low``/``high`` and ``is_valid``, ``is_motion_valid`` and ``sample``. It may
also implement any of the *optional* members of ``FullCSpace``;
``full_cspace`` fills in the rest with the defaults documented there, so the
OMPL layer (``motionlab.planning.ompl``) and the Klampt bridge
(``motionlab.planning.interop.klampt``) can plan any C-space.

The built-in C-spaces (``disk_fleet.DiskFleetCSpace``, ``diff_drive.SE2CSpace``)
implement every member, with ``distance`` and ``interpolate`` exactly the
metric and interpolation of the OMPL space their ``topology`` becomes.
``require_valid_endpoints`` checks a start and goal and names what collides.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol, cast, runtime_checkable

import numpy as np

from motionlab.geometry.errors import InputError, ScenarioError
from motionlab.geometry.validation import integer, numeric_array, short_repr
from motionlab.geometry.types import Array, BoolArray
from motionlab.planning.cspace.metric import topology_distance, topology_interpolate
from motionlab.planning.cspace.sampling import fill_by_rejection
from motionlab.planning.cspace.topology import MAX_BOUND, RealVectorBlock, Topology, require_factors


@dataclass(frozen=True)
class CompiledClearance:
    """A C-space's clearance kernels in compiled (numba) form, for callers that can skip Python.

    ``motionlab.planning.ompl`` calls them straight from OMPL's callbacks, so a
    C-space that offers them (as an optional attribute ``compiled_clearance``)
    is checked without any Python between OMPL and the kernel.

    Attributes
    ----------
    state
        ``state(q, *data, stop_below) -> (M,)`` clearance of configurations ``q`` (M, d).
    motion
        ``motion(q0, q1, *data, stop_below) -> (M,)`` minimum clearance along the edges q0 -> q1.
    data
        The arrays passed after the configurations.
    is_valid, is_motion_valid
        The Python methods the kernels stand for (unbound, e.g.
        ``DiskFleetChecker.is_valid``). A configuration is valid when its
        clearance is >= 0, exactly as ``is_valid`` decides; an edge likewise.
        A subclass that overrides either method is checked through its own
        Python method instead.

    Both kernels may stop scanning once the clearance is below ``stop_below``.
    """

    state: Callable[..., Array]
    motion: Callable[..., Array]
    data: tuple[Array, ...]
    is_valid: Callable[..., bool]
    is_motion_valid: Callable[..., bool]


@runtime_checkable
class CSpace(Protocol):
    """The members a C-space must have. Configurations are flat (d,) float arrays.

    Attributes
    ----------
    low, high
        (d,) bounds of each coordinate, low < high; ``sample`` stays inside them.
    """

    low: Array
    high: Array

    def is_valid(self, q: Array) -> bool:
        """Whether configuration ``q`` (d,) is collision-free (touching allowed)."""
        ...

    def is_motion_valid(self, q0: Array, q1: Array) -> bool:
        """Whether the robot's motion q0 -> q1 (its edge) is collision-free throughout."""
        ...

    def sample(self, rng: np.random.Generator) -> Array:
        """One configuration (d,) drawn with ``rng`` within the bounds, valid or not."""
        ...


class FullCSpace(CSpace, Protocol):
    """Every member planning uses: ``CSpace`` plus the optional ones, with their defaults.

    A C-space may implement any of these; ``full_cspace`` supplies the rest:

    ``dimension``
        d. Default ``len(low)``.
    ``topology``
        The factors of a configuration (``topology.py``), which OMPL's state
        space is built from. Default one ``RealVectorBlock`` of the bounds.
    ``discrete_motion_refusal``
        Why OMPL's discrete motion check would not check this C-space's edges; default None.
    ``distance(a, b)``, ``interpolate(a, b, t)``
        The planning metric and the point at fraction t of the edge a -> b.
        Default: what OMPL's space of the topology does (``metric``), so
        Euclidean and straight-line in R^d, and the SE(2) metric with the
        heading on the shorter arc for an ``SE2Block``.
    ``are_valid(q)``, ``are_motions_valid(q0, q1)``
        Batch versions over (M, d) rows, returning (M,) booleans. Default: one call per row.
    ``sample_free(rng, count)``
        Exactly ``count`` valid configurations, or ``SamplingError`` saying how
        many were found (``error.found``). Default: rejection over ``sample``.
    ``state_clearance(q)``
        (M,) clearance of (M, d) configurations, negative in collision. Default:
        0 for valid and -inf for invalid ones (no distance information).
    ``path_clearance(path)``
        Smallest clearance along a (k, d) path. Default NaN (unknown).
    ``path_length(path)``
        Length in the planning metric: default the sum of ``distance`` over the edges.
    ``path_turning(path)``
        Summed absolute turning angle between consecutive edges (rad); default in R^d.
    ``explain_invalid(q)``
        Why ``q`` is invalid, or None when it is valid. Default: a generic sentence.
    ``goal_configurations(goal)``
        (k, d) concrete configurations that satisfy ``goal``; default the goal itself.
    """

    topology: Topology
    discrete_motion_refusal: str | None

    @property
    def dimension(self) -> int:
        """C-space dimension d."""
        ...

    def distance(self, a: Array, b: Array) -> float:
        """Planning-metric distance between two configurations."""
        ...

    def interpolate(self, a: Array, b: Array, t: float) -> Array:
        """The configuration at fraction ``t`` in [0, 1] of the edge a -> b."""
        ...

    def are_valid(self, q: Array) -> BoolArray:
        """(M,) ``is_valid`` of (M, d) configurations."""
        ...

    def are_motions_valid(self, q0: Array, q1: Array) -> BoolArray:
        """(M,) ``is_motion_valid`` of the edges q0[i] -> q1[i]."""
        ...

    def sample_free(self, rng: np.random.Generator, count: int) -> Array:
        """Exactly ``count`` collision-free configurations, (count, d); ``SamplingError`` (with ``found``) if fewer turn up."""
        ...

    def state_clearance(self, q: Array) -> Array:
        """(M,) clearance of configurations (M, d): negative in collision, 0 touching."""
        ...

    def path_clearance(self, path: Array) -> float:
        """Smallest clearance along a (k, d) path."""
        ...

    def path_length(self, path: Array) -> float:
        """Length of a (k, d) path in the metric the planner plans with."""
        ...

    def path_turning(self, path: Array) -> float:
        """Summed absolute turning along a (k, d) path (rad); 0 for a straight path."""
        ...

    def explain_invalid(self, q: Array) -> str | None:
        """Why ``q`` is invalid, naming the robot parts and obstacles; None when valid."""
        ...

    def goal_configurations(self, goal: Array) -> Array:
        """(k, d) concrete configurations that satisfy ``goal``; any of them ends a plan."""
        ...


OPTIONAL_MEMBERS = (
    "dimension", "topology", "discrete_motion_refusal", "distance", "interpolate", "are_valid", "are_motions_valid",
    "sample_free", "state_clearance", "path_clearance", "path_length", "path_turning", "explain_invalid", "goal_configurations",
)
"""The members of ``FullCSpace`` beyond ``CSpace``."""


def turning_angle(path: Array) -> float:
    """Summed absolute angle between consecutive non-zero edges of a (k, d) path (rad)."""
    steps = np.diff(np.asarray(path, dtype=float), axis=0)
    steps = steps[np.linalg.norm(steps, axis=1) > 1e-12]
    if len(steps) < 2:
        return 0.0
    unit = steps / np.linalg.norm(steps, axis=1, keepdims=True)
    return float(np.arccos(np.clip(np.sum(unit[:-1] * unit[1:], axis=1), -1.0, 1.0)).sum())


def length_value(value: object, hook: str) -> float:
    """A user hook's length as a float; anything but a finite number >= 0 is refused naming ``hook``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)) or not 0.0 <= float(value) < math.inf:
        raise InputError(f"{hook}: expected a finite length >= 0, got {short_repr(value)}")
    return float(value)


def verdict(value: object, hook: str) -> bool:
    """A user check's answer as a bool; anything but True or False (a NaN, a string, an array) is refused naming ``hook``."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise InputError(f"{hook}: expected True or False, got {short_repr(value)}")


def verdicts(value: object, hook: str, count: int) -> BoolArray:
    """A user batch check's answers as (count,) booleans, one per row asked about; anything else is refused naming ``hook``.

    Integers are refused too: used as a mask, 0/1 would pick rows 0 and 1 instead of the valid ones.
    """
    answers = np.asarray(value)
    if answers.dtype != bool or answers.shape != (count,):
        found = f"shape {answers.shape} of {answers.dtype}" if answers.dtype.kind in "biuf" else short_repr(value)
        raise InputError(f"{hook}: expected {count} booleans (an array of shape ({count},), one per row), got {found}")
    return answers


MIN_EXTENT = 1e-9
"""Smallest diagonal of the bounds: OMPL refuses a space whose motion-check step (a fraction of it) is below machine epsilon."""

PER_ROW_BATCH_LIMIT = 4
"""Most states one free-sampling call draws when every state costs a call of the user's Python ``is_valid``."""

VECTORIZED_MEMBERS = ("are_valid", "state_clearance", "sample_free")
"""Batch members: a C-space with any of them checks many states per call."""


class _WithDefaults:
    """A user's ``CSpace`` with every optional member it lacks filled in (see ``FullCSpace``)."""

    def __init__(self, user: Any) -> None:
        self.user = user
        self.low = np.asarray(user.low, dtype=float)
        self.high = np.asarray(user.high, dtype=float)
        self.dimension = int(getattr(user, "dimension", len(self.low)))
        self.topology = getattr(user, "topology", (RealVectorBlock(tuple(self.low.tolist()), tuple(self.high.tolist())),))
        self.discrete_motion_refusal = getattr(user, "discrete_motion_refusal", None)
        for name in OPTIONAL_MEMBERS[3:]:
            own = getattr(user, name, None)
            if callable(own):
                setattr(self, name, own)
        self.expired: Callable[[], bool] = lambda: False
        """Once true, ``are_valid`` answers False without calling the user's hook (``cut_short_when``)."""

    @property
    def free_batch_limit(self) -> int | None:
        """Most rows a free-sampling call is asked for (``FreeSpaceSampler``); None: no limit.

        The user's own limit, if it has one. Without batch members, a row
        costs up to three ``is_valid`` calls in Python (a draw, a spare, a
        mixed row), which can be milliseconds: a 256-row batch of a user's
        arm took 0.11 s, so one begun just before the clock ran out overran
        the budget by that much. So such a C-space draws
        ``PER_ROW_BATCH_LIMIT`` rows per call.
        """
        own = getattr(self.user, "free_batch_limit", None)
        if own is not None:
            return integer(own, "free_batch_limit")
        return None if any(callable(getattr(self.user, name, None)) for name in VECTORIZED_MEMBERS) else PER_ROW_BATCH_LIMIT

    def is_valid(self, q: Array) -> bool:
        return verdict(self.user.is_valid(q), "is_valid")

    def is_motion_valid(self, q0: Array, q1: Array) -> bool:
        return verdict(self.user.is_motion_valid(q0, q1), "is_motion_valid")

    def sample(self, rng: np.random.Generator) -> Array:
        drawn = self.user.sample(rng)
        try:
            q = np.asarray(drawn, dtype=float)
        except (TypeError, ValueError):
            q = np.full(0, np.nan)
        if q.size != self.dimension or not np.all(np.isfinite(q)):
            raise InputError(f"sample: expected {self.dimension} finite numbers, got {short_repr(drawn)}")
        q = q.reshape(self.dimension)
        if np.any((q < self.low) | (q > self.high)):
            raise InputError(f"sample: expected a configuration within low and high, got {q.tolist()}")
        return q

    def distance(self, a: Array, b: Array) -> float:
        return topology_distance(self.topology, a, b)

    def interpolate(self, a: Array, b: Array, t: float) -> Array:
        return topology_interpolate(self.topology, a, b, t)

    def are_valid(self, q: Array) -> BoolArray:
        rows = np.asarray(q, dtype=float).reshape(-1, self.dimension)
        return np.array([not self.expired() and self.is_valid(row) for row in rows], dtype=bool)

    def are_motions_valid(self, q0: Array, q1: Array) -> BoolArray:
        rows = zip(np.asarray(q0, dtype=float).reshape(-1, self.dimension), np.asarray(q1, dtype=float).reshape(-1, self.dimension))
        return np.array([self.is_motion_valid(a, b) for a, b in rows], dtype=bool)

    def _rows_valid(self, rows: Array) -> BoolArray:
        """(M,) ``are_valid`` of (M, d) ``rows``: the user's own batch check too, its answer checked (``verdicts``)."""
        return verdicts(self.are_valid(rows), "are_valid", len(rows))

    def sample_free(self, rng: np.random.Generator, count: int) -> Array:
        def free_among(n: int) -> Array:
            draws = np.array([self.sample(rng) for _ in range(n)]).reshape(-1, self.dimension)
            return draws[self._rows_valid(draws)]

        return fill_by_rejection(free_among, count, self.dimension)

    def state_clearance(self, q: Array) -> Array:
        return np.where(self._rows_valid(np.asarray(q, dtype=float).reshape(-1, self.dimension)), 0.0, -math.inf)

    def path_clearance(self, path: Array) -> float:
        return math.nan

    def path_length(self, path: Array) -> float:
        path = np.asarray(path, dtype=float)
        return float(sum(length_value(self.distance(a, b), "distance") for a, b in zip(path[:-1], path[1:]))) if len(path) else math.nan

    def path_turning(self, path: Array) -> float:
        return turning_angle(path) if len(path) else math.nan

    def explain_invalid(self, q: Array) -> str | None:
        return None if self.is_valid(q) else "is_valid() is False for this configuration"

    def goal_configurations(self, goal: Array) -> Array:
        return np.asarray(goal, dtype=float).reshape(1, self.dimension)


def _require_topology(topology: object, low: Array, high: Array) -> None:
    """``InputError`` naming ``topology`` unless it is a non-empty tuple (or list) of factors covering the (d,)
    bounds ``low``-``high``: d coordinates in all, each factor's bounds those of its coordinates (an SE(2)
    factor's x and y; its heading is any angle).

    Each factor checked its own bounds when it was made (``topology.py``). OMPL builds its space from the
    factors and the samplers draw within ``low``-``high``, so bounds that differ would hand the checks
    states outside one or the other.
    """
    topology = require_factors(topology)
    covered = sum(factor.dimension for factor in topology)
    if covered != len(low):
        raise InputError(f"topology: expected factors of {len(low)} coordinates in all (the length of low and high), got {covered}")
    column = 0
    for k, factor in enumerate(topology):
        bounded = slice(column, column + len(factor.low))  # an SE2Block bounds x and y only
        tolerance = 1e-9 * max(1.0, float(np.max(np.abs(np.concatenate([low[bounded], high[bounded]])))))
        if np.max(np.abs(np.subtract(factor.low, low[bounded]))) > tolerance or np.max(np.abs(np.subtract(factor.high, high[bounded]))) > tolerance:
            where = f"coordinate {bounded.start}" if bounded.stop - bounded.start == 1 else f"coordinates {bounded.start}-{bounded.stop - 1}"
            raise InputError(
                f"topology[{k}]: expected the bounds of {where}, low "
                f"{low[bounded].tolist()} and high {high[bounded].tolist()}, got {list(factor.low)} and {list(factor.high)}"
            )
        column += factor.dimension


def full_cspace(cspace: object) -> FullCSpace:
    """``cspace`` itself if it has every ``FullCSpace`` member, else it with the missing ones filled in.

    Raises
    ------
    InputError
        ``cspace: ...`` if a required member is missing or the bounds are not
        two equal-length finite arrays of numbers (not booleans) with low < high,
        within ``MAX_BOUND`` and with a diagonal of at least ``MIN_EXTENT``;
        ``topology...`` if the C-space's own topology is not a non-empty tuple
        of ``RealVectorBlock`` and ``SE2Block`` factors covering its d coordinates.
    """
    missing = [name for name in ("low", "high", "is_valid", "is_motion_valid", "sample") if not hasattr(cspace, name)]
    if missing:
        raise InputError(f"cspace: {type(cspace).__name__} lacks {', '.join(missing)}; a C-space needs low, high, is_valid, is_motion_valid and sample")
    # getattr: ``cspace`` is any object, and the hasattr check above proved both exist.
    low, high = numeric_array(getattr(cspace, "low"), "cspace.low"), numeric_array(getattr(cspace, "high"), "cspace.high")
    if low.ndim != 1 or low.shape != high.shape or len(low) == 0:
        raise InputError(f"cspace: low and high must be (d,) arrays of one length, got shapes {low.shape} and {high.shape}")
    for name, bound in (("low", low), ("high", high)):
        if not np.all(np.isfinite(bound)):
            raise InputError(f"cspace: {name} must be finite numbers, got {short_repr(bound.tolist())}")
    if not np.all(low < high):
        raise InputError(f"cspace: every low bound must be below its high bound (axis {int(np.argmin(high - low))})")
    if max(float(np.abs(low).max()), float(np.abs(high).max())) > MAX_BOUND:
        raise InputError(f"cspace: bounds must lie within +-{MAX_BOUND:g} (distances square them), got low {low.tolist()}, high {high.tolist()}")
    if float(np.linalg.norm(high - low)) < MIN_EXTENT:
        raise InputError(f"cspace: the bounds' diagonal is {float(np.linalg.norm(high - low)):g}; expected at least {MIN_EXTENT:g} (OMPL steps motions by a fraction of it)")
    if hasattr(cspace, "topology"):
        _require_topology(getattr(cspace, "topology"), low, high)
    if all(hasattr(cspace, name) for name in OPTIONAL_MEMBERS):
        return cast(FullCSpace, cspace)  # every member is present, checked by name just above
    return _WithDefaults(cspace)


def cut_short_when(cspace: FullCSpace, expired: Callable[[], bool]) -> None:
    """Once ``expired()`` is true, the batch check ``full_cspace`` filled in (``are_valid``) answers "invalid" unasked.

    A solve passes its clock (``Stopper.expired``, false again once the solve
    has returned). The free-space sampler of a C-space without batch members
    reaches the user's ``is_valid`` through it, once per draw, up to
    ``REJECTION_ROUNDS`` rounds per batch: with a slow hook in a sparse free
    space, a batch begun before the deadline overran a 0.5 s budget by 2 s.
    Refusing is conservative, and nothing found after the budget counts.
    OMPL's own checks are cut short where they call the hooks
    (``compiled_checks``), so ``is_valid`` itself is not checked twice. A
    C-space with every member of its own is called as it is.
    """
    if isinstance(cspace, _WithDefaults):
        cspace.expired = expired


def require_valid_endpoints(cspace: FullCSpace, name: str, start: Array, goal: Array) -> None:
    """Raise unless ``start`` and ``goal`` are valid configurations of ``cspace``.

    Raises
    ------
    ScenarioError
        ``"scenario '<name>': start is invalid: <why>"`` (or goal): a coordinate
        outside ``low``/``high``, a NaN in the start, or what ``explain_invalid``
        names (disks and obstacles).
    """
    low, high = np.asarray(cspace.low, dtype=float), np.asarray(cspace.high, dtype=float)
    for field, q in (("start", start), ("goal", goal)):
        values = np.asarray(q, dtype=float).reshape(-1)
        outside = np.flatnonzero((values < low) | (values > high))  # NaN (a free heading) compares False
        if field == "start" and np.any(np.isnan(values)):
            raise ScenarioError(f"scenario '{name}': start is invalid: it has NaN coordinates (only a goal may leave a heading free)")
        reason = cspace.explain_invalid(q)  # the C-space's own words first
        if reason is None and len(outside):
            axis = int(outside[0])
            reason = f"coordinate {axis} is {values[axis]:g}, outside the C-space bounds [{low[axis]:g}, {high[axis]:g}]"
        if reason is not None:
            raise ScenarioError(f"scenario '{name}': {field} is invalid: {reason}")
