"""Bug2 (Lumelsky & Stepanov 1987): follow boundaries until back on the m-line, closer to the goal.

The m-line is the segment from start to goal. On contact at hit point H the
robot follows the boundary to the left (obstacle on its right) and leaves at
the first point where it meets the m-line closer to the goal than H and can
move toward the goal. Returning to H without such a point means the goal is
enclosed: status ``"unreachable"``.

Reference: V. J. Lumelsky and A. A. Stepanov, "Path-planning strategies for a
point mobile automaton moving amidst unknown obstacles of arbitrary shape",
Algorithmica 2, 403-430, 1987.
"""

from __future__ import annotations

from functools import partial

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.disk_kernels import point_segment_distance
from motionlab.geometry.segments import cross2
from motionlab.geometry.types import Array
from motionlab.planning.bug.boundary import BoundaryGeometry, Contact
from motionlab.planning.bug.result import BugOptions, BugResult, Follow, drive, geometry_for
from motionlab.planning.bug.world import BugWorld


def _m_line_meetings(
    a: Array, edge: Array, start: Array, goal: Array, tolerance: float
) -> tuple[NDArray[np.bool_], Array, NDArray[np.bool_]]:
    """For edges from ``a`` (n, 2) along ``edge`` (n, 2): whether each crosses the m-line [start, goal], where
    (the edge parameter u), and whether each start vertex lies on it (within ``tolerance``)."""
    r = goal - start
    denom = cross2(edge, r[None])
    safe = np.where(denom != 0.0, denom, 1.0)
    w = start - a
    u, v = cross2(w, r[None]) / safe, cross2(w, edge) / safe
    crossing = (denom != 0.0) & (u >= 0.0) & (u <= 1.0) & (v >= 0.0) & (v <= 1.0)
    on_line = point_segment_distance(a, start[None], goal[None]) <= tolerance
    return crossing, u, on_line


def m_line_crossings(geometry: BoundaryGeometry, loop: int, start: Array, goal: Array) -> Array:
    """Arc lengths (unsorted) on ``loop`` where its boundary meets the m-line segment [start, goal].

    Edges that cross the m-line give their crossing point; vertices on the
    m-line (including both ends of an edge lying along it) give themselves.
    """
    a = geometry.loops[loop]
    edge = np.roll(a, -1, axis=0) - a
    cumulative = geometry.cumulative[loop][:-1]
    crossing, u, on_line = _m_line_meetings(a, edge, start, goal, geometry.tolerance)
    lengths = np.linalg.norm(edge, axis=1)
    return np.concatenate([cumulative[crossing] + u[crossing] * lengths[crossing], cumulative[on_line]])


def _follow(geometry: BoundaryGeometry, contact: Contact, path: list[Array]) -> Follow:
    world = geometry.world
    start, goal = np.asarray(world.start), np.asarray(world.goal)
    loop, perimeter = contact.loop, geometry.perimeters[contact.loop]
    hit_distance = float(np.linalg.norm(contact.point - goal))
    offsets = np.sort((m_line_crossings(geometry, loop, start, goal) - contact.s) % perimeter)
    for offset in offsets[offsets > geometry.tolerance]:
        point = geometry.point_at(loop, contact.s + float(offset))
        closer = float(np.linalg.norm(point - goal)) < hit_distance - geometry.tolerance
        if closer and geometry.leaves(loop, contact.s + float(offset), goal):
            return Follow(geometry.walk(loop, contact.s, float(offset)))
    return Follow(geometry.walk(loop, contact.s, perimeter), "unreachable")


def hit_bound(geometry: BoundaryGeometry) -> int:
    """Most obstacle encounters of Bug2 on ``geometry``'s world, plus one of slack.

    Every hit point lies on the m-line, strictly closer to the goal than the one
    before, so each boundary point on the m-line is hit at most once.
    """
    start, goal = np.asarray(geometry.world.start), np.asarray(geometry.world.goal)
    a = geometry.edge_starts  # every loop's edges at once: the points m_line_crossings gives, counted
    crossing, _, on_line = _m_line_meetings(a, geometry.edge_ends - a, start, goal, geometry.tolerance)
    return int(np.count_nonzero(crossing) + np.count_nonzero(on_line)) + 1


def bug2(world: BugWorld, options: BugOptions = BugOptions()) -> BugResult:
    """Run Bug2 on ``world``.

    Returns
    -------
    BugResult
        ``"reached"`` or ``"unreachable"`` (never ``"cycles"``).
    """
    geometry = geometry_for(world)
    return drive(geometry, options, "bug2", partial(_follow, geometry), hit_bound(geometry))
