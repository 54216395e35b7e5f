"""The C-space of a disk fleet: exact validity, clearance and free-space sampling among obstacles.

A configuration is valid when every disk lies inside the workspace, overlaps
no obstacle, and overlaps no other disk; touching (zero clearance) is valid.
Straight-line motions are checked exactly (see ``motionlab.geometry.disk_fleet_kernels``):
one compiled call per state or per edge, so nothing tunnels through a thin
obstacle and no resolution has to be chosen.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from motionlab.geometry import disk_fleet_kernels as kernels
from motionlab.geometry.budget import require_grid_fits
from motionlab.geometry.compiled_random import seed_from
from motionlab.geometry.errors import InputError
from motionlab.geometry.obstacle_set import ObstacleSet
from motionlab.geometry.shapes import Rectangle, Shape
from motionlab.geometry.types import Array, BoolArray
from motionlab.geometry.validation import require_type, short_repr, unit_fraction
from motionlab.planning.cspace.path_metrics import fleet_path_length, fleet_turning_angle
from motionlab.planning.cspace.protocol import CompiledClearance
from motionlab.planning.cspace.sampling import REJECTION_ROUNDS, require_count, require_generator, shortfall
from motionlab.planning.cspace.topology import RealVectorBlock, Topology
from motionlab.planning.problem import Scenario, named_obstacles, robot_of
from motionlab.robots.disk_fleet import DiskFleet


SAMPLING_CHECKS_PER_CALL = 3_000_000
"""Disk checks one free-sampling call may make at worst (about 3 ms compiled); see ``free_batch_limit``."""


FLOAT_BYTES = 8
"""Bytes of one float64 coordinate of a sampled configuration."""

UNCHECKED_SAMPLE_BYTES = 64 * 2**20
"""``sample_free`` asks for the available memory (``psutil``, ~170 us) only for a request larger than this.

The planners' samplers call it for batches of at most 256 rows, which take less time than that question.
"""


def _rows(q: Array, dimension: int, field: str = "q") -> Array:
    """``q``, one configuration (d,) or a batch (M, d), as contiguous float rows (M, d).

    Raises
    ------
    InputError
        Naming ``field`` if ``q`` is not numbers of either shape: 16 numbers for an
        8-D fleet were read as two configurations, and (4, 4) as (2, 8).
    """
    if isinstance(q, np.ndarray) and q.dtype == np.float64 and q.flags.c_contiguous and q.shape[-1:] == (dimension,) and q.ndim <= 2:
        return q.reshape(-1, dimension)  # the callers' usual case, without the conversions below (Klampt's hooks call this)
    expected = f"an array of shape ({dimension},) or (M, {dimension})"
    try:
        rows = np.asarray(q, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{field}: expected {expected} of numbers, got {short_repr(q)}") from None
    if rows.ndim not in (1, 2) or rows.shape[-1] != dimension:
        raise InputError(f"{field}: expected {expected}, got shape {rows.shape}")
    return np.ascontiguousarray(rows.reshape(-1, dimension))


def _one(q: Array, dimension: int, field: str = "q") -> Array:
    """``q`` as the single row (1, d) of one configuration; a batch of several is an ``InputError`` naming ``field``."""
    rows = _rows(q, dimension, field)
    if len(rows) != 1:
        raise InputError(f"{field}: expected one configuration of shape ({dimension},), got {len(rows)} rows")
    return rows


def _edges(q0: Array, q1: Array, dimension: int) -> tuple[Array, Array]:
    """Start and end rows (M, d) of M motions; a different number of each is an ``InputError``."""
    start, end = _rows(q0, dimension, "q0"), _rows(q1, dimension, "q1")
    if start.shape != end.shape:
        raise InputError(f"q0, q1: expected as many start as end configurations, got {len(start)} and {len(end)}")
    return start, end


class DiskFleetChecker:
    """Validity, clearance and free-space sampling for ``fleet`` in ``workspace`` among ``obstacles``."""

    def __init__(self, workspace: Rectangle, fleet: DiskFleet, obstacles: Sequence[Shape], obstacle_names: Sequence[str]) -> None:
        """The checker of ``fleet`` in ``workspace`` among ``obstacles``, one name each in ``obstacle_names``.

        Raises
        ------
        InputError
            Naming the argument, as a ``Scenario`` checks them (``named_obstacles``), or ``fleet``
            if it is not a ``DiskFleet``.
        """
        obstacles, obstacle_names = named_obstacles(workspace, obstacles, obstacle_names)
        require_type(fleet, DiskFleet, "fleet", "a DiskFleet")
        self.workspace = workspace
        self.fleet = fleet
        packed = ObstacleSet.from_shapes(list(obstacles))
        self._circles = np.ascontiguousarray(packed.circles)
        self._polygons = np.ascontiguousarray(packed.polygons)
        self._bounds = np.array([workspace.xmin, workspace.ymin, workspace.xmax, workspace.ymax])
        self._radii = np.ascontiguousarray(fleet.radii, dtype=float)
        self._column_names = [obstacle_names[i] for i in packed.circle_index + packed.polygon_index]
        self._centre_low, self._centre_high = fleet.center_bounds(workspace)

    def state_clearance(self, q: Array) -> Array:
        """(M,) exact clearance of configurations (M, 2N) or (2N,); negative means a collision."""
        rows = _rows(q, self.fleet.dimension)
        return kernels.state_clearance(rows, self._radii, self._bounds, self._circles, self._polygons, -np.inf)

    def motion_clearance(self, q0: Array, q1: Array) -> Array:
        """(M,) exact minimum clearance along straight-line motions q0 -> q1, each (M, 2N); -inf for a non-finite endpoint."""
        return self._motion_gaps(q0, q1, -np.inf)

    def _motion_gaps(self, q0: Array, q1: Array, stop_below: float) -> Array:
        """(M,) the kernel's clearance of motions q0 -> q1 (it may stop once below ``stop_below``)."""
        start, end = _edges(q0, q1, self.fleet.dimension)
        return kernels.motion_clearance(start, end, self._radii, self._bounds, self._circles, self._polygons, stop_below)

    def are_valid(self, q: Array) -> BoolArray:
        """(M,) whether each configuration of (M, 2N) is collision-free and inside the workspace."""
        rows = _rows(q, self.fleet.dimension)
        return kernels.state_clearance(rows, self._radii, self._bounds, self._circles, self._polygons, 0.0) >= 0.0

    def are_motions_valid(self, q0: Array, q1: Array) -> BoolArray:
        """(M,) whether each straight-line motion q0[i] -> q1[i] is collision-free throughout (exact)."""
        return self._motion_gaps(q0, q1, 0.0) >= 0.0

    def is_valid(self, q: Array) -> bool:
        """Whether one configuration (2N,) is collision-free and inside the workspace."""
        rows = _one(q, self.fleet.dimension)
        return bool(kernels.state_clearance(rows, self._radii, self._bounds, self._circles, self._polygons, 0.0)[0] >= 0.0)

    def is_motion_valid(self, q0: Array, q1: Array) -> bool:
        """Whether the straight-line motion q0 -> q1 is collision-free throughout (exact); False for a non-finite endpoint."""
        d = self.fleet.dimension
        start, end = _one(q0, d, "q0"), _one(q1, d, "q1")
        return bool(kernels.motion_clearance(start, end, self._radii, self._bounds, self._circles, self._polygons, 0.0)[0] >= 0.0)

    def path_clearance(self, path: Array) -> float:
        """Exact minimum clearance along a piecewise-linear path (k, 2N), k >= 1; -inf if a waypoint is not finite."""
        path = _rows(path, self.fleet.dimension, "path")
        if len(path) == 0:
            raise InputError("path: expected at least one configuration, got none")
        if len(path) == 1:
            return float(self.state_clearance(path)[0])
        return float(self.motion_clearance(path[:-1], path[1:]).min())

    @property
    def free_batch_limit(self) -> int:
        """Most rows one ``sample_free`` call should be asked for, so that a call stays within about 3 ms.

        A call may spend ``REJECTION_ROUNDS * 4 * N`` disk draws per row, each
        checked against every obstacle (a polygon counts once per vertex) and,
        once all N are placed, against the other disks; at ~1 ns per check that
        bounds the rows. Deterministic (no clock), so seeded runs repeat.
        """
        obstacle_work = len(self._circles) + int(np.prod(self._polygons.shape[:2]))
        per_row = REJECTION_ROUNDS * 4 * self.fleet.count * (obstacle_work + self.fleet.count)
        return max(1, int(SAMPLING_CHECKS_PER_CALL // per_row))

    def sample_free(self, rng: np.random.Generator, count: int) -> Array:
        """Exactly ``count`` collision-free configurations (count, 2N), uniform over the free space.

        One compiled call, seeded from ``rng``, draws them
        (``kernels.sample_free_configurations``): each disk's position by
        rejection against the walls and the obstacles alone, then whole
        configurations rejected if two disks overlap. Both steps are exact
        rejection, so the samples are uniform on the free space; placing
        disks separately raises the acceptance rate from the product of the
        per-disk rates to roughly the rate of the disk-disk test. It gives up
        after ``REJECTION_ROUNDS`` x 4 draws per disk of every asked-for row.

        Raises
        ------
        InputError
            If ``rng`` is not a ``numpy.random.Generator``, ``count`` is not a non-negative integer,
            or ``count`` rows would not fit in the memory available now.
        SamplingError
            If it finds fewer; ``error.found`` holds the ones it found.
        """
        require_generator(rng)
        count = require_count(count)
        if count * self.fleet.dimension * FLOAT_BYTES > UNCHECKED_SAMPLE_BYTES:
            require_grid_fits(count, self.fleet.dimension * FLOAT_BYTES, "count", f"{count:,} configurations of {self.fleet.dimension} numbers")
        max_draws = REJECTION_ROUNDS * 4 * self.fleet.count * count
        found = kernels.sample_free_configurations(
            seed_from(rng), count, self._centre_low, self._centre_high, self._radii, self._bounds, self._circles, self._polygons, max_draws
        )
        if len(found) < count:
            raise shortfall(found, count, max_draws)
        return found

    def explain_invalid(self, q: Array) -> str | None:
        """Why a configuration is invalid, naming disks and obstacles; None if it is valid.

        Valid means what the planners' check says (``state_clearance`` >= 0), and each reason
        below is that check's own arithmetic, so a disk exactly tangent to a wall is
        judged the same way here as by the planners.
        """
        rows = _one(q, self.fleet.dimension)
        if self.state_clearance(rows)[0] >= 0.0:
            return None
        unreal = np.flatnonzero(~np.isfinite(rows[0]))
        if len(unreal):  # NaN compares false everywhere below, and was blamed on an obstacle
            axis = int(unreal[0])
            return f"coordinate {axis} of disk {axis // 2} is {rows[0, axis]:g}, not a finite number"
        c = rows.reshape(self.fleet.count, 2)
        ws, r = self.workspace, self._radii
        wall_gap = np.min([c[:, 0] - ws.xmin - r, ws.xmax - c[:, 0] - r, c[:, 1] - ws.ymin - r, ws.ymax - c[:, 1] - r], axis=0)
        outside = np.flatnonzero(wall_gap < 0.0)
        if len(outside):
            k = int(outside[0])
            return (
                f"disk {k} at ({c[k, 0]:g}, {c[k, 1]:g}) with radius {r[k]:g} leaves the workspace "
                f"[{ws.xmin:g}, {ws.ymin:g}, {ws.xmax:g}, {ws.ymax:g}]"
            )
        gaps = kernels.disk_obstacle_gaps(np.ascontiguousarray(c), r, self._circles, self._polygons)
        hit = np.argwhere(gaps < 0.0)
        if len(hit):
            k, o = hit[0]
            return f"disk {k} at ({c[k, 0]:g}, {c[k, 1]:g}) collides with obstacle '{self._column_names[o]}'"
        i, j = np.triu_indices(self.fleet.count, 1)
        apart = np.hypot(*(c[i] - c[j]).T)
        overlapping = np.flatnonzero(apart - r[i] - r[j] < 0.0)
        if len(overlapping):
            a, b, d = i[overlapping[0]], j[overlapping[0]], float(apart[overlapping[0]])
            return f"disks {a} and {b} collide (centres {d:g} apart, radii {r[a]:g} + {r[b]:g})"
        return f"its clearance is {self.state_clearance(rows)[0]:g}, below zero"


class DiskFleetCSpace(DiskFleetChecker):
    """The C-space of a disk fleet: R^2 x ... x R^2, one plane per disk, with the exact checks above.

    Disk k's plane is bounded by the workspace shrunk by its radius
    (``DiskFleet.center_bounds``), so every sampled centre keeps its disk
    inside. Edges are straight lines in every plane, which is what OMPL
    interpolates, so OMPL's discrete motion check applies too.
    """

    discrete_motion_refusal: str | None = None

    def __init__(self, scenario: Scenario) -> None:
        fleet = robot_of(scenario, DiskFleet)  # an InputError naming the scenario's other model
        super().__init__(scenario.workspace, fleet, scenario.obstacles, scenario.obstacle_names)
        self.low, self.high = fleet.center_bounds(scenario.workspace)
        self.topology: Topology = tuple(
            RealVectorBlock(tuple(self.low[2 * k : 2 * k + 2].tolist()), tuple(self.high[2 * k : 2 * k + 2].tolist()), f"disk{k}")
            for k in range(fleet.count)
        )
        self.compiled_clearance = CompiledClearance(
            kernels.state_clearance,
            kernels.motion_clearance,
            (self._radii, self._bounds, self._circles, self._polygons),
            DiskFleetChecker.is_valid,
            DiskFleetChecker.is_motion_valid,
        )
        """The exact kernels of ``is_valid``/``is_motion_valid``, callable from compiled code."""

    @property
    def dimension(self) -> int:
        """C-space dimension 2N."""
        return self.fleet.dimension

    def sample(self, rng: np.random.Generator) -> Array:
        """One configuration (2N,) uniform in the bounds, valid or not."""
        return require_generator(rng).uniform(self.low, self.high)

    def distance(self, a: Array, b: Array) -> float:
        """Sum over disks of the distance between their centres in ``a`` and ``b`` (workspace units): OMPL's compound metric here.

        Raises
        ------
        InputError
            If ``a`` or ``b`` is not one configuration (2N,).
        """
        d = self.fleet.dimension
        return fleet_path_length(np.concatenate([_one(a, d, "a"), _one(b, d, "b")]))

    def interpolate(self, a: Array, b: Array, t: float) -> Array:
        """Every disk a fraction ``t`` in [0, 1] along its straight move from ``a`` to ``b``, as OMPL interpolates.

        Raises
        ------
        InputError
            If ``a`` or ``b`` is not one configuration (2N,), or ``t`` is not a number in [0, 1].
        """
        d = self.fleet.dimension
        start, end = _one(a, d, "a")[0], _one(b, d, "b")[0]
        return start + unit_fraction(t, "t") * (end - start)

    def path_length(self, path: Array) -> float:
        """Sum over disks of the distance each travels (OMPL's compound path length, workspace units).

        Raises
        ------
        InputError
            If ``path`` is not configurations (k, 2N).
        """
        return fleet_path_length(_rows(path, self.fleet.dimension, "path"))

    def path_turning(self, path: Array) -> float:
        """Sum over disks of the absolute turning angles along the path (rad).

        Raises
        ------
        InputError
            If ``path`` is not configurations (k, 2N).
        """
        return fleet_turning_angle(_rows(path, self.fleet.dimension, "path"))

    def goal_configurations(self, goal: Array) -> Array:
        """The goal itself, as one row (1, 2N): a disk fleet's goal fixes every coordinate.

        Raises
        ------
        InputError
            If ``goal`` is not one configuration (2N,).
        """
        return _one(goal, self.fleet.dimension, "goal")
