"""Bug1 (Lumelsky & Stepanov 1987): circumnavigate, return to the closest point, leave.

On contact the robot walks the whole boundary loop to the left (obstacle on
its right) back to the hit point, remembering the loop point closest to the
goal (exact: the closest point of each edge). It returns there along the
shorter way round and leaves toward the goal. If the goal direction is
blocked at that point the goal is enclosed and the run stops with status
``"unreachable"``.

Reference: V. J. Lumelsky and A. A. Stepanov, "Path-planning strategies for a
point mobile automaton moving amidst unknown obstacles of arbitrary shape",
Algorithmica 2, 403-430, 1987. Bug1 is complete: each loop is met at most
once and its path is at most |start - goal| + 1.5 * (sum of the perimeters of
the loops met; a loop merged with the world border includes its border stretches).
"""

from __future__ import annotations

from functools import partial

import numpy as np

from motionlab.geometry.types import Array
from motionlab.planning.bug.boundary import BoundaryGeometry, Contact
from motionlab.planning.bug.result import BugOptions, BugResult, Follow, drive, geometry_for
from motionlab.planning.bug.world import BugWorld


def _follow(geometry: BoundaryGeometry, contact: Contact, path: list[Array]) -> Follow:
    goal = np.asarray(geometry.world.goal)
    loop, perimeter = contact.loop, geometry.perimeters[contact.loop]
    points, arc = geometry.closest_to(loop, goal)
    distance = np.linalg.norm(points - goal, axis=1)
    offset = (arc - contact.s) % perimeter
    ties = distance <= distance.min() + geometry.tolerance
    best = float(offset[ties].min())  # the first closest point met on the way round
    lap = geometry.walk(loop, contact.s, perimeter)
    back = geometry.walk(loop, contact.s, best) if best <= 0.5 * perimeter else geometry.walk(
        loop, contact.s, perimeter - best, -1
    )
    walked = np.vstack([lap, back[1:]])
    if not geometry.leaves(loop, contact.s + best, goal):
        return Follow(walked, "unreachable")
    return Follow(walked)


def hit_bound(geometry: BoundaryGeometry) -> int:
    """Most obstacle encounters of Bug1 on ``geometry``'s world: each loop is met at most once, plus one of slack."""
    return len(geometry.loops) + 1


def bug1(world: BugWorld, options: BugOptions = BugOptions()) -> BugResult:
    """Run Bug1 on ``world``.

    Returns
    -------
    BugResult
        ``"reached"`` or ``"unreachable"`` (never ``"cycles"``).
    """
    geometry = geometry_for(world)
    return drive(geometry, options, "bug1", partial(_follow, geometry), hit_bound(geometry))
