"""Vectorized collision tests of a convex footprint, at many poses or swept, against obstacles.

Every test is the separating-axis theorem (Gottschalk, Lin & Manocha 1996,
"OBBTree", SIGGRAPH) applied to the *convex hull of a point set*: two convex
sets are disjoint exactly when some edge normal of one of them separates
their projections. The hull of a point set is never built. Its edges join
pairs of its points, so the normals of *all* point pairs are a superset of
its edge normals. Any axis that separates proves disjointness, so testing a
superset keeps the test exact. For a disk the extra candidates are the
directions from its centre to the points (Ericson 2005, "Real-Time Collision
Detection", section 5.2.8). Sets are closed: touching counts as a hit.

The swept regions:

- **translation** of a convex footprint from pose a to pose b at the same
  heading sweeps exactly hull(F(a) u F(b)): an exact test;
- **rotation in place** about the reference point by ``turn`` is split into
  ``n`` steps of ``delta = turn / n``. If the footprint F contains the
  reference point, every arc traced by a point p of F between two step
  angles lies in the triangle (reference point, s R_i p, s R_{i+1} p) with
  ``s = 1 / cos(delta / 2)``, hence in hull(sF_i u sF_{i+1}). Testing those
  hulls is therefore conservative (never misses a hit); it over-reaches the
  true sweep by at most about ``rho_max * delta`` (rho_max the footprint's
  largest distance from the reference point).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Rectangle, Shape, squared_size
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_array

CHUNK = 4096
"""Sets tested per numpy pass (bounds temporary memory to a few MB)."""


def _rotate(points: Array, theta: Array) -> Array:
    """Points (k, 2) rotated by each angle of ``theta`` (N,): (N, k, 2)."""
    c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
    x, y = points[None, :, 0], points[None, :, 1]
    return np.stack([c * x - s * y, s * x + c * y], axis=-1)


def place(local: Array, poses: Array) -> Array:
    """(N, k, 2) copies of the (k, 2) polygon ``local`` placed at poses (N, 3) = (x, y, theta)."""
    return _rotate(local, poses[:, 2]) + poses[:, None, :2]


def edge_normals(vertices: Array) -> Array:
    """Normals (..., k, 2) of the edges of polygons (..., k, 2) (not normalized)."""
    edges = np.roll(vertices, -1, axis=-2) - vertices
    return np.stack([-edges[..., 1], edges[..., 0]], axis=-1)


def pair_normals(points: Array) -> Array:
    """Normals (..., k (k - 1) / 2, 2) of every pair of points (..., k, 2): the hull's candidate axes."""
    i, j = np.triu_indices(points.shape[-2], 1)
    d = points[..., j, :] - points[..., i, :]
    return np.stack([-d[..., 1], d[..., 0]], axis=-1)


def _separated(p: Array, q: Array, axes: Array) -> NDArray[np.bool_]:
    """(N,) whether some axis (N, A, 2) separates point sets p (N, k, 2) and q (N or 1, n, 2)."""
    pp = np.einsum("nad,nkd->nak", axes, p)
    qp = np.einsum("nad,nkd->nak", axes, np.broadcast_to(q, (len(p), *q.shape[1:])))
    return np.any((pp.max(axis=2) < qp.min(axis=2)) | (qp.max(axis=2) < pp.min(axis=2)), axis=1)


def hulls_hit_polygon(points: Array, axes: Array, polygon: Array) -> NDArray[np.bool_]:
    """Whether hull(points[n]) meets the closed convex ``polygon``, for each n.

    Parameters
    ----------
    points
        (N, k, 2) point sets (workspace units).
    axes
        (N, a, 2) candidate axes containing every hull edge normal of each set,
        e.g. ``pair_normals(points)`` or, for convex polygons, ``edge_normals``.
    polygon
        (n, 2) convex polygon, counter-clockwise.

    Returns
    -------
    ndarray of bool, (N,)
    """
    out = np.empty(len(points), dtype=bool)
    q = polygon[None]
    q_axes = edge_normals(polygon)[None]
    for start in range(0, len(points), CHUNK):
        p, a = points[start : start + CHUNK], axes[start : start + CHUNK]
        all_axes = np.concatenate([a, np.broadcast_to(q_axes, (len(p), *q_axes.shape[1:]))], axis=1)
        out[start : start + CHUNK] = ~_separated(p, q, all_axes)
    return out


def hulls_hit_disk(points: Array, axes: Array, center: Array, radius: float) -> NDArray[np.bool_]:
    """Whether hull(points[n]) meets the closed disk (``center``, ``radius``), for each n (see ``hulls_hit_polygon``)."""
    out = np.empty(len(points), dtype=bool)
    c = np.asarray(center, dtype=float)
    for start in range(0, len(points), CHUNK):
        p, a = points[start : start + CHUNK], axes[start : start + CHUNK]
        all_axes = np.concatenate([a, p - c], axis=1)
        pp = np.einsum("nad,nkd->nak", all_axes, p)
        mid = all_axes @ c
        half = radius * np.linalg.norm(all_axes, axis=2)
        apart = (pp.max(axis=2) < mid - half) | (mid + half < pp.min(axis=2))
        out[start : start + CHUNK] = ~np.any(apart, axis=1)
    return out


def rotation_steps(turn: float, max_step: float) -> int:
    """Number of equal steps of at most ``max_step`` (rad) that split a rotation by ``turn`` (rad)."""
    return max(1, math.ceil(abs(turn) / max_step - 1e-9))


@dataclass(frozen=True)
class _Obstacle:
    polygon: Array | None
    center: Array | None
    radius: float
    low: Array
    high: Array

    def hull_hits(self, points: Array, axes: Array) -> NDArray[np.bool_]:
        """Whether hull(points[n]) meets this obstacle, for each n: ``polygon`` if packed, else the disk."""
        if self.polygon is not None:
            return hulls_hit_polygon(points, axes, self.polygon)
        assert self.center is not None, "_pack sets center for every disk"
        return hulls_hit_disk(points, axes, self.center, self.radius)


def _pack(shape: Shape) -> _Obstacle:
    if isinstance(shape, Disk):
        return _Obstacle(None, shape.center, shape.radius, shape.center - shape.radius, shape.center + shape.radius)
    if isinstance(shape, (Rectangle, OrientedBox, ConvexPolygon)):
        vertices = np.asarray(shape.vertices(), dtype=float)
        return _Obstacle(vertices, None, 0.0, vertices.min(axis=0), vertices.max(axis=0))
    raise InputError(f"obstacles: unsupported shape type {type(shape).__name__}")


class FootprintKernel:
    """A convex footprint against fixed obstacles: static, translating and rotating tests in batch.

    Parameters
    ----------
    footprint
        (k, 2) convex polygon in the robot frame, counter-clockwise, containing
        the origin (the reference point the robot turns about).
    obstacles
        Disks, rectangles, oriented boxes and convex polygons.
    max_turn_step
        Largest rotation step of the conservative turning test (rad).
    """

    def __init__(self, footprint: Array, obstacles: Sequence[Shape], max_turn_step: float = math.pi / 32) -> None:
        local = finite_array(footprint, "footprint", (None, 2))
        if len(local) < 3 or np.any(np.sum(edge_normals(local) * local, axis=1) > 1e-12 * squared_size(local)):
            raise InputError("footprint: expected a counter-clockwise convex polygon containing the origin")
        if not 0.0 < max_turn_step <= math.pi / 4:
            raise InputError(f"max_turn_step: expected an angle in (0, pi/4] rad, got {max_turn_step!r}")
        self.footprint = local
        self.max_turn_step = float(max_turn_step)
        self._normals = edge_normals(local)
        self._obstacles = tuple(_pack(shape) for shape in obstacles)

    @property
    def obstacle_count(self) -> int:
        """Number of obstacles (columns of every result)."""
        return len(self._obstacles)

    def hull_hits(self, points: Array, axes: Array) -> NDArray[np.bool_]:
        """(N, M) whether hull(points[n]) meets obstacle m; ``axes`` as in ``hulls_hit_polygon``.

        A bounding-box broadphase skips the sets that cannot reach an obstacle.
        """
        out = np.zeros((len(points), len(self._obstacles)), dtype=bool)
        low, high = points.min(axis=1), points.max(axis=1)
        for m, o in enumerate(self._obstacles):
            near = np.flatnonzero(np.all((low <= o.high) & (high >= o.low), axis=1))
            if len(near) == 0:
                continue
            p, a = points[near], axes[near]
            out[near, m] = o.hull_hits(p, a)
        return out

    def pose_hits(self, poses: Array) -> NDArray[np.bool_]:
        """(N, M) whether the footprint at each pose (N, 3) meets each obstacle."""
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        return self.hull_hits(place(self.footprint, poses), _rotate(self._normals, poses[:, 2]))

    def translation_hits(self, start: Array, end: Array) -> NDArray[np.bool_]:
        """(N, M) exact: whether the footprint translating from ``start`` to ``end`` (N, 3) meets each obstacle.

        Only positions move; the heading of ``start`` is used throughout.
        """
        start = np.asarray(start, dtype=float).reshape(-1, 3)
        end = np.column_stack([np.asarray(end, dtype=float).reshape(-1, 3)[:, :2], start[:, 2]])
        points = np.concatenate([place(self.footprint, start), place(self.footprint, end)], axis=1)
        return self.hull_hits(points, pair_normals(points))

    def rotation_hulls(self, poses: Array, turns: Array, steps: int) -> Array:
        """Point sets (N, steps, 2k, 2) whose hulls cover the footprint turning by ``turns`` (N,) about each pose (N, 3)."""
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        turns = np.asarray(turns, dtype=float).reshape(-1)
        delta = turns / steps
        scale = 1.0 / np.cos(0.5 * delta)
        fractions = np.arange(steps + 1)
        angles = (poses[:, 2:3] + delta[:, None] * fractions[None]).reshape(-1)  # (N * (steps + 1),)
        scaled = _rotate(self.footprint, angles).reshape(len(poses), steps + 1, -1, 2) * scale[:, None, None, None]
        placed = scaled + poses[:, None, None, :2]
        return np.concatenate([placed[:, :-1], placed[:, 1:]], axis=2)

    def rotation_hits(self, poses: Array, turns: Array) -> NDArray[np.bool_]:
        """(N, M) conservative: whether the footprint turning in place by ``turns`` (N,) rad about poses (N, 3) meets each obstacle.

        Uses the same number of steps for the whole batch, enough for its largest turn.
        """
        turns = np.asarray(turns, dtype=float).reshape(-1)
        if len(turns) == 0:
            return np.zeros((0, self.obstacle_count), dtype=bool)
        steps = rotation_steps(float(np.abs(turns).max()), self.max_turn_step)
        points = self.rotation_hulls(poses, turns, steps)
        n = len(turns)
        flat = points.reshape(n * steps, *points.shape[2:])
        hits = self.hull_hits(flat, pair_normals(flat))
        return np.any(hits.reshape(n, steps, -1), axis=1)
