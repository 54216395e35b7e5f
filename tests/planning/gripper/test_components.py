"""Torus components and grid paths against a plain breadth-first search with explicit wrap-around."""

from __future__ import annotations

import math
from collections import deque

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from motionlab.geometry.errors import InputError
from motionlab.planning.gripper.grid import cspace_grid
from motionlab.planning.gripper.components import grid_path, nearest_cell, torus_components
from motionlab.scenarios.gripper.env import DATA_DIR, load_gripper_env

Cell = tuple[int, int, int]


def neighbours(cell: Cell, shape: tuple[int, ...]) -> list[Cell]:
    out = []
    for axis in range(3):
        for step in (-1, 1):
            moved = list(cell)
            moved[axis] = (moved[axis] + step) % shape[axis]
            out.append((moved[0], moved[1], moved[2]))
    return out


def bfs_distances(free: np.ndarray, start: Cell) -> dict[Cell, int]:
    distance = {start: 0}
    queue = deque([start])
    while queue:
        cell = queue.popleft()
        for other in neighbours(cell, free.shape):
            if free[other] and other not in distance:
                distance[other] = distance[cell] + 1
                queue.append(other)
    return distance


def bfs_components(free: np.ndarray) -> list[set[Cell]]:
    seen: set[Cell] = set()
    parts = []
    for index in zip(*np.nonzero(free)):
        cell = (int(index[0]), int(index[1]), int(index[2]))
        if cell not in seen:
            part = set(bfs_distances(free, cell))
            seen |= part
            parts.append(part)
    return parts


grids = st.tuples(st.integers(2, 6), st.integers(2, 6), st.integers(2, 6)).flatmap(
    lambda shape: arrays(np.bool_, shape, elements=st.booleans())
)


@settings(max_examples=150, deadline=None)
@given(grids)
def test_components_match_breadth_first_search(free: np.ndarray) -> None:
    result = torus_components(free)
    expected = bfs_components(free)
    assert result.count == len(expected)
    assert sorted(result.sizes().tolist()) == sorted(len(p) for p in expected)
    for part in expected:
        assert len({int(result.labels[c]) for c in part}) == 1
    assert np.all((result.labels > 0) == free)


def test_wrap_around_joins_the_two_ends_of_every_axis() -> None:
    for axis in range(3):
        free = np.zeros((6, 6, 6), dtype=bool)
        index = [slice(2, 3)] * 3
        for end in (0, 5):
            index[axis] = slice(end, end + 1)
            free[tuple(index)] = True
        assert torus_components(free).count == 1  # without wrap-around these are 2 cells apart


@settings(max_examples=100, deadline=None)
@given(grids, st.data())
def test_grid_path_is_a_shortest_free_path(free: np.ndarray, data: st.DataObject) -> None:
    shape = free.shape
    start = tuple(data.draw(st.integers(0, n - 1)) for n in shape)
    goal = tuple(data.draw(st.integers(0, n - 1)) for n in shape)
    to_angles = lambda cell: 2 * math.pi * np.array(cell) / np.array(shape)  # noqa: E731
    path = grid_path(free, to_angles(start), to_angles(goal))
    assert (path.start_cell, path.goal_cell) == (start, goal)
    reachable = bfs_distances(free, start) if free[start] else {}
    assert path.connected == (goal in reachable)
    if not path.connected:
        assert path.reason and len(path.cells) == 0
        return
    cells = [tuple(int(v) for v in c) for c in path.cells]
    assert cells[0] == start and cells[-1] == goal
    assert all(free[c] for c in cells)
    assert all(b in neighbours(a, shape) for a, b in zip(cells, cells[1:]))
    assert len(cells) - 1 == reachable[goal]


def test_nearest_cell_wraps_angles() -> None:
    assert nearest_cell([2 * math.pi - 1e-6, -math.pi, 7 * math.pi], (10, 10, 10)) == (0, 5, 5)
    assert nearest_cell([0.31, 0.0, 0.0], (10, 10, 10)) == (0, 0, 0)
    assert nearest_cell([0.32, 0.0, 0.0], (10, 10, 10)) == (1, 0, 0)
    with pytest.raises(InputError, match="configuration"):
        nearest_cell([0.0, float("nan"), 0.0], (10, 10, 10))


def test_disconnected_sample_env_separates_link1_left_from_right() -> None:
    env = load_gripper_env(DATA_DIR / "gripper_disconnected.env")
    free = cspace_grid(env, 48).free
    right, left = [0.0, 1.0, 0.5], [math.pi, 1.0, 0.5]
    assert free[nearest_cell(right, free.shape)] and free[nearest_cell(left, free.shape)]
    apart = grid_path(free, right, left)
    assert not apart.connected and "different free components" in apart.reason
    together = grid_path(free, right, [0.0, -1.0, 0.5])
    assert together.connected
    q = together.configurations(free.shape)
    assert np.all(free[tuple(together.cells.T)]) and q.shape == (len(together.cells), 3)


def test_bad_grid_rejected() -> None:
    with pytest.raises(InputError, match="3-D bool grid"):
        torus_components(np.zeros((3, 3)))


@pytest.mark.parametrize("shape", [(0, 4, 4), (4, 0, 4), (4, 4, 0)])
def test_a_grid_with_an_empty_axis_is_refused(shape: tuple[int, int, int]) -> None:
    # numpy's IndexError (take from an empty axis) in torus_components
    with pytest.raises(InputError, match=rf"^free: expected a grid of at least one cell along every axis, got shape \({shape[0]}, {shape[1]}, {shape[2]}\)$"):
        torus_components(np.ones(shape, dtype=bool))
    with pytest.raises(InputError, match=r"^free: expected a grid of at least one cell"):
        grid_path(np.ones(shape, dtype=bool), [0.0, 0.0, 0.0], [1.0, 1.0, 1.0])


@pytest.mark.parametrize(
    ("resolution", "message"),
    [
        ([0, 8, 8], r"^resolution\[0\]: expected a positive integer, got 0$"),  # a divide-by-zero warning, then the cell (0, 3, 4)
        ((8, -2, 8), r"^resolution\[1\]: expected a positive integer, got -2$"),
        ((8, 8, 2.5), r"^resolution\[2\]: expected a positive integer, got the number 2.5$"),
        ((8, 8), r"^resolution: expected 3 cell counts \(n1, n2, n3\), got \(8, 8\)$"),
        (8, r"^resolution: expected 3 cell counts \(n1, n2, n3\), got 8$"),
    ],
)
def test_nearest_cell_refuses_a_resolution_that_is_not_three_cell_counts(resolution: object, message: str) -> None:
    with pytest.raises(InputError, match=message):
        nearest_cell([1.0, 2.0, 3.0], resolution)  # type: ignore[arg-type]
