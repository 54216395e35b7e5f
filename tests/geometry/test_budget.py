"""The one guard on memory and work: refuses before allocating, names the field, lets --force lift only the work limit.

The memory limit is this machine's real available RAM (psutil), so the
oversized requests below are sized from it; the builders must refuse them
before allocating anything (a test that allocated would be killed).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from motionlab.geometry.budget import WORK_LIMIT_S, Cost, available_memory, require_affordable, require_grid_fits, require_memory
from motionlab.geometry.errors import InputError
from motionlab.geometry.minkowski import DiskMinkowskiSum
from motionlab.planning.cobstacles.pr_arm import pr_cobstacle
from motionlab.planning.cobstacles.rotating_disk import rotating_disk_cobstacle
from motionlab.planning.cobstacles.sampled import sampled_cobstacle
from motionlab.planning.lattice.search import LatticeOptions, lattice_search
from motionlab.robots.pr_arm import PRArm
from motionlab.scenarios.ddrive.room import ROOM_FILE, load_ddrive_scenario
from motionlab.scenarios.traffic.simulation import simulate_traffic

SQUARE = np.array([[2.0, 2.0], [4.0, 2.0], [4.0, 4.0], [2.0, 4.0]])
TRIANGLE = np.array([[-0.5, -0.3], [0.5, -0.3], [0.0, 0.5]])


def test_memory_beyond_what_is_available_is_refused_naming_the_field() -> None:
    require_memory(Cost("--counts", "a small grid", 1024.0, 0.0))
    with pytest.raises(InputError, match=r"^--counts: a huge grid needs ~[\d.,]+ (GiB|TiB) of memory, more than the [\d.,]+ GiB available$"):
        require_memory(Cost("--counts", "a huge grid", 2.0 * available_memory(), 0.0))


def test_force_lifts_the_work_limit_but_never_the_memory_limit() -> None:
    slow = Cost("--seeds", "200,000 runs", 1024.0, 2.0 * WORK_LIMIT_S)
    with pytest.raises(InputError, match=r"^--seeds: 200,000 runs is ~2.0 h of computation, over the limit of 1.0 h of one core; pass --force"):
        require_affordable([slow])
    require_affordable([slow], force=True)
    big = Cost("--n", "10,000,000 vehicles", 2.0 * available_memory(), 1.0)
    with pytest.raises(InputError, match="^--n: 10,000,000 vehicles needs .* available; --force does not lift this$"):
        require_affordable([big], force=True)


def test_the_pieces_add_up_and_the_largest_is_named() -> None:
    half = 0.6 * available_memory()
    pieces = [Cost("--n", "the vehicles", half, 0.0), Cost("--steps", "the steps", 1.5 * half, 0.0)]
    for piece in pieces:
        require_memory(piece)  # each alone might fit ...
    with pytest.raises(InputError, match=r"^--steps: the steps needs ~.* of memory \(~.* in all\)"):
        require_affordable(pieces)  # ... but not together


GIANT = 10 * int(available_memory() ** (1 / 3))
"""Grid points per axis so that a 3-D grid of them needs far more than the available RAM."""

BUILDERS: dict[str, Callable[[], object]] = {
    "rotating-disk": lambda: rotating_disk_cobstacle(DiskMinkowskiSum(SQUARE, 0.5), (0, 6), (0, 6), (GIANT, GIANT, GIANT)),
    "sampled": lambda: sampled_cobstacle(TRIANGLE, [SQUARE], (0, 6), (0, 6), (GIANT, GIANT, GIANT)),
    "pr": lambda: pr_cobstacle(PRArm(), [SQUARE], GIANT**2, GIANT),
    "lattice": lambda: lattice_search(load_ddrive_scenario(ROOM_FILE), LatticeOptions(resolution=1e-5)),
    "traffic": lambda: simulate_traffic(GIANT**3, 2),
}


@pytest.mark.parametrize("kind", sorted(BUILDERS))
def test_library_builders_refuse_before_allocating(kind: str) -> None:
    with pytest.raises(InputError, match="of memory, more than the"):
        BUILDERS[kind]()


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: pr_cobstacle(PRArm(), [SQUARE], x_count=10**12), r"^x_count, theta_count: a 1,000,000,000,000 x 360 grid needs"),
        (lambda: rotating_disk_cobstacle(DiskMinkowskiSum(SQUARE, 0.5), (0, 6), (0, 6), (10**12, 2, 1)), r"^counts: a 1,000,000,000,000 x 2 x 1 grid needs"),
        (lambda: sampled_cobstacle(TRIANGLE, [SQUARE], (0, 6), (0, 6), (2, 10**12, 1)), r"^counts: a 2 x 1,000,000,000,000 x 1 grid needs"),
    ],
    ids=["pr", "rotating-disk", "sampled"],
)
def test_one_huge_axis_is_refused_naming_its_argument_before_the_axis_is_built(build: Callable[[], object], message: str) -> None:
    """An axis of 10^12 samples alone is 8 TB: building it before the grid's check was a MemoryError in numpy."""
    with pytest.raises(InputError, match=message):
        build()


def test_the_grid_helper_keeps_its_message() -> None:
    with pytest.raises(InputError, match=r"^resolution: a grid of [\d,]+ cells needs"):
        require_grid_fits(available_memory(), 2, "resolution")
