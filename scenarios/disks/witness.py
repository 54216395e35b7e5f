"""A feasibility witness for disks in the unit square: they move one at a time, each along a route of grid cells.

A sequential plan is a path of the whole fleet: while one disk moves, every other one waits, the disks that
moved before it at their goals and the others at their starts. ``sequential_witness`` looks for one with a
given order of the disks. The route of each disk is found on a grid of square cells of side ``cell``:

- A cell is free for a disk of radius r when the gap from its centre to the walls, to every obstacle and
  to every waiting disk is at least ``cell`` (the gap of a centre p to a disk of radius s at c is
  |p - c| - r - s; to a wall it is the distance to it minus r).
- Two free cells that share a side or a corner are joined by a segment of length at most sqrt(2) ``cell``.
  The gap is 1-Lipschitz in p and every point of that segment lies within ``cell`` / sqrt(2) of one of its
  ends, so the gap stays above (1 - 1/sqrt(2)) ``cell`` > 0 all along: the segment collides with nothing.
- A start or goal is joined to the centre of the cell holding it, within ``cell`` / sqrt(2) of it, when
  that cell is free: the gap along the join stays above (1 - 1/sqrt(2)) ``cell`` for the same reason.

So every witness returned collides with nothing, exactly, whatever the grid misses: the grid can only fail
to find a route, never find a wrong one. Obstacles here are round (trees), given as (x, y, radius) rows.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import breadth_first_order

from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array, IntArray
from motionlab.geometry.validation import finite_array, finite_float

MIN_CELL = 1e-3
"""Smallest cell side accepted (workspace units): a grid of a million cells over the unit square."""

_NEIGHBOURS = ((0, 1), (1, 0), (1, 1), (1, -1))
"""Grid steps (row, column) that, with their opposites, join a cell to the 8 around it."""


class _Grid:
    """The cells of side ``cell`` over the unit square, and each centre's distance to the walls and the trees."""

    def __init__(self, trees: Array, cell: float) -> None:
        self.cell = cell
        self.centres = (np.arange(int(round(1.0 / cell))) + 0.5) * cell
        self.points = np.stack(np.meshgrid(self.centres, self.centres, indexing="ij"), axis=-1).reshape(-1, 2)
        field = np.minimum(self.points.min(axis=1), (1.0 - self.points).min(axis=1))
        for x, y, r in trees:
            np.minimum(field, np.hypot(self.points[:, 0] - x, self.points[:, 1] - y) - r, out=field)
        self.field = field
        self.trees = trees

    def cell_of(self, point: Array) -> tuple[int, int]:
        """(row, column) of the cell holding ``point``."""
        row, column = np.minimum((np.asarray(point) / self.cell).astype(np.int64), len(self.centres) - 1)
        return int(row), int(column)

    def gap(self, point: Array, radius: float, discs: Array) -> float:
        """The gap of a disk of ``radius`` at ``point`` to the walls, the trees and ``discs`` (x, y, r rows)."""
        everything = np.vstack([self.trees, discs])
        apart = np.hypot(everything[:, 0] - point[0], everything[:, 1] - point[1]) - everything[:, 2]
        return float(min(np.min(point), np.min(1.0 - point), *apart) - radius)

    def free(self, radius: float, discs: Array) -> np.ndarray:
        """(M, M) whether each cell is free for a disk of ``radius`` among the trees and ``discs`` (module notes)."""
        field = self.field.copy()
        for x, y, r in discs:
            np.minimum(field, np.hypot(self.points[:, 0] - x, self.points[:, 1] - y) - r, out=field)
        return (field - radius >= self.cell).reshape(len(self.centres), len(self.centres))


def _route(free: np.ndarray, start_cell: tuple[int, int], goal_cell: tuple[int, int]) -> IntArray:
    """(K, 2) cells (row, column) of a shortest 8-connected route through ``free`` (a square grid), ends included.

    The two cells must be free and connected (``_disk_route`` checks that first).
    """
    index = np.full(free.shape, -1, dtype=np.int64)
    index[free] = np.arange(int(free.sum()))
    size = free.shape[0]
    rows, columns = [], []
    for step_r, step_c in _NEIGHBOURS:  # step_r is 0 or 1
        left, right = max(0, -step_c), max(0, step_c)
        here = index[: size - step_r, left : size - right]
        there = index[step_r:, right : size - left]
        both = (here >= 0) & (there >= 0)
        rows.append(here[both])
        columns.append(there[both])
    count = int(free.sum())
    joined = np.concatenate(rows), np.concatenate(columns)
    graph = coo_matrix((np.ones(len(joined[0])), joined), shape=(count, count)).tocsr()
    source, target = int(index[start_cell]), int(index[goal_cell])
    _, predecessors = breadth_first_order(graph, source, directed=False, return_predecessors=True)
    chain = [target]
    while chain[-1] != source:
        chain.append(int(predecessors[chain[-1]]))
    cells = np.argwhere(free)
    return cells[np.array(chain[::-1])]


def _corners(points: Array) -> Array:
    """``points`` (K, 2) without the ones in the middle of a straight run (the path through them is the same)."""
    if len(points) < 3:
        return points
    steps = np.diff(points, axis=0)
    turning = np.abs(steps[1:, 0] * steps[:-1, 1] - steps[1:, 1] * steps[:-1, 0]) > 1e-12
    return np.concatenate([points[:1], points[1:-1][turning], points[-1:]])


def _disk_route(grid: _Grid, radius: float, start: Array, goal: Array, discs: Array) -> Array | None:
    """(K, 2) waypoints from ``start`` to ``goal`` (ends included) of a disk of ``radius`` among the grid's trees and
    ``discs`` (x, y, r rows), every segment collision-free (module notes); None if the grid holds no route."""
    ends = grid.cell_of(start), grid.cell_of(goal)
    if any(grid.gap(grid.centres[list(end)], radius, discs) < grid.cell for end in ends):
        return None  # an end cell is taken: the grid is not needed to say so
    free = grid.free(radius, discs)
    labels, _ = ndimage.label(free, structure=np.ones((3, 3), dtype=bool))
    if labels[ends[0]] != labels[ends[1]]:
        return None
    cells = _route(free, ends[0], ends[1])
    return np.vstack([start, _corners(grid.centres[cells]), goal])


def _in_square(centres: Array, field: str, disks: int) -> Array:
    """``centres`` as (``disks``, 2) floats inside the unit square, or ``InputError`` naming ``field``."""
    array = finite_array(centres, field, (disks, 2))
    outside = np.flatnonzero(np.any((array < 0.0) | (array > 1.0), axis=1))
    if len(outside):
        raise InputError(f"{field}: expected centres inside the unit square, got {array[outside[0]].tolist()} at row {int(outside[0])}")
    return array


def sequential_witness(
    radii: Array, starts: Array, goals: Array, trees: Array, orders: Iterable[IntArray], cell: float
) -> Array | None:
    """(K, 2N) configurations of a collision-free path from ``starts`` to ``goals`` (N, 2) of disks of ``radii`` (N,)
    among ``trees`` (x, y, r rows), moving one disk at a time in the first of ``orders`` that works; None if none does.

    Consecutive rows differ in one disk's centre only, so the path can be checked one moving disk at a time.
    ``cell`` is the route grid's cell side (workspace units, module notes).

    Raises
    ------
    InputError
        Naming the argument: radii, centres or trees of the wrong shape or not finite, centres outside the unit
        square, a cell side outside [``MIN_CELL``, 0.5], or an order that is not a permutation of the disks.
    """
    radii = finite_array(radii, "radii", (None,))
    disks = len(radii)
    starts, goals = (_in_square(p, name, disks) for p, name in ((starts, "starts"), (goals, "goals")))
    cell = finite_float(cell, "cell")
    if not MIN_CELL <= cell <= 0.5:
        raise InputError(f"cell: expected a cell side in [{MIN_CELL:g}, 0.5] (workspace units), got {cell!r}")
    grid = _Grid(finite_array(trees, "trees", (None, 3)), cell)
    for order in orders:
        if sorted(np.asarray(order).tolist()) != list(range(disks)):
            raise InputError(f"orders: expected orders of the disks 0..{disks - 1}, each once, got {np.asarray(order).tolist()}")
        config = np.array(starts, dtype=float)
        rows = [config.reshape(-1).copy()]
        for k in order:
            others = np.delete(np.column_stack([config, radii]), k, axis=0)
            route = _disk_route(grid, float(radii[k]), config[k], goals[k], others)
            if route is None:
                break
            for point in route[1:]:
                config[k] = point
                rows.append(config.reshape(-1).copy())
        else:
            return np.array(rows)
    return None
