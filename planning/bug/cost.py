"""Estimated work of a bug-algorithm run, from the world alone (``motionlab.geometry.budget``).

A run is a sequence of obstacle encounters. Each algorithm bounds their number
on a given world (its ``hit_bound``: loops for Bug1, m-line points for Bug2,
loop vertices for Bug A), and a typical encounter makes two or three
straight-move tests (``TESTS_PER_HIT``). A straight-move test (``BoundaryGeometry.first_entry``)
costs a fixed part plus a part per boundary edge, and each encounter walks
about 1.5 mean loops of vertices. The constants were measured on worlds of
100 to 12,000 edges and rounded up.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from motionlab.geometry.budget import Cost
from motionlab.geometry.errors import InputError
from motionlab.planning.bug.boundary import BoundaryGeometry
from motionlab.planning.bug.bug1 import hit_bound as bug1_hits
from motionlab.planning.bug.bug2 import hit_bound as bug2_hits
from motionlab.planning.bug.bug_a import hit_bound as bug_a_hits
from motionlab.planning.bug.result import geometry_for
from motionlab.planning.bug.world import BugWorld

MOVE_TEST_S = 5e-3
"""Fixed seconds of one straight-move test (measured 2 to 4 ms with the other core busy, rounded up)."""
MOVE_TEST_EDGE_S = 1e-6
"""Seconds per boundary edge of one straight-move test (measured ~0.5 us, rounded up)."""
WALK_VERTEX_S = 2e-5
"""Seconds per vertex passed while walking a loop (measured ~10 us, rounded up)."""

HIT_BOUNDS: dict[str, Callable[[BoundaryGeometry], int]] = {"bug_a": bug_a_hits, "bug1": bug1_hits, "bug2": bug2_hits}
"""Per algorithm name: the most obstacle encounters it can have on a world."""
TESTS_PER_HIT = {"bug_a": 2.0, "bug1": 2.0, "bug2": 3.0}
"""Straight-move tests per encounter, typical: the move that hits, then one leave test (Bug1: at the closest
point; Bug A: at the first vertex ahead, usually free), or two for Bug2 (m-line points on the loop closer to
the goal than the hit point but blocked are rare). A walk past many blocked vertices is paid for by the slack
of the hit bounds, which typical runs stay far below."""


def bug_cost(world: BugWorld, algorithm: str, field: str = "world") -> Cost:
    """Estimated work of running ``algorithm`` on ``world``, naming ``field`` (the world's option or file).

    Raises
    ------
    InputError
        For an unknown ``algorithm`` or a ``world`` that is not a ``BugWorld``.
    """
    if algorithm not in HIT_BOUNDS:
        raise InputError(f"algorithm: unknown {algorithm!r}; expected one of {', '.join(HIT_BOUNDS)}")
    geometry = geometry_for(world)
    hits = HIT_BOUNDS[algorithm](geometry)
    tests = hits * TESTS_PER_HIT[algorithm] + 1.0
    edges = len(geometry.ring_starts)
    mean_loop = float(np.mean([len(loop) for loop in geometry.loops])) if geometry.loops else 0.0
    seconds = tests * (MOVE_TEST_S + edges * MOVE_TEST_EDGE_S) + hits * 1.5 * mean_loop * WALK_VERTEX_S
    what = f"{algorithm} on {len(world.obstacles):,} polygons ({edges:,} edges, up to {hits:,} obstacle encounters)"
    return Cost(field, what, 0.0, seconds)
