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
  that cell is free: the gap along the join stays above (1 - 1/sqrt(2)) ``cell`` for the same reason. The
  cells cover the whole square (the last row and column reach past it when ``cell`` does not divide 1), so
  every point of the square has such a cell.

So every witness returned collides with nothing, exactly, whatever the grid misses: the grid can only fail
to find a route, never find a wrong one. Obstacles here are round (trees), given as (x, y, radius) rows, and
every radius is positive.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import breadth_first_order

from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array, IntArray
from motionlab.geometry.validation import finite_array, finite_float, short_repr

MIN_CELL = 1e-3
"""Smallest cell side accepted (workspace units): a grid of a million cells over the unit square."""
MAX_DISCS = 256
"""Most trees and disks together: each route costs a pass over every cell for each of them."""
MAX_ORDERS = 1000
"""Most orders tried: each costs up to one route per disk."""

_NEIGHBOURS = ((0, 1), (1, 0), (1, 1), (1, -1))
"""Grid steps (row, column) that, with their opposites, join a cell to the 8 around it."""


def _edge_distance(points: Array, discs: Array, walls: bool) -> Array:
    """(M,) distance (workspace units) from each of ``points`` (M, 2) to the nearest edge of ``discs`` (x, y, r
    rows; negative inside one) and, if ``walls``, of the unit square."""
    nearest = np.minimum(points.min(axis=1), (1.0 - points).min(axis=1)) if walls else np.full(len(points), np.inf)
    for x, y, r in discs:
        np.minimum(nearest, np.hypot(points[:, 0] - x, points[:, 1] - y) - r, out=nearest)
    return nearest


class _Grid:
    """The cells of side ``cell`` covering the unit square, and each centre's distance (workspace units) to the walls
    and the trees' edges."""

    def __init__(self, trees: Array, cell: float) -> None:
        self.cell = cell
        self.size = math.ceil(1.0 / cell - 1e-9)  # cells per side; the last ones reach past 1 unless cell divides it
        self.centres = (np.arange(self.size) + 0.5) * cell
        self.points = np.stack(np.meshgrid(self.centres, self.centres, indexing="ij"), axis=-1).reshape(-1, 2)
        self.tree_distance = _edge_distance(self.points, trees, walls=True)

    def cell_of(self, point: Array) -> tuple[int, int]:
        """(row, column) of the cell holding ``point`` (a point of the unit square), whose centre is within cell / sqrt(2) of it."""
        row, column = np.minimum((np.asarray(point) / self.cell).astype(np.int64), self.size - 1)
        return int(row), int(column)

    def _free_at(self, flat: IntArray | slice, radius: float, discs: Array) -> np.ndarray:
        """Whether the cells at flat indices ``flat`` are free for a disk of ``radius`` among the trees and ``discs``
        (module notes)."""
        distance = np.minimum(self.tree_distance[flat], _edge_distance(self.points[flat], discs, walls=False))
        return distance - radius >= self.cell

    def free(self, radius: float, discs: Array) -> np.ndarray:
        """(size, size) whether each cell is free for a disk of ``radius`` among the trees and ``discs``."""
        return self._free_at(slice(None), radius, discs).reshape(self.size, self.size)

    def all_free(self, cells: Iterable[tuple[int, int]], radius: float, discs: Array) -> bool:
        """Whether every one of ``cells`` (row, column) is free, without testing the whole grid."""
        flat = np.array([row * self.size + column for row, column in cells], dtype=np.int64)
        return bool(self._free_at(flat, radius, discs).all())


def _route(free: np.ndarray, start_cell: tuple[int, int], goal_cell: tuple[int, int]) -> IntArray | None:
    """(K, 2) cells (row, column) of a shortest 8-connected route through ``free`` (a square grid) between two free
    cells, ends included; None if they are not connected."""
    index = np.full(free.shape, -1, dtype=np.int64)
    count = int(free.sum())
    index[free] = np.arange(count)
    size = free.shape[0]
    rows, columns = [], []
    for step_r, step_c in _NEIGHBOURS:  # step_r is 0 or 1
        left, right = max(0, -step_c), max(0, step_c)
        here = index[: size - step_r, left : size - right]
        there = index[step_r:, right : size - left]
        both = (here >= 0) & (there >= 0)
        rows.append(here[both])
        columns.append(there[both])
    joined = np.concatenate(rows), np.concatenate(columns)
    graph = coo_matrix((np.ones(len(joined[0])), joined), shape=(count, count)).tocsr()
    source, target = int(index[start_cell]), int(index[goal_cell])
    _, predecessors = breadth_first_order(graph, source, directed=False, return_predecessors=True)
    if target != source and predecessors[target] < 0:
        return None
    chain = [target]
    while chain[-1] != source:
        chain.append(int(predecessors[chain[-1]]))
    return np.argwhere(free)[np.array(chain[::-1])]


def _corners(points: Array) -> Array:
    """``points`` (K, 2) without repeats and without the ones in the middle of a straight run (the path is the same)."""
    points = points[np.concatenate([[True], np.any(np.diff(points, axis=0) != 0.0, axis=1)])]
    if len(points) < 3:
        return points
    steps = np.diff(points, axis=0)
    turning = np.abs(steps[1:, 0] * steps[:-1, 1] - steps[1:, 1] * steps[:-1, 0]) > 0.0
    return np.concatenate([points[:1], points[1:-1][turning], points[-1:]])


def _disk_route(grid: _Grid, radius: float, start: Array, goal: Array, discs: Array) -> Array | None:
    """(K, 2) waypoints from ``start`` to ``goal`` (ends included) of a disk of ``radius`` among the grid's trees and
    ``discs`` (x, y, r rows), every segment collision-free (module notes); None if the grid holds no route."""
    ends = grid.cell_of(start), grid.cell_of(goal)
    if not grid.all_free(ends, radius, discs):
        return None  # most orders that fail, fail here: a goal taken by a waiting disk
    cells = _route(grid.free(radius, discs), *ends)
    return None if cells is None else _corners(np.vstack([start, grid.centres[cells], goal]))


def _in_square(centres: Array, field: str, disks: int) -> Array:
    """``centres`` as (``disks``, 2) floats inside the unit square, or ``InputError`` naming ``field``."""
    array = finite_array(centres, field, (disks, 2))
    outside = np.flatnonzero(np.any((array < 0.0) | (array > 1.0), axis=1))
    if len(outside):
        raise InputError(f"{field}: expected centres inside the unit square, got {array[outside[0]].tolist()} at row {int(outside[0])}")
    return array


def _positive_radii(array: Array, field: str) -> Array:
    """``array`` itself, or ``InputError`` naming ``field`` and the first radius that is not positive."""
    bad = np.flatnonzero(array <= 0.0)
    if len(bad):
        raise InputError(f"{field}: expected positive radii, got {float(array[bad[0]])!r} at row {int(bad[0])}")
    return array


def _orders(orders: Iterable[IntArray], disks: int) -> list[IntArray]:
    """``orders`` as a list of permutations of the disks 0..``disks`` - 1, or ``InputError`` naming ``orders``."""
    if isinstance(orders, (str, bytes)) or not isinstance(orders, Iterable):
        raise InputError(f"orders: expected a list of orders, each a sequence of the disk indices, got {short_repr(orders)}")
    checked = []
    for order in orders:
        array = np.asarray(order)
        if array.ndim != 1 or array.dtype.kind not in "iu" or sorted(array.tolist()) != list(range(disks)):
            raise InputError(f"orders: expected each order to hold the disk indices 0..{disks - 1} once each, got {short_repr(order)}")
        checked.append(array)
        if len(checked) > MAX_ORDERS:
            raise InputError(f"orders: expected at most {MAX_ORDERS} orders")
    return checked


def sequential_witness(
    radii: Array, starts: Array, goals: Array, trees: Array, orders: Iterable[IntArray], cell: float
) -> Array | None:
    """(K, 2N) configurations of a collision-free path from ``starts`` to ``goals`` (N, 2) of disks of ``radii`` (N,)
    among ``trees`` (x, y, r rows), moving one disk at a time in the first of ``orders`` that works; None if none does.

    Consecutive rows differ in one disk's centre only, so the path can be checked one moving disk at a time.
    Every centre a disk passes on its way, apart from its start and goal, is a free cell's centre (module
    notes). ``cell`` is the route grid's cell side (workspace units).

    Raises
    ------
    InputError
        Naming the argument: radii, centres or trees of the wrong shape or not finite, a radius that is not
        positive, centres outside the unit square, more than ``MAX_DISCS`` trees and disks, a cell side outside
        [``MIN_CELL``, 0.5], or an order that is not a permutation of the disks (at most ``MAX_ORDERS``).
    """
    radii = _positive_radii(finite_array(radii, "radii", (None,)), "radii")
    disks = len(radii)
    if disks == 0:
        raise InputError("radii: expected at least one disk")
    starts, goals = (_in_square(p, name, disks) for p, name in ((starts, "starts"), (goals, "goals")))
    trees = finite_array(trees, "trees", (None, 3))
    _positive_radii(trees[:, 2], "trees")
    if len(trees) + disks > MAX_DISCS:
        raise InputError(f"trees: expected at most {MAX_DISCS} trees and disks together, got {len(trees)} and {disks}")
    cell = finite_float(cell, "cell")
    if not MIN_CELL <= cell <= 0.5:
        raise InputError(f"cell: expected a cell side in [{MIN_CELL:g}, 0.5] (workspace units), got {cell!r}")
    checked = _orders(orders, disks)
    grid = _Grid(trees, cell)
    for order in checked:
        config = starts.copy()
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
