"""A multi-lane highway traffic simulator with collision detection every step.

Vehicles (cars and trucks, ``motionlab.geometry.vehicles``) drive along +x on a
W x H section with ``lanes`` lanes, H = lanes * lane_width. Each keeps a
desired speed and follows its leader in its lane with a constant time
headway (it never drives closer than ``min_gap + time_headway * v`` to the
vehicle ahead). Now and then a vehicle changes to a neighbouring lane along
a smooth (half-cosine) lateral profile *without* checking the target lane,
as careless drivers do; those merges are where collisions come from. The
section is a ring in x (vehicles leaving at x = W re-enter at x = 0 and
follow across the seam), and so is collision detection: besides the pairs in
the W x H section, the vehicles near the seam are compared across it
(``ring_collisions``).

Every step the colliding pairs are found by the spatial grid and, when
asked, by fcl's dynamic AABB tree and by all pairs, timed separately.
Lengths in metres, speeds in m/s, times in seconds, angles in radians.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motionlab.geometry.broadphase import (
    PAIR_BLOCK,
    CollisionPairs,
    FclBroadphase,
    SpatialGrid,
    all_pairs_collisions,
    fcl_manager_collisions,
)
from motionlab.geometry.budget import Cost, require_memory
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import ProgressCallback
from motionlab.geometry.validation import described, finite_float, integer, positive_float, progress_callback
from motionlab.geometry.vehicles import Fleet, VehicleShape

LOGGER = logging.getLogger(__name__)

CAR = VehicleShape(
    np.array([[-2.25, -0.9], [1.75, -0.9], [2.25, -0.6], [2.25, 0.6], [1.75, 0.9], [-2.25, 0.9]]), "car"
)
"""A 4.5 m x 1.8 m car with a chamfered front, reference point at its centre."""

TRUCK = VehicleShape.rectangle(12.0, 2.5, "truck")
"""A 12 m x 2.5 m truck."""

METHODS = ("grid", "fcl", "all_pairs")
"""Collision-detection methods the simulator can run and time."""

VEHICLE_BYTES = {"grid": 1_000, "fcl": 3_000, "all_pairs": 0}
"""Memory per vehicle of each method's set-up, bytes (measured: ~640 for the state and grid, ~1,900 more for fcl's objects)."""
VEHICLE_STEP_BYTES = 200
"""Memory per vehicle and step: the pose history (kept twice while the run is assembled) and the pairs (measured <= 160)."""
STEP_BYTES = 500
"""Memory per step besides the vehicles: the history's array objects (bytes)."""
PAIR_BYTES = 100
"""Memory per pair of a narrow-phase block (``motionlab.geometry.broadphase.PAIR_BLOCK`` pairs at most), bytes
(tracemalloc on full 4,000,000-pair blocks: ~60 for all pairs, ~80 for the grid)."""
STEP_S = 0.01
"""Time per step besides the vehicles (seconds)."""
VEHICLE_STEP_S = {"grid": 1e-5, "fcl": 2e-4, "all_pairs": 0.0}
"""Time per vehicle and step of each method (measured ~5 us for the grid and ~100-190 us for fcl on 2 busy cores)."""
PAIR_STEP_S = 2e-7
"""Time per pair and step of the narrow phase: every pair for all pairs, the candidates for the grid
(measured ~0.05-0.11 us for all pairs and ~0.06-0.11 us for the grid, every pair a candidate)."""


def grid_pairs(n: int, spacing: float | None, options: HighwayOptions) -> float:
    """Expected pairs the spatial grid examines per step on ``n`` vehicles spread evenly over the highway.

    Each vehicle examines the vehicles in the 3 x 3 super-cells of k x k
    cells around it (``motionlab.geometry.broadphase``), a square of side 3 k d,
    k = ceil(2R/d), R the truck's circumradius; on the W x H section that
    holds the share min(1, 3kd/W) min(1, 3kd/H) of the others, and each pair
    is examined once. It grows with d beyond 2R (up to all N (N - 1) / 2
    pairs) and stays near its d = 2R value for any smaller d.

    Raises
    ------
    InputError
        Naming ``grid.spacing (d)`` if ``spacing`` is not a positive number.
    """
    grid = SpatialGrid(TRUCK.circumradius, CAR.inradius, spacing)
    side = 3.0 * grid.reach * grid.spacing
    share = min(1.0, side / options.length(n)) * min(1.0, side / options.height)
    return 0.5 * n * (n - 1) * share


def traffic_cost(
    n: int,
    steps: int,
    methods: Sequence[str],
    spacing: float | None = None,
    options: HighwayOptions | None = None,
    fields: tuple[str, str, str] = ("n", "steps", "grid.spacing (d)"),
) -> tuple[Cost, Cost, Cost]:
    """Estimated cost of ``simulate_traffic(n, steps, options=options, spacing=spacing, methods=methods)``.

    Three pieces: the vehicles' set-up, the steps, and the grid's pairs at
    spacing d (``grid_pairs``); they name ``fields`` in that order (the CLI
    passes ``--n``, ``--steps`` and ``--d``). A narrow phase holds one block
    of pairs at a time, so the pairs' memory stops growing at a block.
    """
    options = HighwayOptions() if options is None else options
    n_field, steps_field, spacing_field = fields
    chosen = {"grid", *methods}
    per_vehicle = sum(VEHICLE_BYTES[m] for m in chosen)
    all_pairs = ("all_pairs" in chosen) * n * (n - 1) / 2
    per_step_s = STEP_S + n * sum(VEHICLE_STEP_S[m] for m in chosen) + PAIR_STEP_S * all_pairs
    setup = Cost(n_field, f"{n:,} vehicles", float(n) * per_vehicle + _block_bytes(all_pairs, n), 0.0)
    run = Cost(steps_field, f"{steps:,} steps of {n:,} vehicles", float(steps) * (n * VEHICLE_STEP_BYTES + STEP_BYTES), steps * per_step_s)
    pairs = grid_pairs(n, spacing, options)
    d = "2R" if spacing is None else f"{spacing:g} m"
    grid = Cost(spacing_field, f"{steps:,} steps of ~{pairs:,.0f} grid pairs (d = {d})", _block_bytes(pairs, n), steps * PAIR_STEP_S * pairs)
    return setup, run, grid


def _block_bytes(pairs: float, n: int) -> float:
    """Peak memory of a narrow phase over ``pairs`` pairs of ``n`` vehicles, in blocks of ``PAIR_BLOCK`` (+ one vehicle's)."""
    return min(pairs, PAIR_BLOCK + n) * PAIR_BYTES


@dataclass(frozen=True)
class HighwayOptions:
    """Highway geometry and driver behaviour.

    Attributes
    ----------
    lanes
        Number of lanes (>= 1).
    lane_width
        Lane width (m).
    density
        Vehicles per km per lane; sets the section length W = N / (lanes * density) km.
        20-30 is busy free flow, 40+ is dense traffic.
    truck_share
        Fraction of vehicles that are trucks, in [0, 1].
    speed_range
        (min, max) desired speeds (m/s), drawn uniformly per vehicle.
    time_headway
        Time gap a follower keeps to its leader (s).
    min_gap
        Standstill bumper-to-bumper gap (m).
    acceleration
        Largest speed gain per second (m/s^2).
    braking
        Largest speed loss per second (m/s^2); a vehicle cut off closer than
        it can brake for hits the one in front.
    lane_change_rate
        Lane changes started per vehicle per second.
    careless_share
        Probability that a lane change skips the gap check, in [0, 1].
    lane_change_time
        Duration of one lane change at or above the lowest desired speed (s).
    dt
        Simulation time step (s).
    """

    lanes: int = 4
    lane_width: float = 3.7
    density: float = 30.0
    truck_share: float = 0.15
    speed_range: tuple[float, float] = (22.0, 36.0)
    time_headway: float = 1.0
    min_gap: float = 2.0
    acceleration: float = 2.0
    braking: float = 6.0
    lane_change_rate: float = 0.05
    careless_share: float = 0.1
    lane_change_time: float = 3.0
    dt: float = 0.1

    def __post_init__(self) -> None:
        integer(self.lanes, "highway.lanes", 1, "an integer >= 1")
        for name in ("lane_width", "density", "time_headway", "acceleration", "braking", "lane_change_time", "dt"):
            positive_float(getattr(self, name), f"highway.{name}")
        for name in ("min_gap", "lane_change_rate"):
            if finite_float(getattr(self, name), f"highway.{name}") < 0.0:
                raise InputError(f"highway.{name}: expected a number >= 0, got {getattr(self, name)!r}")
        for name in ("truck_share", "careless_share"):
            if not 0.0 <= finite_float(getattr(self, name), f"highway.{name}") <= 1.0:
                raise InputError(f"highway.{name}: expected a fraction in [0, 1], got {getattr(self, name)!r}")
        if len(np.shape(self.speed_range)) != 1 or len(self.speed_range) != 2:
            raise InputError(f"highway.speed_range: expected (min, max) in m/s, got {self.speed_range!r}")
        low, high = (finite_float(v, "highway.speed_range") for v in self.speed_range)
        if not 0.0 < low <= high:
            raise InputError(f"highway.speed_range: expected 0 < min <= max, got {self.speed_range!r}")

    @property
    def height(self) -> float:
        """Section height H = lanes * lane_width (m)."""
        return self.lanes * self.lane_width

    def length(self, n: int) -> float:
        """Section length W (m) holding ``n`` vehicles at ``density``."""
        return 1000.0 * n / (self.lanes * self.density)

    def lane_center(self, lane: ArrayLike) -> NDArray[np.float64]:
        """y (m) of the centre line of (possibly fractional) lane indices."""
        return (np.asarray(lane) + 0.5) * self.lane_width


@dataclass(frozen=True)
class TrafficState:
    """Per-vehicle state arrays, all (N,): positions, lanes, speeds and lane-change progress."""

    x: NDArray[np.float64]
    lane_from: NDArray[np.int64]
    lane_to: NDArray[np.int64]
    progress: NDArray[np.float64]  # of the current lane change in [0, 1]; 1 when none
    speed: NDArray[np.float64]
    desired_speed: NDArray[np.float64]


def _lengths(fleet: Fleet) -> NDArray[np.float64]:
    """(N,) vehicle lengths along x (m); the fleet's padding repeats real vertices."""
    return np.ptp(fleet.local_vertices[..., 0], axis=1)


def _longest_drawable(options: HighwayOptions) -> float:
    """Length (m) of the longest vehicle type ``options`` can draw: a truck unless ``truck_share`` is 0."""
    return float(_lengths(Fleet.of([CAR, TRUCK], [0, 1] if options.truck_share > 0.0 else [0])).max())


def _no_room(n: int, options: HighwayOptions, slot: float, longest: float) -> InputError:
    """The error for a lane that leaves ``slot`` m per vehicle, less than ``longest`` (m) plus ``min_gap``.

    It names what the user can change: ``n`` where too few vehicles make the
    section W too short (a lane filled at ``density`` would have room: one
    vehicle in fewer than every lane), else ``highway.density``. The fewest
    vehicles it gives put at most one in each lane, on a section long enough
    for the longest vehicle type that can be drawn.
    """
    need = longest + options.min_gap
    if 1000.0 / options.density < need:
        return InputError(
            f"highway.density: {options.density} vehicles/km/lane leaves {slot:.1f} m per vehicle, "
            f"less than the longest vehicle ({longest:.1f} m) plus min_gap"
        )
    fewest = math.ceil((_longest_drawable(options) + options.min_gap) * options.lanes * options.density / 1000.0)
    return InputError(
        f"n: {n} vehicles on {options.lanes} lanes at {options.density} vehicles/km/lane make a section of "
        f"{options.length(n):.1f} m, {slot:.1f} m per vehicle, less than the longest vehicle ({longest:.1f} m) "
        f"plus min_gap ({options.min_gap:g} m); expected at least {fewest} vehicles"
    )


def initial_traffic(
    n: int, options: HighwayOptions, rng: np.random.Generator
) -> tuple[Fleet, TrafficState, float]:
    """``n`` vehicles spread over the lanes without overlaps; returns (fleet, state, W in m).

    Raises
    ------
    InputError
        If ``n`` < 1 or the density leaves no room for a vehicle and its gap.
    """
    integer(n, "n", 1, "a positive number of vehicles")
    fleet = Fleet.of([CAR, TRUCK], (rng.random(n) < options.truck_share).astype(np.int64))
    width = options.length(n)
    lane = rng.permutation(np.arange(n) % options.lanes)
    x = np.empty(n)
    longest = _longest_drawable(options)  # whatever is drawn, so whether n fits does not depend on the seed
    for k in range(options.lanes):  # one iteration per lane, vectorized within
        members = np.flatnonzero(lane == k)
        slot = width / max(len(members), 1)
        slack = slot - longest - options.min_gap
        if slack < 0.0:
            raise _no_room(n, options, slot, longest)
        x[members] = np.arange(len(members)) * slot + rng.uniform(0.0, slack, len(members))
    desired = rng.uniform(*options.speed_range, n)
    state = TrafficState(x, lane, lane.copy(), np.ones(n), desired.copy(), desired)
    return fleet, state, width


def _leader_gaps(
    state: TrafficState, lengths: NDArray[np.float64], width: float
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Bumper-to-bumper gap (m) to, and index of, the nearest vehicle ahead in each vehicle's lanes.

    The road is a ring in x. A vehicle changing lanes occupies both its old
    and its new lane, for itself and for the vehicles behind it. A vehicle
    alone in its lanes has gap inf and itself as leader.
    """
    n = len(state.x)
    changing = np.flatnonzero(state.lane_from != state.lane_to)
    vehicle = np.concatenate([np.arange(n), changing])
    lane = np.concatenate([state.lane_to, state.lane_from[changing]])
    order = np.lexsort((state.x[vehicle], lane))
    lane = lane[order]
    following = np.roll(np.arange(len(order)), -1)
    first_of_lane = np.r_[0, np.flatnonzero(np.diff(lane)) + 1]
    following[np.r_[first_of_lane[1:], len(order)] - 1] = first_of_lane
    me, leader = vehicle[order], vehicle[order[following]]
    ahead = np.mod(state.x[leader] - state.x[me], width)
    gap = np.where(leader == me, np.inf, ahead - 0.5 * (lengths[leader] + lengths[me]))
    nearest = np.lexsort((gap, me))  # per vehicle, its smallest gap first
    first = np.r_[True, me[nearest][1:] != me[nearest][:-1]]
    gaps, leaders = np.empty(n), np.empty(n, dtype=np.int64)
    gaps[me[nearest][first]], leaders[me[nearest][first]] = gap[nearest][first], leader[nearest][first]
    return gaps, leaders


def _lane_change_starts(
    state: TrafficState, lengths: NDArray[np.float64], width: float, options: HighwayOptions, rng: np.random.Generator
) -> NDArray[np.int64]:
    """Target lane of every vehicle after drawing this step's lane-change starts (gap acceptance).

    A change is attempted at ``lane_change_rate`` per second by vehicles not
    already changing. It goes ahead if the gaps ahead in both lanes and the
    gap of the new follower stay at least min_gap + time_headway * v, or
    regardless of gaps for a ``careless_share`` of drivers.
    """
    n = len(state.x)
    free = state.lane_from == state.lane_to
    trying = free & (rng.random(n) < options.lane_change_rate * options.dt)
    side = np.where(rng.random(n) < 0.5, -1, 1)
    side = np.where((state.lane_to + side < 0) | (state.lane_to + side >= options.lanes), -side, side)
    trying &= (state.lane_to + side >= 0) & (state.lane_to + side < options.lanes)
    target = np.where(trying, state.lane_to + side, state.lane_to)
    trial = TrafficState(state.x, state.lane_to, target, state.progress, state.speed, state.desired_speed)
    gaps, leaders = _leader_gaps(trial, lengths, width)
    short = gaps < options.min_gap + options.time_headway * state.speed
    blocked = short.copy()
    blocked[leaders[short & trying[leaders] & (leaders != np.arange(n))]] = True  # would cut off a follower
    go = trying & (~blocked | (rng.random(n) < options.careless_share))
    return np.where(go, target, state.lane_to)


def advance(
    state: TrafficState,
    fleet: Fleet,
    width: float,
    options: HighwayOptions,
    rng: np.random.Generator,
    colliding: NDArray[np.int64] | None = None,
) -> TrafficState:
    """One time step ``options.dt``: car following, lane changes, motion along x.

    ``colliding`` (P, 2) pairs found at this step: the rear vehicle of each
    pair drops back (its speed becomes half the front vehicle's), so crashed
    vehicles separate instead of driving on interlocked.
    """
    dt = options.dt
    lengths = _lengths(fleet)
    gaps, _ = _leader_gaps(state, lengths, width)
    safe = np.maximum(0.0, (gaps - options.min_gap) / options.time_headway)
    wanted = np.minimum.reduce([state.speed + options.acceleration * dt, state.desired_speed, safe])
    speed = np.maximum(wanted, np.maximum(0.0, state.speed - options.braking * dt))
    if colliding is not None and len(colliding):
        first, second = colliding[:, 0], colliding[:, 1]
        second_ahead = np.mod(state.x[second] - state.x[first], width) < 0.5 * width
        rear, front = np.where(second_ahead, first, second), np.where(second_ahead, second, first)
        np.minimum.at(speed, rear, 0.5 * state.speed[front])
    progress = np.minimum(1.0, state.progress + dt * _change_rate(speed, options))
    done = progress >= 1.0
    lane_from = np.where(done, state.lane_to, state.lane_from)
    settled = TrafficState(state.x, lane_from, state.lane_to, progress, speed, state.desired_speed)
    lane_to = _lane_change_starts(settled, lengths, width, options, rng)
    progress = np.where(lane_to != state.lane_to, 0.0, progress)
    return TrafficState(np.mod(state.x + speed * dt, width), lane_from, lane_to, progress, speed, state.desired_speed)


def _change_rate(speed: NDArray[np.float64], options: HighwayOptions) -> NDArray[np.float64]:
    """Lane-change progress per second: 1 / lane_change_time, slower below the lowest desired speed.

    Tying lateral motion to forward speed keeps the heading small (a car
    stopped in a jam does not slide sideways).
    """
    return np.minimum(1.0, speed / options.speed_range[0]) / options.lane_change_time


def poses(state: TrafficState, options: HighwayOptions) -> NDArray[np.float64]:
    """(N, 3) poses (x, y, theta): y follows the half-cosine lane-change profile, theta its slope."""
    blend = 0.5 * (1.0 - np.cos(np.pi * state.progress))
    lateral = options.lane_width * (state.lane_to - state.lane_from)
    y = options.lane_center(state.lane_from) + blend * lateral
    y_rate = lateral * 0.5 * np.pi * np.sin(np.pi * state.progress) * _change_rate(state.speed, options)
    return np.column_stack([state.x, y, np.arctan2(y_rate, np.maximum(state.speed, 1e-6))])


@dataclass(frozen=True)
class TrafficRun:
    """A simulated run and its collision reports.

    Attributes
    ----------
    fleet
        The vehicles (shapes and kinds).
    options
        Highway options used.
    width, height
        Section size W x H (m).
    poses
        (steps, N, 3) vehicle poses per step (24 N steps bytes, kept for the pictures).
    pairs
        Per step, the (P, 2) colliding pairs found by the grid, across the ring's seam included.
    seconds
        Total collision-detection time (s) per method run ("grid", "fcl",
        "all_pairs"); fcl includes registering the objects once.
    agree
        Whether every method reported the same pairs at every step.
    grid
        The spatial grid used.
    """

    fleet: Fleet
    options: HighwayOptions
    width: float
    height: float
    poses: NDArray[np.float64]
    pairs: list[NDArray[np.int64]]
    seconds: dict[str, float]
    agree: bool
    grid: SpatialGrid = field(repr=False)

    @property
    def pairs_per_step(self) -> list[int]:
        """Number of colliding pairs at each step."""
        return [len(p) for p in self.pairs]


Detector = Callable[[Fleet, NDArray[np.float64]], CollisionPairs]
"""A collision detector for any fleet: its colliding pairs at (N, 3) poses."""


SEAM_TOLERANCE = 1e-9
"""Widening of the bounding-circle test across the seam, relative to the section's length (at least 1 m):
moving a vehicle on by W rounds its x, and a pair left out must be one the exact test would refuse."""


def seam_candidates(fleet: Fleet, poses_now: NDArray[np.float64], width: float) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """The vehicles that may touch across the ring's seam (x = W is x = 0), placed side by side.

    Those with x >= W - 2R (R: the fleet's largest circumradius) stay where
    they are and those with x < 2R move on by W; of them, only the ones whose
    bounding circle meets one of the other group's are kept. Returns their
    indices (M,) and poses (M, 3), M = 0 when no pair can touch across the
    seam; on a ring shorter than 4R a vehicle can be in both groups (and
    meet its own copy).
    """
    reach = 2.0 * fleet.circumradius
    tail = np.flatnonzero(poses_now[:, 0] >= width - reach)
    head = np.flatnonzero(poses_now[:, 0] < reach)
    moved = poses_now[head].copy()
    moved[:, 0] += width
    gap = moved[None, :, :2] - poses_now[tail][:, None, :2]
    sums = fleet.radii[tail][:, None] + fleet.radii[head][None, :] + SEAM_TOLERANCE * max(1.0, width)
    meets = np.hypot(gap[..., 0], gap[..., 1]) <= sums  # (tail, head)
    near_tail, near_head = np.flatnonzero(meets.any(axis=1)), np.flatnonzero(meets.any(axis=0))
    return np.concatenate([tail[near_tail], head[near_head]]), np.vstack([poses_now[tail[near_tail]], moved[near_head]])


def ring_collisions(
    planar: Callable[[NDArray[np.float64]], CollisionPairs],
    subset: Detector,
    fleet: Fleet,
    poses_now: NDArray[np.float64],
    width: float,
) -> NDArray[np.int64]:
    """Colliding pairs (P, 2), i < j, sorted, of ``fleet`` at ``poses_now`` on the ring road of length ``width`` (m).

    ``planar`` finds the pairs within the W x H section; ``subset``, the same
    method on a sub-fleet, finds those across the seam among ``seam_candidates``.
    """
    pairs = planar(poses_now).pairs
    index, moved = seam_candidates(fleet, poses_now, width)
    if len(index) == 0:
        return pairs
    across = index[subset(Fleet.of(fleet.shapes, fleet.kinds[index]), moved).pairs]
    across = np.sort(across[across[:, 0] != across[:, 1]], axis=1)  # not a vehicle against its own copy
    return np.unique(np.vstack([pairs, across]), axis=0).astype(np.int64)


def simulate_traffic(
    n: int,
    steps: int,
    *,
    seed: int | None = None,
    options: HighwayOptions | None = None,
    spacing: float | None = None,
    methods: Sequence[str] = ("grid", "fcl"),
    progress: ProgressCallback | None = None,
) -> TrafficRun:
    """Simulate ``steps`` steps of ``n`` vehicles, detecting collisions each step with ``methods``.

    Parameters
    ----------
    n, steps
        Vehicle count and number of steps (each ``options.dt`` seconds).
    seed
        Seed of the numpy generator that draws the traffic: a non-negative
        integer, or None for fresh entropy.
    options
        Highway options; None uses the defaults.
    spacing
        Grid cell size d (m); None picks 2R.
    methods
        Subset of ``METHODS``; "grid" always runs (it supplies ``pairs``).
    progress
        Called as ``progress(done, total)`` after each step.

    Raises
    ------
    InputError
        On a bad count, seed, option, spacing, method name or progress callback.
    """
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0):
        raise InputError(f"seed: expected a non-negative integer or None, got {seed!r}")
    integer(steps, "steps", 1, "a positive number of steps")
    progress_callback(progress)
    if isinstance(methods, str):  # a string is a sequence of its letters
        raise InputError(f"methods: expected a list of method names such as ['grid', 'fcl'], got {described(methods)}")
    unknown = sorted(set(methods) - set(METHODS))
    if unknown:
        raise InputError(f"methods: unknown {unknown}; expected some of {list(METHODS)}")
    options = HighwayOptions() if options is None else options
    if not isinstance(options, HighwayOptions):
        raise InputError(f"options: expected a HighwayOptions, got {options!r}")
    integer(n, "n", 1, "a positive number of vehicles")
    for cost in traffic_cost(n, steps, methods, spacing, options):
        require_memory(cost)
    rng = np.random.default_rng(seed)
    fleet, state, width = initial_traffic(n, options, rng)
    grid = SpatialGrid.for_fleet(fleet, spacing)
    chosen = ["grid", *(m for m in METHODS[1:] if m in methods)]
    seconds = dict.fromkeys(chosen, 0.0)
    detectors: dict[str, tuple[Callable[[NDArray[np.float64]], CollisionPairs], Detector]] = {
        "grid": (lambda p: grid.collisions(fleet, p), grid.collisions),
        "all_pairs": (lambda p: all_pairs_collisions(fleet, p), all_pairs_collisions),
    }
    if "fcl" in chosen:
        started = time.perf_counter()
        detectors["fcl"] = (FclBroadphase(fleet).collisions, fcl_manager_collisions)  # registering counts as fcl time
        seconds["fcl"] += time.perf_counter() - started
    history, found, agree = [], [], True
    for step in range(steps):
        current = poses(state, options)
        reports: dict[str, NDArray[np.int64]] = {}
        for method in chosen:
            started = time.perf_counter()
            reports[method] = ring_collisions(*detectors[method], fleet, current, width)
            seconds[method] += time.perf_counter() - started
        agree &= all(np.array_equal(reports[m], reports["grid"]) for m in chosen)
        history.append(current)
        found.append(reports["grid"])
        state = advance(state, fleet, width, options, rng, reports["grid"])
        if progress is not None:
            progress(step + 1, steps)
    LOGGER.info("traffic: %d vehicles, %d steps, %d colliding pairs in total", n, steps, sum(map(len, found)))
    return TrafficRun(fleet, options, width, options.height, np.array(history), found, seconds, agree, grid)
