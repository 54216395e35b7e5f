"""Connected components of free grid cells on the 3-torus, and grid paths between configurations.

Two free cells are neighbours when they differ by one step along one axis,
with wrap-around: index ``n - 1`` neighbours index 0 (angle 2 pi is angle 0).
Components are found by ``scipy.ndimage.label`` on the grid and then merged
across the three seams; paths are breadth-first (fewest grid steps) on the
same neighbour graph. Both are statements about grid cells only;
``connect`` proves the motions between them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage, sparse
from scipy.sparse import csgraph

from motionlab.geometry.budget import cells_text, require_grid_fits
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_array, integer, is_sequence, short_repr


@dataclass(frozen=True, eq=False)
class TorusComponents:
    """Free-space components: ``labels`` (n1, n2, n3) int32, 0 on blocked cells, else 1..count."""

    labels: NDArray[np.int32]
    count: int

    def sizes(self) -> NDArray[np.int64]:
        """Cells per component, (count,), component 1 first."""
        return np.bincount(self.labels.ravel(), minlength=self.count + 1)[1:]


@dataclass(frozen=True, eq=False)
class GridPath:
    """The answer to "are two configurations connected at this resolution?".

    Attributes
    ----------
    start_cell, goal_cell : tuple of int
        Grid cells nearest to the two configurations.
    connected : bool
        Whether a path of free cells joins them (``grid_path``), and with
        ``connect.connect_configurations`` also every motion along it is proven free.
    cells : ndarray of int (k, 3)
        Grid cells from start to goal, one axis step apart (empty when not connected).
    reason : str
        Why they are not connected ("" when they are).
    blocked_steps : int
        Grid steps between two free cells found to collide (``connect_configurations`` only).
    """

    start_cell: tuple[int, int, int]
    goal_cell: tuple[int, int, int]
    connected: bool
    cells: NDArray[np.int64]
    reason: str = ""
    blocked_steps: int = 0

    def configurations(self, resolution: Sequence[int]) -> Array:
        """The path cells as joint angles (k, 3), radians in [0, 2 pi)."""
        return 2.0 * math.pi * self.cells / np.asarray(resolution, dtype=float)


NO_CELLS = np.empty((0, 3), dtype=np.int64)
NO_CELLS.setflags(write=False)


COMPONENTS_BYTES_PER_CELL = 40
"""Peak memory per grid cell of ``torus_components``, bytes (tracemalloc: 31 on an all-free grid)."""

GRAPH_BYTES_PER_CELL = 128
"""Peak memory per grid cell of a ``TorusGraph`` and one search on it, bytes (tracemalloc: 115 on an all-free grid)."""


def _check_free(free: NDArray[np.bool_], bytes_per_cell: int, use: str) -> NDArray[np.bool_]:
    """``free`` as a 3-D bool array of at least one cell per axis, once ``use`` of it (``bytes_per_cell`` per cell) is known to fit in memory."""
    array = np.asarray(free)
    if array.ndim != 3 or array.dtype != np.bool_:
        raise InputError(f"free: expected a 3-D bool grid, got {array.dtype} of shape {array.shape}")
    if min(array.shape) == 0:
        raise InputError(f"free: expected a grid of at least one cell along every axis, got shape {array.shape}")
    require_grid_fits(array.size, bytes_per_cell, "free", f"{use} of {cells_text(array.shape)}")
    return array


def torus_components(free: NDArray[np.bool_]) -> TorusComponents:
    """Label the connected components of the free cells with wrap-around on every axis.

    Parameters
    ----------
    free : ndarray of bool (n1, n2, n3)
        True on free cells.

    Returns
    -------
    TorusComponents
        Labels numbered 1..count in order of first appearance (C order).

    Raises
    ------
    InputError
        Naming ``free`` if it is not a 3-D bool grid of at least one cell per axis, or its components would need more memory
        (``COMPONENTS_BYTES_PER_CELL`` per cell) than is available.
    """
    free = _check_free(free, COMPONENTS_BYTES_PER_CELL, "the components")
    labels, count = ndimage.label(free)  # face neighbours, no wrap
    seam_a, seam_b = [], []
    for axis in range(3):
        first = np.take(labels, 0, axis=axis)
        last = np.take(labels, -1, axis=axis)
        joined = (first > 0) & (last > 0)
        seam_a.append(first[joined])
        seam_b.append(last[joined])
    a, b = np.concatenate(seam_a), np.concatenate(seam_b)
    graph = sparse.coo_matrix((np.ones(len(a)), (a, b)), shape=(count + 1, count + 1))
    merged_count, merged = csgraph.connected_components(graph, directed=False)
    component = merged[labels]
    uniques, first_index = np.unique(component[free], return_index=True)
    order = uniques[np.argsort(first_index)]
    renumber = np.zeros(merged_count, dtype=np.int32)
    renumber[order] = np.arange(1, len(order) + 1, dtype=np.int32)
    out = np.where(free, renumber[component], 0).astype(np.int32)
    return TorusComponents(out, len(order))


def nearest_cell(
    q: Array | Sequence[float], resolution: Sequence[int], field: str = "configuration"
) -> tuple[int, int, int]:
    """The grid cell nearest to configuration ``q`` (3,) in radians, on the torus of ``resolution`` (n1, n2, n3) cells.

    ``InputError`` naming ``field`` for a ``q`` that is not three finite numbers, or naming ``resolution``
    for anything but three positive integers.
    """
    angles = finite_array(q, field, (3,))
    if not is_sequence(resolution) or len(resolution) != 3:
        raise InputError(f"resolution: expected 3 cell counts (n1, n2, n3), got {short_repr(resolution)}")
    n = np.array([integer(count, f"resolution[{i}]") for i, count in enumerate(resolution)])
    cell = np.rint(np.mod(angles, 2.0 * math.pi) * n / (2.0 * math.pi)).astype(int) % n
    return int(cell[0]), int(cell[1]), int(cell[2])


class TorusGraph:
    """The free cells of a grid as a graph: one edge per pair of free wrap-around neighbours.

    Steps can be removed (``remove_steps``), for grid steps whose motion turns
    out to collide between two free cells (``motionlab.planning.gripper.connect``).
    A grid whose graph would need more memory (``GRAPH_BYTES_PER_CELL`` per cell)
    than is available is refused with an ``InputError`` naming ``free``.
    """

    def __init__(self, free: NDArray[np.bool_]) -> None:
        free = _check_free(free, GRAPH_BYTES_PER_CELL, "the path graph")
        self.shape: tuple[int, int, int] = (free.shape[0], free.shape[1], free.shape[2])
        self.flat_free = np.flatnonzero(free)
        node_grid = np.full(free.shape, -1, dtype=np.int32)
        node_grid.ravel()[self.flat_free] = np.arange(len(self.flat_free), dtype=np.int32)
        rows, cols = [], []
        for axis in range(3):
            shifted = np.roll(node_grid, -1, axis=axis)
            both = (node_grid >= 0) & (shifted >= 0)
            rows.append(node_grid[both])
            cols.append(shifted[both])
        r, c = np.concatenate(rows), np.concatenate(cols)
        self._graph = sparse.csr_matrix((np.ones(len(r), dtype=np.int8), (r, c)), shape=(len(self.flat_free),) * 2)
        # One entry per pair, searched as undirected; a grid of two cells along an axis stores the pair twice.

    def _node(self, cell: NDArray[np.int64]) -> NDArray[np.int64]:
        return np.searchsorted(self.flat_free, np.ravel_multi_index(tuple(np.asarray(cell).T), self.shape))

    def remove_steps(self, a: NDArray[np.int64], b: NDArray[np.int64]) -> None:
        """Remove the steps between free cells ``a[i]`` and ``b[i]`` (each (m, 3)), both ways."""
        graph = self._graph
        for node_a, node_b in zip(self._node(a), self._node(b)):
            for row, col in ((node_a, node_b), (node_b, node_a)):
                entries = slice(graph.indptr[row], graph.indptr[row + 1])
                graph.data[entries][graph.indices[entries] == col] = 0
        graph.eliminate_zeros()

    def path(self, start: tuple[int, int, int], goal: tuple[int, int, int]) -> NDArray[np.int64] | None:
        """Fewest-steps cells (k, 3) from free cell ``start`` to free cell ``goal``, or None when none is left."""
        start_node, goal_node = (int(n) for n in self._node(np.array([start, goal])))
        _, predecessors = csgraph.breadth_first_order(self._graph, start_node, directed=False, return_predecessors=True)
        if start_node != goal_node and predecessors[goal_node] < 0:
            return None
        chain = [goal_node]
        while chain[-1] != start_node:
            chain.append(int(predecessors[chain[-1]]))
        return np.column_stack(np.unravel_index(self.flat_free[chain[::-1]], self.shape)).astype(np.int64)


def grid_path(
    free: NDArray[np.bool_], q_start: Array | Sequence[float], q_goal: Array | Sequence[float]
) -> GridPath:
    """A fewest-steps path of free grid cells between two configurations, if one exists on the grid.

    Only the grid cells are checked, not the motions between them: on a
    coarse grid a step can cross a thin obstacle. ``connect.connect_configurations``
    certifies every step and gives the answer for the continuous C-space.

    Parameters
    ----------
    free : ndarray of bool (n1, n2, n3)
        The free grid.
    q_start, q_goal : array_like (3,)
        Configurations in radians; each snaps to its nearest grid cell.

    Returns
    -------
    GridPath
        ``connected`` is False (with a ``reason``) when a cell is blocked or the
        two cells lie in different components.
    """
    free = _check_free(free, GRAPH_BYTES_PER_CELL, "the path graph")
    start = nearest_cell(q_start, free.shape, "start configuration")
    goal = nearest_cell(q_goal, free.shape, "goal configuration")
    for name, cell in (("start", start), ("goal", goal)):
        if not free[cell]:
            return GridPath(start, goal, False, NO_CELLS, f"the {name} cell {cell} is in collision")
    cells = TorusGraph(free).path(start, goal)
    if cells is None:
        return GridPath(start, goal, False, NO_CELLS, "start and goal are in different free components")
    return GridPath(start, goal, True, cells)
