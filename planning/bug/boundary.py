"""Exact geometry shared by the bug algorithms: straight moves and walks along the free space's boundary.

The free space is bounded by *loops* (``loops``) stored in walking order: the
robot follows boundaries "to the left" (it turns left on contact), so the
obstacle, or the world border, is always on its right. Outer boundaries are
therefore walked clockwise and hole boundaries counter-clockwise, and an
obstacle that touches the border merges with it into loops that run along the
border. A position on a loop is its arc length ``s`` in [0, perimeter) from the
loop's first vertex.

A straight move from p to q is blocked where it first enters an obstacle's
*interior*; sliding along an edge or grazing a vertex is free. That point is
found exactly: every parameter t at which [p, q] meets a boundary edge or
vertex is a candidate, and between consecutive candidates the segment is
either wholly inside an obstacle or wholly outside, which one midpoint test
decides.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.disk_kernels import point_segment_distance
from motionlab.geometry.segments import cross2
from motionlab.geometry.types import Array
from motionlab.planning.bug.loops import free_space_loops, pinch_visits
from motionlab.planning.bug.world import BugWorld

ANGLE_SLACK = 1e-9
"""Angle (radians) by which a direction may stray outside a pinch visit's side and still count as on it."""


FIRST_GAPS = 8
"""Gaps between candidate parameters that ``first_entry`` tests first; each next block is four times larger."""


def _boxes_meet(lo: Array, hi: Array, box_lo: Array, box_hi: Array) -> NDArray[np.bool_]:
    """(n,) whether each closed box [lo, hi] (n, 2) meets the closed box [box_lo, box_hi] ((2,) each)."""
    return np.all((lo <= box_hi) & (box_lo <= hi), axis=1)


def _edges(rings: Sequence[Array]) -> tuple[Array, Array]:
    """Start and end points, each (n, 2), of the edges of closed ``rings`` (each (k, 2))."""
    if not rings:
        return np.zeros((0, 2)), np.zeros((0, 2))
    return np.vstack(rings), np.vstack([np.roll(ring, -1, axis=0) for ring in rings])


def _ccw_angle(a: Array, b: Array) -> float:
    """Counter-clockwise angle in [0, 2 pi) from direction ``a`` to direction ``b`` (each (2,)), radians."""
    return float(np.arctan2(cross2(a, b), a @ b) % (2 * np.pi))


@dataclass(frozen=True, eq=False)
class Contact:
    """A point on a boundary loop: loop index, arc length ``s`` (workspace units) and the (2,) point."""

    loop: int
    s: float
    point: Array


class BoundaryGeometry:
    """Boundary loops of a ``BugWorld`` with exact ray casting and boundary walking."""

    def __init__(self, world: BugWorld) -> None:
        self.world = world
        self.tolerance = world.tolerance
        self.loops = free_space_loops(world)
        self.cumulative = tuple(
            np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.roll(v, -1, axis=0) - v, axis=1))]) for v in self.loops
        )
        self.perimeters = tuple(float(c[-1]) for c in self.cumulative)
        self.pinches = pinch_visits(self.loops)
        self.ring_starts, self.ring_ends = _edges([ring for obstacle in world.obstacles for ring in obstacle.rings()])
        self.ring_lo, self.ring_hi = np.minimum(self.ring_starts, self.ring_ends), np.maximum(self.ring_starts, self.ring_ends)
        self.longest_edge = float(np.max(self.ring_hi - self.ring_lo, initial=0.0)) * np.sqrt(2.0)
        self.obstacle_edges = np.cumsum([0] + [sum(len(ring) for ring in obstacle.rings()) for obstacle in world.obstacles])
        outer = [obstacle.outer for obstacle in world.obstacles]
        self.obstacle_lo = np.array([v.min(axis=0) for v in outer]).reshape(-1, 2) - self.tolerance
        self.obstacle_hi = np.array([v.max(axis=0) for v in outer]).reshape(-1, 2) + self.tolerance
        self.edge_starts, self.edge_ends = _edges(self.loops)
        self.edge_loop = np.concatenate([np.full(len(v), i) for i, v in enumerate(self.loops)]) if self.loops else np.zeros(0, int)
        self.edge_index = np.concatenate([np.arange(len(v)) for v in self.loops]) if self.loops else np.zeros(0, int)

    def interior(self, points: Array) -> NDArray[np.bool_]:
        """(k,) whether each (k, 2) point lies strictly inside some obstacle (beyond the tolerance).

        Only the obstacles whose bounding box (widened by the tolerance) holds a point
        are tested, each on the points in its box, and so is a point's clearance to
        their edges: the other obstacles and edges are farther than the tolerance, so
        the answer is the one of testing everything.
        """
        points = np.atleast_2d(points)
        covered = np.zeros(len(points), dtype=bool)
        gap = np.full(len(points), np.inf)
        for o in np.flatnonzero(_boxes_meet(self.obstacle_lo, self.obstacle_hi, points.min(axis=0), points.max(axis=0))):
            held = np.flatnonzero(np.all((self.obstacle_lo[o] <= points) & (points <= self.obstacle_hi[o]), axis=1))
            if len(held) == 0:
                continue
            edges = slice(self.obstacle_edges[o], self.obstacle_edges[o + 1])
            covered[held] |= self.world.obstacles[o].covers(points[held])
            distance = point_segment_distance(points[held][:, None], self.ring_starts[edges][None], self.ring_ends[edges][None])
            gap[held] = np.minimum(gap[held], distance.min(axis=1))
        return covered & (gap > self.tolerance)

    def _candidates(self, p: Array, q: Array) -> Array:
        """Sorted parameters t in [0, 1] where [p, q] may cross a boundary (a superset is harmless)."""
        r = q - p
        rr = float(r @ r)
        slack = 1e-9
        margin = self.tolerance + slack * (float(np.sqrt(rr)) + self.longest_edge)  # reach of the slack and of `near`
        close = _boxes_meet(self.ring_lo, self.ring_hi, np.minimum(p, q) - margin, np.maximum(p, q) + margin)
        a, b = self.ring_starts[close], self.ring_ends[close]
        s = b - a
        w = a - p
        denom = cross2(r[None], s)
        safe = np.where(denom != 0.0, denom, 1.0)
        t, u = cross2(w, s) / safe, cross2(w, r[None]) / safe
        crossing = (denom != 0.0) & (t >= -slack) & (t <= 1 + slack) & (u >= -slack) & (u <= 1 + slack)
        near = point_segment_distance(a, p[None], q[None]) <= self.tolerance
        along = (a - p) @ r / rr
        values = np.concatenate([[0.0, 1.0], t[crossing], along[near]])
        return np.unique(np.clip(values, 0.0, 1.0))

    def first_entry(self, p: Array, q: Array) -> float | None:
        """Parameter t in [0, 1) where the move p -> q first enters an obstacle interior, or None if free."""
        if len(self.ring_starts) == 0 or np.array_equal(p, q):
            return None
        ts = self._candidates(p, q)
        mids = 0.5 * (ts[:-1] + ts[1:])
        first, size = 0, FIRST_GAPS
        while first < len(mids):  # the gaps in order, in blocks of growing size: the first entry is usually near p
            chunk = mids[first:first + size]
            hit = np.flatnonzero(self.interior(p + chunk[:, None] * (q - p)))
            if len(hit):
                return float(ts[first + hit[0]])
            first, size = first + size, 4 * size
        return None

    def free_toward(self, p: Array, q: Array) -> bool:
        """Whether the robot at ``p`` can move a positive distance toward ``q`` without entering an obstacle."""
        t = self.first_entry(p, q)
        return t is None or t * float(np.linalg.norm(q - p)) > self.tolerance

    def leaves(self, loop: int, s: float, target: Array) -> bool:
        """Whether the robot at arc length ``s`` on ``loop`` can move a positive distance toward ``target``.

        Besides entering no obstacle (``free_toward``), at a pinch point (an obstacle
        vertex on the world border, passed once on each side) the direction must point
        into this visit's side: counter-clockwise from the outgoing edge to the incoming
        one. The robot never slips through the point to the free space beyond.
        """
        point = self.point_at(loop, s)
        return self._on_own_side(loop, s, target - point) and self.free_toward(point, target)

    def _on_own_side(self, loop: int, s: float, direction: Array) -> bool:
        """Whether ``direction`` (2,) points into the side of ``loop`` at ``s`` (always, away from pinch points)."""
        vertices, perimeter = self.loops[loop], self.perimeters[loop]
        apart = np.abs((self.cumulative[loop][:-1] - s + 0.5 * perimeter) % perimeter - 0.5 * perimeter)
        at = np.flatnonzero(self.pinches[loop] & (apart <= self.tolerance))
        if len(at) == 0:
            return True
        i = int(at[0])
        outgoing = vertices[(i + 1) % len(vertices)] - vertices[i]
        turn = _ccw_angle(outgoing, direction)
        return turn <= _ccw_angle(outgoing, vertices[i - 1] - vertices[i]) + ANGLE_SLACK or turn >= 2 * np.pi - ANGLE_SLACK

    def locate(self, point: Array) -> Contact:
        """The boundary contact at ``point`` (the nearest edge's loop and arc length)."""
        gap = point_segment_distance(point[None], self.edge_starts, self.edge_ends)
        e = int(np.argmin(gap))
        loop, i = int(self.edge_loop[e]), int(self.edge_index[e])
        start, end = self.edge_starts[e], self.edge_ends[e]
        length = float(np.linalg.norm(end - start))
        along = float(np.clip((point - start) @ (end - start) / length, 0.0, length))
        s = (float(self.cumulative[loop][i]) + along) % self.perimeters[loop]
        return Contact(loop, s, self.point_at(loop, s))

    def point_at(self, loop: int, s: float) -> Array:
        """The (2,) point at arc length ``s`` (any real; taken modulo the perimeter) on ``loop``."""
        vertices, cumulative = self.loops[loop], self.cumulative[loop]
        s = s % self.perimeters[loop]
        i = min(int(np.searchsorted(cumulative, s, side="right")) - 1, len(vertices) - 1)
        start, end = vertices[i], vertices[(i + 1) % len(vertices)]
        return start + (s - cumulative[i]) / (cumulative[i + 1] - cumulative[i]) * (end - start)

    def vertex_offsets(self, loop: int, s0: float) -> tuple[Array, NDArray[np.int64]]:
        """Arc-length offsets in (0, perimeter] from ``s0`` to each vertex of ``loop`` ahead, sorted, and their indices."""
        perimeter = self.perimeters[loop]
        offsets = (self.cumulative[loop][:-1] - s0) % perimeter
        offsets = np.where(offsets <= self.tolerance, offsets + perimeter, offsets)
        order = np.argsort(offsets, kind="stable")
        return offsets[order], order

    def walk(self, loop: int, s0: float, distance: float, direction: int = 1) -> Array:
        """The polyline (k, 2) walked along ``loop`` from ``s0`` over ``distance``.

        ``direction`` +1 walks in walking order (obstacle on the right), -1 backwards.
        The polyline starts at ``s0``, passes every vertex on the way and ends at
        ``s0 + direction * distance``.
        """
        perimeter = self.perimeters[loop]
        vertex_s = self.cumulative[loop][:-1]
        laps = int(distance // perimeter) + 2
        unwrapped = (vertex_s[None] + perimeter * np.arange(-laps, laps + 1)[:, None]).ravel()
        relative = direction * (unwrapped - s0)
        passed = np.sort(relative[(relative > self.tolerance) & (relative < distance - self.tolerance)])
        positions = np.concatenate([[0.0], passed, [distance]])
        return np.array([self.point_at(loop, s0 + direction * x) for x in positions])

    def closest_to(self, loop: int, target: Array) -> tuple[Array, Array]:
        """For each edge of ``loop``: its point closest to ``target`` (n, 2) and that point's arc length (n,)."""
        start = self.loops[loop]
        edge = np.roll(start, -1, axis=0) - start
        length2 = np.einsum("ij,ij->i", edge, edge)
        u = np.clip(np.einsum("ij,ij->i", target - start, edge) / length2, 0.0, 1.0)
        return start + u[:, None] * edge, self.cumulative[loop][:-1] + u * np.sqrt(length2)
