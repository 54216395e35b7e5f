"""Are two gripper configurations connected? A grid path whose every motion is proven collision-free.

The grid says which cells are free, not whether the robot can move between
neighbouring cells: on a coarse grid one step can sweep a link through a
thin obstacle, and the grid's components then join what the C-space keeps
apart. ``connect_configurations`` therefore:

1. checks both configurations exactly and moves each to its nearest grid
   cell one joint at a time (at most three single-joint moves);
2. searches the grid for a fewest-steps path (``components.TorusGraph``);
3. checks every step of it in continuous space (``joint_steps``). When a
   step collides, or cannot be proven free, every step between the same two
   grid layers is checked too (a thin obstacle that one step crosses is
   usually crossed by its neighbours as well), the failed ones are removed
   from the graph, and the search repeats, up to ``max_rounds`` times.

``connected`` is True only for a path whose every motion passed that check.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_array, integer
from motionlab.planning.gripper.components import NO_CELLS, GridPath, TorusGraph, nearest_cell
from motionlab.planning.gripper.grid import CSpaceGrid, GripperEnv
from motionlab.planning.gripper.joint_steps import StepVerdict, check_joint_steps

MAX_ROUNDS = 100
"""Default bound on search-and-check rounds: each removes every step of the current path that failed."""


def _wrapped_difference(target: Array, source: Array) -> Array:
    """``target - source`` wrapped into [-pi, pi), radians."""
    return np.mod(target - source + math.pi, 2.0 * math.pi) - math.pi


def _snap_moves(q: Array, cell_angles: Array) -> tuple[Array, NDArray[np.int64], Array]:
    """Single-joint moves (starts, joints, deltas) taking ``q`` to ``cell_angles``, joint 1 first; a zero move checks ``q`` alone."""
    delta = _wrapped_difference(cell_angles, q)
    starts, joints, deltas = [q.copy()], [0], [0.0]
    current = q.copy()
    for joint in np.flatnonzero(delta):
        starts.append(current.copy())
        joints.append(int(joint))
        deltas.append(float(delta[joint]))
        current[joint] += delta[joint]
    return np.array(starts), np.array(joints, dtype=np.int64), np.array(deltas)


def _grid_moves(cells: NDArray[np.int64], resolution: tuple[int, int, int]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Per step of a grid path: the axis it moves along and its signed step (-1 or +1), wrap-around included."""
    moves = np.mod(cells[1:] - cells[:-1] + 1, np.asarray(resolution)) - 1  # -1, 0 or +1 per axis
    axes = np.argmax(moves != 0, axis=1).astype(np.int64)
    return axes, moves[np.arange(len(axes)), axes]


def _path_steps(cells: NDArray[np.int64], resolution: tuple[int, int, int]) -> tuple[Array, NDArray[np.int64], Array]:
    """The single-joint moves (starts, joints, deltas) between consecutive cells of a grid path."""
    n = np.asarray(resolution)
    joints, steps = _grid_moves(cells, resolution)
    return 2.0 * math.pi * cells[:-1] / n, joints, 2.0 * math.pi * steps / n[joints]


def _layer_steps(free: NDArray[np.bool_], axis: int, layer: int) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Cells (m, 3) ``a`` and ``b = a + e_axis`` (wrapped) of every step between free cells from ``layer`` to the next."""
    n = free.shape[axis]
    both = np.take(free, layer, axis=axis) & np.take(free, (layer + 1) % n, axis=axis)
    rest = np.argwhere(both)
    a = np.insert(rest, axis, layer, axis=1).astype(np.int64)
    b = a.copy()
    b[:, axis] = (layer + 1) % n
    return a, b


def _failed_layers(cells: NDArray[np.int64], failed: NDArray[np.bool_], resolution: tuple[int, int, int]) -> set[tuple[int, int]]:
    """(axis, lower layer) of each failed path step: the step goes from that layer to the next along that axis."""
    axes, steps = _grid_moves(cells, resolution)
    layers = set()
    for index in np.flatnonzero(failed):
        axis = int(axes[index])
        lower = cells[index, axis] if steps[index] > 0 else cells[index + 1, axis]
        layers.add((axis, int(lower)))
    return layers


def connect_configurations(
    env: GripperEnv,
    grid: CSpaceGrid,
    q_start: Array | Sequence[float],
    q_goal: Array | Sequence[float],
    max_rounds: int = MAX_ROUNDS,
) -> GridPath:
    """A grid path between two configurations whose every motion is proven collision-free, if the grid holds one.

    Parameters
    ----------
    env
        The robot and obstacles ``grid`` was computed for.
    grid
        The C-space grid (its ``self_collision`` setting applies to the motions too).
    q_start, q_goal : array_like (3,)
        Configurations in radians; each moves to its nearest grid cell.
    max_rounds
        Most searches; each removes the steps of its path that failed.

    Returns
    -------
    GridPath
        ``connected`` True with the cells from the start cell to the goal cell;
        otherwise a ``reason``. ``blocked_steps`` counts the grid steps between
        free cells that were found to collide (or not proven free).
    """
    if not isinstance(env, GripperEnv):
        raise InputError(f"env: expected a GripperEnv, got {type(env).__name__}")
    if not isinstance(grid, CSpaceGrid):
        raise InputError(f"grid: expected a CSpaceGrid, got {type(grid).__name__}")
    max_rounds = integer(max_rounds, "max_rounds")
    resolution = grid.resolution
    start = nearest_cell(q_start, resolution, "start configuration")
    goal = nearest_cell(q_goal, resolution, "goal configuration")
    n = np.asarray(resolution, dtype=float)
    for name, q, cell in (("start", q_start, start), ("goal", q_goal, goal)):
        angles = np.mod(finite_array(q, f"{name} configuration", (3,)), 2.0 * math.pi)
        if not grid.free[cell]:
            return GridPath(start, goal, False, NO_CELLS, f"the {name} cell {cell} is in collision")
        verdicts = check_joint_steps(env, *_snap_moves(angles, 2.0 * math.pi * np.array(cell) / n), self_collision=grid.self_collision)
        if verdicts[0] != StepVerdict.FREE:
            return GridPath(start, goal, False, NO_CELLS, f"the {name} configuration is in collision")
        if np.any(verdicts != StepVerdict.FREE):
            return GridPath(start, goal, False, NO_CELLS, f"the {name} configuration cannot move to its grid cell {cell} without collision; try a finer grid")
    graph = TorusGraph(grid.free)
    blocked = 0
    for _ in range(max_rounds):
        cells = graph.path(start, goal)
        if cells is None:
            reason = "start and goal are in different free components"
            if blocked:
                reason += f" once the {blocked} grid steps that collide between free cells are removed"
            return GridPath(start, goal, False, NO_CELLS, reason, blocked)
        failed = check_joint_steps(env, *_path_steps(cells, resolution), self_collision=grid.self_collision) != StepVerdict.FREE
        if not np.any(failed):
            return GridPath(start, goal, True, cells, "", blocked)
        for axis, layer in sorted(_failed_layers(cells, failed, resolution)):
            a, b = _layer_steps(grid.free, axis, layer)
            moves = check_joint_steps(env, 2.0 * math.pi * a / n, np.full(len(a), axis, dtype=np.int64), np.full(len(a), 2.0 * math.pi / n[axis]), grid.self_collision)
            layer_failed = moves != StepVerdict.FREE
            graph.remove_steps(a[layer_failed], b[layer_failed])
            blocked += int(np.count_nonzero(layer_failed))
    return GridPath(
        start, goal, False, NO_CELLS,
        f"no grid path proven collision-free within {max_rounds} searches ({blocked} grid steps collide between free cells); try a finer grid",
        blocked,
    )
