"""Components and grid paths refuse a grid whose working memory exceeds the available RAM, before allocating it."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from motionlab.geometry.budget import available_memory
from motionlab.geometry.errors import InputError
from motionlab.planning.gripper.components import (
    COMPONENTS_BYTES_PER_CELL,
    GRAPH_BYTES_PER_CELL,
    TorusGraph,
    grid_path,
    torus_components,
)
from tests.conftest import traced_peak_bytes

SIDE = int((2.0 * available_memory() / COMPONENTS_BYTES_PER_CELL) ** (1 / 3)) + 1
"""Grid points per axis whose components alone would need twice the available RAM."""

HUGE = np.broadcast_to(np.True_, (SIDE, SIDE, SIDE))  # every cell free, and no memory of its own


@pytest.mark.parametrize(
    ("use", "run"),
    [
        ("the components", torus_components),
        ("the path graph", TorusGraph),
        ("the path graph", lambda free: grid_path(free, (0.0, 0.0, 0.0), (1.0, 1.0, 1.0))),
    ],
)
def test_an_oversized_grid_is_refused_naming_free(use: str, run: Callable[[np.ndarray], object]) -> None:
    with pytest.raises(InputError, match=rf"^free: {use} of a {SIDE:,} x {SIDE:,} x {SIDE:,} grid needs ~.* of memory"):
        run(HUGE)


def test_the_estimates_cover_the_measured_peaks() -> None:
    free = np.ones((96, 64, 48), dtype=bool)  # all free: the most nodes and edges a grid of this size has
    assert traced_peak_bytes(lambda: torus_components(free)) <= COMPONENTS_BYTES_PER_CELL * free.size
    assert traced_peak_bytes(lambda: TorusGraph(free).path((0, 0, 0), (48, 32, 24))) <= GRAPH_BYTES_PER_CELL * free.size
