"""The gripper's C-space (the 3-torus) sampled on a regular grid, with collision labels.

Grid point ``(i, j, k)`` is the configuration ``2 pi (i / n1, j / n2, k / n3)``.
Instead of testing every robot box at every grid point, the chain structure
is exploited (the idea of Lozano-Perez 1987, "A simple motion-planning
algorithm for general robot manipulators", IEEE J. Robotics and Automation,
which builds C-space obstacles joint by joint):

- link 1 depends on angle 1 only: it is tested on the ``n1`` grid;
- link 2 depends on angles 1 and 2: tested on the ``n1 x n2`` grid;
- the palm and fingers lie within ``gripper_radius`` of joint 3, which depends
  on angles 1 and 2 only. Only the (angle 1, angle 2, obstacle) triples whose
  joint 3 lies that close to the obstacle (and where link 1 or 2 does not
  already hit a lower-numbered obstacle) are swept over angle 3;
- link 1 against the gripper (the self-collision check) depends on angles 2
  and 3 only, in link 1's frame: tested on the ``n2 x n3`` grid.

The parts are then broadcast to the full grid. Every box test is the exact
separating-axis test of ``motionlab.geometry.obb``, so the result is exact at the grid points.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.budget import Cost, cells_text, require_grid_fits, require_memory
from motionlab.geometry.obb import as_boxes, overlap_unchecked, place_boxes, point_box_distance
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array, ProgressCallback
from motionlab.geometry.validation import progress_callback, require_type
from motionlab.robots.gripper import GRIPPER_LOCAL, Gripper

logger = logging.getLogger(__name__)

FREE = -1
"""Label of a collision-free configuration."""

SELF = -2
"""Label of a configuration whose only collision is link 1 against the gripper."""

BYTES_PER_CELL = 128
"""Peak memory per grid cell of the whole C-space pipeline, in bytes: the default of
``check_resolution``. Measured at 128^3: the grid itself ~12, torus components ~32,
marching cubes ~18, the breadth-first path graph ~110 (the peak)."""

GRID_BYTES_PER_CELL = 16
"""Peak memory per grid cell of ``cspace_grid`` alone, in bytes (measured ~12)."""

CELL_S = 2e-6
"""Time per grid cell of the whole pipeline, seconds: the grid (measured ~0.4 us with 10 obstacles),
components, surface and files (~1.5 us), rounded up."""


BYTES_PER_LINK2_TEST = 64
"""Peak memory per (angle 1, angle 2, obstacle) triple of ``cspace_grid``, bytes: the link-2 tests
and the near-joint-3 mask hold one entry per triple (measured 57 with 200-2,000 obstacles)."""

CELL_OBSTACLE_S = 3e-8
"""Time per (grid cell, obstacle) pair at worst, seconds: every obstacle within reach of the gripper
at every (angle 1, angle 2), so swept over angle 3 (measured 1.2-1.9e-8 with 50-1,000 such obstacles)."""


def cspace_cost(resolution: tuple[int, int, int], field: str = "resolution") -> Cost:
    """Estimated cost of the whole C-space pipeline (grid, components, surface, path) at ``resolution``, without obstacles."""
    cells = float(math.prod(resolution))
    return Cost(field, cells_text(resolution), cells * BYTES_PER_CELL, cells * CELL_S)


def obstacle_cost(resolution: tuple[int, int, int], obstacles: int, field: str = "obstacles") -> Cost:
    """What ``obstacles`` boxes add to the C-space grid at ``resolution``: memory per link-2 test, sweeps at worst."""
    n1, n2, n3 = resolution
    what = f"{obstacles:,} obstacles on {cells_text(resolution)}"
    return Cost(field, what, float(n1 * n2 * obstacles) * BYTES_PER_LINK2_TEST, float(n1 * n2 * n3 * obstacles) * CELL_OBSTACLE_S)

_CHUNK = 1 << 18
"""Box pairs per vectorized batch in the angle-3 sweep (bounds temporary memory)."""


@dataclass(frozen=True, eq=False)
class GripperEnv:
    """A gripper and its obstacle boxes ``obstacles`` (K, 5) as ``motionlab.geometry.obb`` rows."""

    robot: Gripper
    obstacles: Array
    obstacle_names: tuple[str, ...] = ()
    name: str = "gripper"

    def __post_init__(self) -> None:
        if not isinstance(self.robot, Gripper):
            raise InputError(f"{self.name}: robot: expected a Gripper, got {type(self.robot).__name__}")
        field = f"{self.name}: obstacles"
        given = self.obstacles
        boxes = np.empty((0, 5)) if isinstance(given, (list, tuple)) and not given else as_boxes(given, field).copy()
        if boxes.ndim != 2:
            raise InputError(f"{field}: expected an array of shape (K, 5), one row (cx, cy, half_x, half_y, angle) per box, got shape {boxes.shape}")
        boxes.setflags(write=False)
        object.__setattr__(self, "obstacles", boxes)
        names = tuple(self.obstacle_names) or tuple(f"obstacle {k}" for k in range(len(boxes)))
        if len(names) != len(boxes):
            raise InputError(
                f"{self.name}: expected {len(boxes)} obstacle names, got {len(names)}"
            )
        object.__setattr__(self, "obstacle_names", names)

    def without_obstacles(self) -> GripperEnv:
        """The same robot with no obstacles (for the self-collision-only map)."""
        return GripperEnv(self.robot, np.empty((0, 5)), (), f"{self.name} (self only)")


@dataclass(frozen=True, eq=False)
class CSpaceGrid:
    """A sampled C-space.

    Attributes
    ----------
    free : ndarray of bool (n1, n2, n3)
        True where the configuration is collision-free.
    labels : ndarray of int32 (n1, n2, n3)
        ``FREE``, ``SELF``, or the index of the lowest-numbered obstacle the
        configuration hits (an obstacle hit takes precedence over self-collision).
    resolution : tuple of int
        ``(n1, n2, n3)``.
    self_collision : bool
        Whether link 1 against the gripper was checked.
    seconds : float
        Wall-clock time of the computation.
    """

    free: NDArray[np.bool_]
    labels: NDArray[np.int32]
    resolution: tuple[int, int, int]
    self_collision: bool
    seconds: float

    @property
    def free_fraction(self) -> float:
        """Fraction of grid configurations that are free."""
        return float(np.count_nonzero(self.free)) / self.free.size

    @property
    def configs_per_s(self) -> float:
        """Grid configurations classified per second."""
        return self.free.size / max(self.seconds, 1e-12)

    def axes(self) -> tuple[Array, Array, Array]:
        """Grid angles of each axis, radians: ``2 pi k / n``."""
        return grid_axes(self.resolution)


def grid_axes(resolution: tuple[int, int, int]) -> tuple[Array, Array, Array]:
    """Angles ``2 pi k / n`` (radians) of each grid axis."""
    n1, n2, n3 = resolution
    return (2.0 * math.pi * np.arange(n1) / n1, 2.0 * math.pi * np.arange(n2) / n2, 2.0 * math.pi * np.arange(n3) / n3)


def check_resolution(resolution: int | Sequence[int], bytes_per_cell: int = BYTES_PER_CELL) -> tuple[int, int, int]:
    """Validate a grid resolution and its memory need before any work.

    Parameters
    ----------
    resolution : int or sequence of 3 ints
        Points per axis, each at least 2; one int means the same on every axis.
    bytes_per_cell : int
        Estimated peak memory per cell, bytes.

    Raises
    ------
    InputError
        If a value is not an integer >= 2, or the estimated memory
        ``n1 n2 n3 bytes_per_cell`` exceeds the machine's available RAM.
    """
    if isinstance(resolution, (int, np.integer)):
        values = [resolution] * 3
    elif isinstance(resolution, (list, tuple, np.ndarray)):
        values = list(resolution)
    else:
        raise InputError(f"resolution: expected an integer or 3 integers (n1, n2, n3), got {resolution!r}")
    if len(values) != 3:
        raise InputError(f"resolution: expected 3 values (n1, n2, n3), got {len(values)}")
    checked = []
    for axis, value in enumerate(values, start=1):
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
            raise InputError(f"resolution n{axis}: expected an integer >= 2, got {value!r}")
        if value < 2:
            raise InputError(f"resolution n{axis}: expected an integer >= 2, got {value}")
        checked.append(int(value))
    require_grid_fits(math.prod(checked), bytes_per_cell, f"resolution {checked[0]},{checked[1]},{checked[2]}")
    return checked[0], checked[1], checked[2]


def self_collision_map(robot: Gripper, resolution: tuple[int, int, int]) -> NDArray[np.bool_]:
    """Link 1 against palm and fingers on the (angle 2, angle 3) grid, (n2, n3) bool."""
    _, a2, a3 = grid_axes(resolution)
    gripper = robot.gripper_in_link1_frame(a2[:, None], a3[None, :])  # (n2, n3, 3, 5)
    return np.any(overlap_unchecked(robot.link1_local[0], gripper), axis=-1)


def _first_hit(hits: NDArray[np.bool_], none: int) -> NDArray[np.int32]:
    """Index of the first True along the last axis, or ``none``."""
    if hits.shape[-1] == 0:
        return np.full(hits.shape[:-1], none, dtype=np.int32)
    first = np.argmax(hits, axis=-1).astype(np.int32)
    return np.where(np.any(hits, axis=-1), first, np.int32(none))


def _gripper_first_hit(
    env: GripperEnv, resolution: tuple[int, int, int], first12: NDArray[np.int32], progress: ProgressCallback | None
) -> NDArray[np.int32]:
    """Lowest obstacle index the gripper hits at each grid point (K where none), (n1, n2, n3).

    ``progress(done, total)`` is called after each batch of the angle-3 sweep.
    """
    robot, obstacles = env.robot, env.obstacles
    count = len(obstacles)
    a1, a2, a3 = grid_axes(resolution)
    joint3 = robot.joint3(a1[:, None], a2[None, :])  # (n1, n2, 2)
    heading2 = a1[:, None] + a2[None, :]
    near = point_box_distance(joint3[:, :, None, :], obstacles) <= robot.gripper_radius + 1e-9
    near &= np.arange(count) < first12[..., None]  # a lower obstacle already labels these cells
    first = np.full(resolution, count, dtype=np.int32)
    rows_per_chunk = max(1, _CHUNK // (len(a3) * len(GRIPPER_LOCAL)))
    total = int(sum(-(-np.count_nonzero(near[:, :, k]) // rows_per_chunk) for k in range(count)))
    done = 0
    for k in range(count - 1, -1, -1):  # descending: lower indices overwrite
        ci, cj = np.nonzero(near[:, :, k])
        for start in range(0, len(ci), rows_per_chunk):
            i, j = ci[start : start + rows_per_chunk], cj[start : start + rows_per_chunk]
            boxes = place_boxes(GRIPPER_LOCAL, joint3[i, j][:, None, :], heading2[i, j][:, None] + a3[None, :])
            hit = np.any(overlap_unchecked(boxes, obstacles[k]), axis=-1)  # (rows, n3)
            first[i, j] = np.where(hit, np.int32(k), first[i, j])
            done += 1
            if progress is not None:
                progress(done, total)
    return first


def cspace_grid(
    env: GripperEnv,
    resolution: int | Sequence[int] = (100, 100, 100),
    self_collision: bool = True,
    progress: ProgressCallback | None = None,
) -> CSpaceGrid:
    """Classify every grid configuration of the gripper as free or colliding.

    Parameters
    ----------
    env : GripperEnv
        Robot and obstacles.
    resolution : int or sequence of 3 ints
        Grid points per joint axis; grid point ``k`` of an axis with ``n``
        points is the angle ``2 pi k / n`` radians.
    self_collision : bool
        Whether to check link 1 against the palm and fingers (the only
        non-adjacent link pairs).
    progress : callable, optional
        Called as ``progress(done, total)`` after each batch of the gripper
        sweep, the part whose cost grows with ``n1 n2 n3``.

    Returns
    -------
    CSpaceGrid
        Free mask, collision labels and timing.

    Raises
    ------
    InputError
        For an ``env`` that is not a ``GripperEnv``, a bad resolution or ``self_collision``,
        a ``progress`` that is not callable, or a grid that does not fit in memory.
    """
    require_type(env, GripperEnv, "env", "a GripperEnv")
    if not isinstance(self_collision, (bool, np.bool_)):
        raise InputError(f"self_collision: expected True or False, got {self_collision!r}")
    progress_callback(progress)
    res = check_resolution(resolution, GRID_BYTES_PER_CELL)
    require_memory(obstacle_cost(res, len(env.obstacles), f"{env.name}: obstacles"))
    started = time.perf_counter()
    robot, obstacles = env.robot, env.obstacles
    count = len(obstacles)
    a1, a2, _ = grid_axes(res)
    link1 = overlap_unchecked(robot.link1_boxes(a1)[:, None, :], obstacles)  # (n1, K)
    link2 = overlap_unchecked(robot.link2_boxes(a1[:, None], a2[None, :])[:, :, None, :], obstacles)  # (n1, n2, K)
    first12 = _first_hit(link1[:, None, :] | link2, count)  # (n1, n2)
    first = np.minimum(first12[:, :, None], _gripper_first_hit(env, res, first12, progress))
    labels = np.where(first < count, first, np.int32(FREE)).astype(np.int32)
    if self_collision:
        labels[(first == count) & self_collision_map(robot, res)[None, :, :]] = SELF
    seconds = time.perf_counter() - started
    grid = CSpaceGrid(labels == FREE, labels, res, self_collision, seconds)
    logger.info(
        "cspace grid %s of %s: free fraction %.4f in %.3f s (%.3g configs/s)",
        res, env.name, grid.free_fraction, seconds, grid.configs_per_s,
    )
    return grid
