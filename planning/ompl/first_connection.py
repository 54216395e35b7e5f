"""The moment a PRM roadmap first connects start and goal, seen from the edge checks.

OMPL's Python bindings replace PRM's threaded ``solve`` (for PRM and PRM*)
with a single-threaded loop (``py-bindings/PRM.SingleThreadSolve.cpp``): it
grows the roadmap for 0.1 s, expands it for 0.05 s, and only between these
phases looks for a start-goal path. So a roadmap connected after 3 ms is
reported at 0.1 s, and first-solution times cluster at 0.1, 0.15, 0.25 s.

``RoadmapConnectivity`` follows the roadmap itself. PRM adds an edge for
every motion its checks pass: ``checkMotion(a, b)`` between a new milestone
and its neighbours, and the steps of its random-bounce expansion, which it
then copies into the roadmap. So a union-find over the configurations of
every successful edge check (keyed by their exact coordinates, since PRM
copies states) tracks the roadmap's connected components. When the start's
component meets a goal's, the time is recorded; if the planner should stop
at its first solution, ``solve`` ends the phase at once, PRM extracts the
path from the roadmap it has, and ``solve`` re-verifies it like any other.
Each goal configuration joins one goal node, so reaching any goal counts.
"""

from __future__ import annotations

import time

import numpy as np

from motionlab.geometry.types import Array

_GOAL = b"goal"
"""The node every goal configuration is joined to (no configuration's bytes are this short)."""


class RoadmapConnectivity:
    """Union-find over roadmap configurations, watching for the start-goal connection.

    Parameters
    ----------
    start
        (d,) start configuration.
    goals
        (k, d) goal configurations; reaching any of them counts.
    clock_start
        ``time.perf_counter()`` value that connection times are measured from (s).
    """

    def __init__(self, start: Array, goals: Array, clock_start: float) -> None:
        start = np.asarray(start, dtype=float)
        self._start = start.tobytes()
        self._clock_start = clock_start
        self._parent: dict[bytes, bytes] = {_GOAL: _GOAL, self._start: self._start}
        for goal in np.asarray(goals, dtype=float).reshape(-1, len(start)):
            self._parent[goal.tobytes()] = _GOAL
        self.connected_at: float | None = None
        """Seconds after ``clock_start`` when start and a goal first shared a component, or None."""
        self.edges_seen = 0
        """Valid edges recorded so far."""
        self.edges_at_connection: int | None = None
        """``edges_seen`` when start and a goal first connected, or None."""

    def _find(self, key: bytes) -> bytes:
        parent = self._parent
        root = key
        while parent.setdefault(root, root) != root:
            root = parent[root]
        while key != root:
            parent[key], key = root, parent[key]
        return root

    def add_edge(self, qa: Array, qb: Array) -> bool:
        """Record a valid edge between configurations ``qa`` and ``qb``; True the first time start and a goal connect."""
        self.edges_seen += 1
        root_a, root_b = self._find(qa.tobytes()), self._find(qb.tobytes())
        if root_a != root_b:
            self._parent[root_a] = root_b
        if self.connected_at is None and self._find(self._start) == self._find(_GOAL):
            self.connected_at = time.perf_counter() - self._clock_start
            self.edges_at_connection = self.edges_seen
            return True
        return False
