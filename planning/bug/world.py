"""The world of the bug algorithms: a bounded plane, a start, a goal and polygonal obstacles.

Obstacles are simple polygons, convex or not, optionally with holes (a ring
with a hole is how a goal or a start gets enclosed). Obstacles must be
pairwise disjoint and lie inside the bounds; they may touch its border, which
is a wall like any obstacle boundary. Start and goal must lie in free space
(neither on an obstacle boundary nor on the border). Every check names the
offending item by its ``label`` (a file loader puts ``file:line`` there).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.disk_kernels import point_segment_distance
from motionlab.geometry.polygons import points_in_padded_polygons, polygons_collide, validate_simple_polygon
from motionlab.geometry.segments import segments_collide_kernel
from motionlab.geometry.shapes import Rectangle
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_array

RELATIVE_TOLERANCE = 1e-9
"""Geometric tolerance of the bug algorithms, as a fraction of the bounds' diagonal."""


def _inside(points: Array, vertices: Array) -> NDArray[np.bool_]:
    return points_in_padded_polygons(np.atleast_2d(points), vertices, np.asarray(len(vertices)))


def _edges_meet(p: Array, q: Array) -> bool:
    return bool(np.any(segments_collide_kernel(
        p[:, None], np.roll(p, -1, axis=0)[:, None], q[None], np.roll(q, -1, axis=0)[None]
    )))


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
        label = self.label or f"obstacle {self.name!r}"
        object.__setattr__(self, "label", label)
        outer = validate_simple_polygon(self.outer, f"{label} outer boundary")
        holes = tuple(validate_simple_polygon(h, f"{label} hole {i}") for i, h in enumerate(self.holes))
        for i, hole in enumerate(holes):
            if _edges_meet(hole, outer) or not np.all(_inside(hole, outer)):
                raise InputError(f"{label} hole {i}: expected a hole strictly inside the outer boundary")
            for j in range(i):
                if polygons_collide(hole, holes[j], check_input=False).collides:
                    raise InputError(f"{label} hole {i}: overlaps or touches hole {j}")
        for ring in (outer, *holes):
            ring.setflags(write=False)
        object.__setattr__(self, "outer", outer)
        object.__setattr__(self, "holes", holes)

    def covers(self, points: Array) -> NDArray[np.bool_]:
        """(k,) whether each (k, 2) point lies in the closed obstacle (boundary included)."""
        points = np.atleast_2d(points)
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
        if not isinstance(self.bounds, Rectangle):
            raise InputError(f"bounds: expected a Rectangle, got {type(self.bounds).__name__}")
        diagonal = float(np.hypot(self.bounds.xmax - self.bounds.xmin, self.bounds.ymax - self.bounds.ymin))
        object.__setattr__(self, "tolerance", RELATIVE_TOLERANCE * diagonal)
        obstacles = tuple(self.obstacles)
        for obstacle in obstacles:
            if not isinstance(obstacle, BugObstacle):
                raise InputError(f"obstacles: expected BugObstacle items, got {type(obstacle).__name__}")
            if not np.all(self.bounds.contains(obstacle.outer)):
                raise InputError(f"{obstacle.label}: expected all vertices inside the bounds")
        for i, obstacle in enumerate(obstacles):
            for other in obstacles[:i]:
                if polygons_collide(obstacle.outer, other.outer, check_input=False).collides:
                    raise InputError(f"{obstacle.label}: overlaps or touches {other.label}")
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
