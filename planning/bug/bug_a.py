"""Bug A (the "Bug 0" strategy): head to the goal, follow boundaries to the left until the goal is in view.

The robot moves straight toward the goal; on contact it follows the boundary
to the left (obstacle on its right) and leaves at the first vertex from which
it can move toward the goal. Edge interiors need no test: whether the goal
direction is free is constant along an edge, and an edge that is free while
its start vertex is blocked is the reflex-corner case where leaving would
re-hit the previous edge at once, so the robot walks on to the edge's end.

Bug A is not complete (Lumelsky & Stepanov, "Path-planning strategies for a
point mobile automaton moving amidst unknown obstacles of arbitrary shape",
Algorithmica 2, 1987, give the family; Choset et al., *Principles of Robot
Motion*, 2005, Sec. 2.1, show Bug 0 looping). Since it always leaves at a
vertex, its hit points form a finite set, so a loop shows up as a repeated
hit (same loop, same arc length): the run stops with status ``"cycles"`` and
the repeating polyline. Walking a whole loop without a free vertex (the goal
enclosed by it) is also a cycle.
"""

from __future__ import annotations

import numpy as np

from motionlab.geometry.types import Array
from motionlab.planning.bug.boundary import BoundaryGeometry, Contact
from motionlab.planning.bug.result import BugOptions, BugResult, Follow, drive, geometry_for
from motionlab.planning.bug.world import BugWorld


class _BugAFollower:
    """Boundary behaviour of Bug A, remembering its hit states."""

    def __init__(self, geometry: BoundaryGeometry) -> None:
        self.geometry = geometry
        self.hits: list[tuple[Contact, int]] = []

    def _seen(self, contact: Contact) -> int | None:
        perimeter = self.geometry.perimeters[contact.loop]
        for previous, index in self.hits:
            gap = abs(previous.s - contact.s) % perimeter
            if previous.loop == contact.loop and min(gap, perimeter - gap) <= self.geometry.tolerance:
                return index
        return None

    def __call__(self, contact: Contact, path: list[Array]) -> Follow:
        geometry = self.geometry
        here = len(path) - 1
        first = self._seen(contact)
        if first is not None:
            return Follow(contact.point[None], "cycles", np.array(path[first:]))
        self.hits.append((contact, here))
        goal = np.asarray(geometry.world.goal)
        offsets, order = geometry.vertex_offsets(contact.loop, contact.s)
        for offset, vertex in zip(offsets, order):
            if geometry.leaves(contact.loop, float(geometry.cumulative[contact.loop][vertex]), goal):
                return Follow(geometry.walk(contact.loop, contact.s, float(offset)))
        lap = geometry.walk(contact.loop, contact.s, geometry.perimeters[contact.loop])
        return Follow(lap, "cycles", lap)


def hit_bound(geometry: BoundaryGeometry) -> int:
    """Most obstacle encounters of Bug A on ``geometry``'s world.

    After the first hit every hit point is where the move from a leave vertex
    toward the goal stops, so there are at most (loop vertices + 1) distinct ones,
    and the next one repeats: a cycle.
    """
    return sum(len(loop) for loop in geometry.loops) + 2


def bug_a(world: BugWorld, options: BugOptions = BugOptions()) -> BugResult:
    """Run Bug A on ``world``.

    Returns
    -------
    BugResult
        ``"reached"``, or ``"cycles"`` with the repeating polyline in ``cycle``.
    """
    geometry = geometry_for(world)
    return drive(geometry, options, "bug_a", _BugAFollower(geometry), hit_bound(geometry))
