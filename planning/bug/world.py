"""The world of the bug algorithms: a bounded plane, a start, a goal and polygonal obstacles.

Obstacles are simple polygons, convex or not, optionally with holes (a ring
with a hole is how a goal or a start gets enclosed). Obstacles must be
pairwise disjoint (an island strictly inside a ring's hole is apart from the
ring) and lie inside the bounds; they may touch its border, which
is a wall like any obstacle boundary. Start and goal must lie in free space
(neither on an obstacle boundary nor on the border). Every check names the
offending item by its ``label`` (a file loader puts ``file:line`` there).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.disk_kernels import point_segment_distance
from motionlab.geometry.polygons import points_in_padded_polygons, polygons_collide, validate_simple_polygon
from motionlab.geometry.segments import segments_collide_kernel
from motionlab.geometry.shapes import Rectangle
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_array, finite_points, require_type

RELATIVE_TOLERANCE = 1e-9
"""Geometric tolerance of the bug algorithms, as a fraction of the bounds' diagonal."""


def _inside(points: Array, vertices: Array) -> NDArray[np.bool_]:
    return points_in_padded_polygons(np.atleast_2d(points), vertices, np.asarray(len(vertices)))


BOX_PAIR_BLOCK = 1 << 20
"""Candidate pairs expanded at a time by ``box_overlap_pairs``, so memory stays bounded (~50 bytes each)."""


def _box_sweep(lo: Array, hi: Array) -> tuple[int, int, NDArray[np.intp], NDArray[np.intp]]:
    """(pairs overlapping on the sweep axis, that axis, the order along it, each item's range end).

    The sweep axis is the one (0 or 1, 0 on a tie) with fewer overlapping intervals.
    """
    sweeps = []
    for axis in (0, 1):
        order = np.argsort(lo[:, axis], kind="stable")
        ends = np.searchsorted(lo[order, axis], hi[order, axis], side="right")
        sweeps.append((int(np.sum(ends - np.arange(1, len(order) + 1))), axis, order, ends))
    return min(sweeps, key=lambda sweep: sweep[0])


def ring_boxes(rings: Sequence[Array]) -> tuple[Array, Array]:
    """(k, 2) lower and upper corners of the bounding boxes of ``rings`` ((n_i, 2) vertex arrays)."""
    lo = np.array([r.min(axis=0) for r in rings]).reshape(-1, 2)
    hi = np.array([r.max(axis=0) for r in rings]).reshape(-1, 2)
    return lo, hi


def box_sweep_pairs(lo: Array, hi: Array) -> int:
    """How many pairs ``box_overlap_pairs`` examines: pairs whose closed boxes overlap on its sweep axis."""
    if len(lo) < 2:
        return 0
    return _box_sweep(np.asarray(lo, dtype=float), np.asarray(hi, dtype=float))[0]


def box_overlap_pairs(lo: Array, hi: Array) -> Iterator[tuple[NDArray[np.intp], NDArray[np.intp]]]:
    """Blocks of index pairs (i, j), i != j, whose closed axis-aligned boxes ``[lo, hi]`` share a point.

    Sort and sweep along the axis with fewer overlapping intervals, then keep the pairs that
    overlap on the other axis too. Touching boxes count, so every pair of closed polygons
    that shares a point is among the pairs returned (each pair once, in either order).
    """
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    if len(lo) < 2:
        return
    _, axis, order, ends = _box_sweep(lo, hi)
    other = 1 - axis
    starts = np.arange(1, len(order) + 1)
    counts = np.maximum(ends - starts, 0)
    first = 0
    while first < len(order):
        total = np.cumsum(counts[first:])
        last = first + max(1, int(np.searchsorted(total, BOX_PAIR_BLOCK, side="right")))
        block = counts[first:last]
        owners = np.repeat(np.arange(first, last), block)
        offsets = np.arange(len(owners)) - np.repeat(np.cumsum(block) - block, block)
        partners = starts[owners] + offsets
        i, j = order[owners], order[partners]
        keep = (lo[j, other] <= hi[i, other]) & (lo[i, other] <= hi[j, other])
        if np.any(keep):
            yield i[keep], j[keep]
        first = last


def _overlapping_rings(rings: Sequence[Array]) -> Iterator[tuple[int, int]]:
    """Pairs (i, j), i > j, of rings whose bounding boxes overlap: the only ones that can collide."""
    pairs = [np.stack([np.maximum(i, j), np.minimum(i, j)], axis=1) for i, j in box_overlap_pairs(*ring_boxes(rings))]
    if pairs:
        for i, j in sorted(map(tuple, np.concatenate(pairs).tolist())):
            yield int(i), int(j)


def _edges_meet(p: Array, q: Array) -> bool:
    return bool(np.any(segments_collide_kernel(
        p[:, None], np.roll(p, -1, axis=0)[:, None], q[None], np.roll(q, -1, axis=0)[None]
    )))


def _strictly_inside(inner: Array, outer: Array) -> bool:
    """Whether the simple polygon ``inner`` lies inside ``outer`` without touching its boundary."""
    return not _edges_meet(inner, outer) and bool(_inside(inner[:1], outer)[0])


@dataclass(frozen=True, eq=False)
class BugObstacle:
    """A simple polygon ``outer`` (k, 2) minus disjoint simple ``holes``, all stored counter-clockwise.

    Parameters
    ----------
    name
        Obstacle name, used in messages.
    outer
        Outer boundary vertices, either orientation.
    holes
        Hole boundaries strictly inside ``outer`` and pairwise disjoint.
    label
        Where the obstacle came from, for error messages; defaults to ``obstacle 'name'``.
    """

    name: str
    outer: Array
    holes: tuple[Array, ...] = ()
    label: str = ""

    def __post_init__(self) -> None:
        require_type(self.name, str, "name", "the obstacle's name, a string")
        label = self.label or f"obstacle {self.name!r}"
        object.__setattr__(self, "label", label)
        outer = validate_simple_polygon(self.outer, f"{label} outer boundary")
        require_type(self.holes, (tuple, list), f"{label} holes", "a tuple of hole boundaries")
        holes = tuple(validate_simple_polygon(h, f"{label} hole {i}") for i, h in enumerate(self.holes))
        for i, hole in enumerate(holes):
            if not _strictly_inside(hole, outer):
                raise InputError(f"{label} hole {i}: expected a hole strictly inside the outer boundary")
        for i, j in _overlapping_rings(holes):
            if polygons_collide(holes[i], holes[j], check_input=False).collides:
                raise InputError(f"{label} hole {i}: overlaps or touches hole {j}")
        for ring in (outer, *holes):
            ring.setflags(write=False)
        object.__setattr__(self, "outer", outer)
        object.__setattr__(self, "holes", holes)

    def covers(self, points: Array) -> NDArray[np.bool_]:
        """(k,) whether each (k, 2) point (or one (2,) point) lies in the closed obstacle (boundary included).

        ``InputError`` naming ``points`` if they are not finite numbers of that shape.
        """
        points = np.atleast_2d(finite_points(points, "points", 2))
        inside = _inside(points, self.outer)
        for hole in self.holes:
            on_hole_boundary = point_segment_distance(
                points[:, None], hole[None], np.roll(hole, -1, axis=0)[None]
            ).min(axis=1) == 0.0
            inside &= ~_inside(points, hole) | on_hole_boundary
        return inside

    def rings(self) -> tuple[Array, ...]:
        """Outer boundary then holes, counter-clockwise."""
        return (self.outer, *self.holes)

    def meets(self, other: BugObstacle) -> bool:
        """Whether the two closed obstacles share a point: their outer boundaries collide, and
        neither lies strictly inside a hole of the other (an island in a ring's hole is apart from it)."""
        if not polygons_collide(self.outer, other.outer, check_input=False).collides:
            return False
        in_hole = any(_strictly_inside(b.outer, hole) for a, b in ((self, other), (other, self)) for hole in a.holes)
        return not in_hole


@dataclass(frozen=True, eq=False)
class BugWorld:
    """A bug-algorithm problem: ``bounds``, ``start``, ``goal`` and disjoint ``obstacles``.

    Parameters
    ----------
    bounds
        The world rectangle; obstacles lie inside it. Its border is a wall: an obstacle
        touching it closes the free space there.
    start, goal
        (2,) points in free space, more than the tolerance away from every obstacle and
        from the border.
    obstacles
        Pairwise disjoint obstacles.
    start_label, goal_label
        Names of the start and goal in error messages.

    Raises
    ------
    InputError
        Naming the offending item, for NaN, a point outside the bounds, on its border or
        not in free space, an obstacle outside the bounds, or two obstacles that overlap or touch.
    """

    bounds: Rectangle
    start: Array
    goal: Array
    obstacles: tuple[BugObstacle, ...] = ()
    start_label: str = "start"
    goal_label: str = "goal"
    tolerance: float = field(init=False)

    def __post_init__(self) -> None:
        require_type(self.bounds, Rectangle, "bounds", "a Rectangle")
        diagonal = float(np.hypot(self.bounds.xmax - self.bounds.xmin, self.bounds.ymax - self.bounds.ymin))
        object.__setattr__(self, "tolerance", RELATIVE_TOLERANCE * diagonal)
        require_type(self.obstacles, (tuple, list), "obstacles", "a tuple of BugObstacle")
        obstacles = tuple(self.obstacles)
        for obstacle in obstacles:
            require_type(obstacle, BugObstacle, "obstacles", "BugObstacle items")
            if not np.all(self.bounds.contains(obstacle.outer)):
                raise InputError(f"{obstacle.label}: expected all vertices inside the bounds")
        # Only obstacles whose bounding boxes overlap can collide (sort and sweep, then the exact test).
        for i, j in _overlapping_rings([o.outer for o in obstacles]):
            if obstacles[i].meets(obstacles[j]):
                raise InputError(f"{obstacles[i].label}: overlaps or touches {obstacles[j].label}")
        object.__setattr__(self, "obstacles", obstacles)
        for name, label in (("start", self.start_label), ("goal", self.goal_label)):
            point = finite_array(getattr(self, name), label, (2,))
            self._check_free(point, label)
            point.setflags(write=False)
            object.__setattr__(self, name, point)

    def _check_free(self, point: Array, label: str) -> None:
        if not self.bounds.contains(point[None])[0]:
            raise InputError(f"{label}: {point.tolist()} lies outside the bounds")
        if not self.bounds.contains(point[None], margin=self.tolerance)[0]:
            raise InputError(f"{label}: {point.tolist()} lies on the border of the bounds; expected a point in free space")
        for obstacle in self.obstacles:
            for ring in obstacle.rings():
                gap = float(point_segment_distance(point, ring, np.roll(ring, -1, axis=0)).min())
                if gap <= self.tolerance:
                    raise InputError(
                        f"{label}: {point.tolist()} lies on the boundary of {obstacle.label}; "
                        "expected a point in free space"
                    )
            if obstacle.covers(point)[0]:
                raise InputError(f"{label}: {point.tolist()} lies inside {obstacle.label}")
