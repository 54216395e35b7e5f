"""Minkowski sums for translating robots: C-obstacles in the plane.

A robot ``A`` that translates (reference point at the origin of its own
frame) collides with an obstacle ``O`` at position ``q`` iff ``(A + q)``
meets ``O``, i.e. iff ``q`` lies in the C-obstacle ``O ⊕ (−A)`` (Lozano-Pérez,
"Spatial planning: a configuration space approach", IEEE Trans. Computers,
1983).

* For a disk of radius ``R`` centred on its reference point, ``−A = A`` and
  ``O ⊕ A`` is the polygon grown by ``R``: its edges pushed out by ``R`` and
  joined by circular arcs of radius ``R`` at the convex corners. A point lies
  in it iff its distance to the (closed, filled) polygon is at most ``R``, which
  holds for any simple polygon, convex or not. ``DiskMinkowskiSum`` is that
  exact shape.
* For a convex polygon robot and a convex polygon obstacle the sum is the
  convex polygon whose edges are both polygons' edges merged by angle, built in
  O(m + n) by ``convex_minkowski_sum`` (de Berg et al., *Computational
  Geometry*, 3rd ed., 2008, Sec. 13.3).

Lengths are in workspace units, angles in radians.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.budget import Cost
from motionlab.geometry.disk_kernels import point_segment_distance
from motionlab.geometry.polygons import bounded_polygon, points_in_padded_polygons
from motionlab.geometry.segments import cross2
from motionlab.geometry.shapes import ConvexPolygon, bounding_diagonal, meaningful_polygon, squared_size
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import bounded_array, bounded_float, meaningful_length, positive_float, require_type, rounded_up

MAX_BOUNDARY_SAMPLES = 1_000_000
"""Most samples ``DiskMinkowskiSum.boundary`` draws (a finer spacing is refused)."""

FLAT_TURN = 1e-14
"""A vertex of a convex sum whose turn (cross product of its two edges) is at most this times the
sum's squared size (``squared_size``) is dropped as collinear: ten times the tolerance below which
``ConvexPolygon`` rejects a vertex, so every sum is a valid ``ConvexPolygon``."""


def polygon_distance(points: Array, vertices: Array) -> Array:
    """Distance from each point to a filled simple polygon (0 inside), vectorized.

    Parameters
    ----------
    points
        (k, 2) query points.
    vertices
        (n, 2) vertices of a simple polygon, either orientation (not re-validated).

    Returns
    -------
    ndarray
        (k,) distances in workspace units; 0 for points inside or on the boundary.
    """
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    start, end = vertices, np.roll(vertices, -1, axis=0)
    count = np.asarray(len(vertices))
    rows = max(1, DISTANCE_BLOCK // max(len(vertices), 1))  # point-edge pairs in blocks: memory stays bounded
    distances = [
        np.where(
            points_in_padded_polygons(p[r : r + rows], vertices, count),
            0.0,
            point_segment_distance(p[r : r + rows, None, :], start[None], end[None]).min(axis=1),
        )
        for r in range(0, len(p), rows)
    ]
    return np.concatenate(distances) if distances else np.zeros(0)


DISTANCE_BLOCK = 1 << 18
"""Point-edge pairs ``polygon_distance`` evaluates at once, so its memory does not grow with points x edges."""

DISTANCE_BLOCK_BYTES = 200.0 * DISTANCE_BLOCK
"""Peak memory of one block of ``polygon_distance``, bytes (tracemalloc: 20 MiB in all for a
5,000-vertex boundary, i.e. under 80 bytes per pair; rounded up)."""

DISTANCE_PAIR_S = 3e-7
"""Time per point-edge pair of ``polygon_distance``, seconds (measured ~150 ns at 5,000 edges and
~290 ns at 500, where per-block overhead counts; rounded up)."""


class _EdgeGeometry(NamedTuple):
    """A polygon's (n, 2) edge vectors, (n,) lengths, (n, 2) outward unit normals, and at each vertex the
    (n,) angle of the incoming edge's normal and the (n,) signed turn (rad) to the outgoing one's."""

    edges: Array
    lengths: Array
    normals: Array
    incoming: Array
    turns: Array


def _edge_geometry(vertices: Array) -> _EdgeGeometry:
    v = np.asarray(vertices, dtype=float)
    edges = np.roll(v, -1, axis=0) - v
    lengths = np.linalg.norm(edges, axis=1)
    normals = np.column_stack([edges[:, 1], -edges[:, 0]]) / np.where(lengths > 0.0, lengths, 1.0)[:, None]
    incoming = np.arctan2(np.roll(normals, 1, axis=0)[:, 1], np.roll(normals, 1, axis=0)[:, 0])
    turns = np.remainder(np.arctan2(normals[:, 1], normals[:, 0]) - incoming + math.pi, math.tau) - math.pi
    return _EdgeGeometry(edges, lengths, normals, incoming, turns)


def _sample_counts(geometry: _EdgeGeometry, radius: float, spacing: float) -> tuple[Array, Array]:
    """(n,) samples on each vertex's arc and (n,) on each edge of the boundary drawn every ``spacing``."""
    arc_counts = np.maximum(2, np.ceil(np.abs(geometry.turns) * radius / spacing) + 1)
    edge_counts = np.maximum(2, np.ceil(geometry.lengths / spacing) + 1)
    return arc_counts, edge_counts


def boundary_sample_count(vertices: Array, radius: float, spacing: float) -> float:
    """Samples ``DiskMinkowskiSum.boundary(spacing)`` draws on the polygon ``vertices`` grown by ``radius``."""
    arc_counts, edge_counts = _sample_counts(_edge_geometry(vertices), radius, spacing)
    return float(arc_counts.sum() + edge_counts.sum())


def smallest_drawable_radius(vertices: Array, fraction: float) -> float:
    """Smallest radius R whose ``boundary(fraction * R)`` on the polygon ``vertices`` stays within ``MAX_BOUNDARY_SAMPLES``.

    The arcs take the same samples at any R (their spacing shrinks with R);
    an edge of length l takes at most l / (fraction R) + 2. So any R at
    least perimeter / (fraction (MAX_BOUNDARY_SAMPLES - arcs - 2 n)) fits;
    inf if the arcs alone exceed the cap.
    """
    geometry = _edge_geometry(vertices)
    arc_counts, _ = _sample_counts(geometry, 1.0, fraction)  # the same at any radius
    room = MAX_BOUNDARY_SAMPLES - float(arc_counts.sum()) - 2.0 * len(geometry.lengths)
    return float(geometry.lengths.sum()) / (fraction * room) if room > 0.0 else math.inf


def disk_radius(value: object, vertices: Array, field: str, fraction: float) -> float:
    """``value`` as the radius of a disk grown around the polygon ``vertices``, drawn at a spacing of ``fraction`` of it.

    Raises
    ------
    InputError
        Naming ``field`` and the smallest accepted radius, if ``value`` is not
        a finite positive number within ``MAX_COORDINATE``, is below
        ``MIN_RELATIVE_SIZE`` of the polygon's diagonal, or is too small for
        its boundary to be drawn within ``MAX_BOUNDARY_SAMPLES`` samples.
    """
    radius = bounded_float(positive_float(value, field), field)
    smallest = rounded_up(smallest_drawable_radius(vertices, fraction))
    if radius < smallest:
        raise InputError(
            f"{field}: expected a radius of at least {smallest:g} for this polygon (its boundary, drawn every "
            f"{fraction:g} radius, would need more than {MAX_BOUNDARY_SAMPLES:,} samples), got {radius:.3g}"
        )
    diagonal = math.sqrt(squared_size(np.asarray(vertices, dtype=float)))
    return meaningful_length(radius, field, diagonal, "the polygon's diagonal", "a radius")


def disk_boundary_cost(vertices: Array, radius: float, spacings: Sequence[float], queries: int, field: str) -> Cost:
    """Estimated cost of ``DiskMinkowskiSum(vertices, radius).boundary(s)`` for each of ``spacings`` and of
    ``queries`` distance queries: every boundary sample and query against every edge, in blocks of
    ``DISTANCE_BLOCK`` pairs."""
    n = len(vertices)
    drawn = sum(min(boundary_sample_count(vertices, radius, s), float(MAX_BOUNDARY_SAMPLES)) for s in spacings)
    samples = drawn + max(queries, 0)
    pairs = samples * n
    return Cost(
        field,
        f"a polygon of {n:,} vertices ({samples:,.0f} boundary samples and queries x {n:,} edges)",
        DISTANCE_BLOCK_BYTES + samples * 64.0,
        pairs * DISTANCE_PAIR_S,
    )


def _signed_area(vertices: Array) -> float:
    x, y = vertices[:, 0], vertices[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


@dataclass(frozen=True, eq=False)
class DiskMinkowskiSum:
    """The polygon ``vertices`` grown by ``radius``: the C-obstacle of a translating disk.

    Exact for any simple polygon, convex or not (a narrow notch narrower than
    ``2 radius`` simply fills in). Membership is the closed test
    ``distance(point, polygon) <= radius``.

    Parameters
    ----------
    vertices
        (n, 2) simple polygon, n >= 3, either orientation, coordinates within +-``MAX_COORDINATE`` and a
        bounding-box diagonal of at least ``MIN_SIZE``, workspace units; stored counter-clockwise.
    radius
        Disk radius R, workspace units: at most ``MAX_COORDINATE`` and at least ``MIN_RELATIVE_SIZE`` of
        the polygon's diagonal (``meaningful_length``).

    Beyond those scales the squares in ``polygon_distance`` overflow or underflow (a polygon of
    1e160 answered NaN, one of 1e-200 counted outside points as inside).

    Raises
    ------
    InputError
        Naming ``vertices`` for a degenerate polygon (fewer than 3 vertices, zero area,
        self-intersecting), NaN/inf or a size out of range, or ``radius`` for a radius out of range.
    """

    vertices: Array
    radius: float

    def __post_init__(self) -> None:
        v = bounded_polygon(self.vertices, "vertices")
        diagonal = meaningful_polygon(v, "vertices")
        if _signed_area(v) < 0.0:
            v = v[::-1].copy()
        v.setflags(write=False)
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "radius", meaningful_length(self.radius, "radius", diagonal, "the polygon's diagonal", "a radius"))

    def distance(self, points: Array) -> Array:
        """(k,) distance from each (k, 2) point (within +-``MAX_COORDINATE``) to the polygon (0 inside), workspace units.

        Raises
        ------
        InputError
            Naming ``points`` if they are not (k, 2) finite numbers within the bound.
        """
        return polygon_distance(bounded_array(points, "points", (None, 2)), self.vertices)

    def contains(self, points: Array) -> NDArray[np.bool_]:
        """(k,) whether each (k, 2) point (within +-``MAX_COORDINATE``) lies in the grown polygon (closed set)."""
        return self.distance(points) <= self.radius

    def boundary(self, spacing: float) -> list[Array]:
        """Sample the boundary for drawing: a list of (k, 2) polylines.

        The raw offset curve (each edge pushed out by R, an arc of radius R
        around each vertex from one edge normal to the next) is sampled every
        ``spacing`` units; samples closer than R to the polygon (the loops the
        offset curve makes at reflex corners and in narrow notches) are dropped,
        which splits the curve into the pieces of the true boundary. A convex
        polygon gives one closed polyline.

        Parameters
        ----------
        spacing
            Target distance between samples, workspace units (> 0).

        Raises
        ------
        InputError
            Naming ``spacing`` if it is not positive, or so small that the
            boundary would need more than ``MAX_BOUNDARY_SAMPLES`` samples.
        """
        step = positive_float(spacing, "spacing")
        v, r = self.vertices, self.radius
        geometry = _edge_geometry(v)
        arc_counts, edge_counts = _sample_counts(geometry, r, step)
        total = float(arc_counts.sum() + edge_counts.sum())
        if total > MAX_BOUNDARY_SAMPLES:
            raise InputError(
                f"spacing: {step:g} would need {total:.3g} boundary samples, more than {MAX_BOUNDARY_SAMPLES:,}; "
                f"use a spacing of at least {step * total / MAX_BOUNDARY_SAMPLES:.3g}"
            )
        pieces: list[Array] = []
        for i in range(len(v)):
            angles = geometry.incoming[i] + np.linspace(0.0, geometry.turns[i], int(arc_counts[i]))
            pieces.append(v[i] + r * np.column_stack([np.cos(angles), np.sin(angles)]))
            u = np.linspace(0.0, 1.0, int(edge_counts[i]))
            pieces.append(v[i] + r * geometry.normals[i] + u[:, None] * geometry.edges[i])
        curve = np.vstack(pieces + [pieces[0][:1]])
        keep = polygon_distance(curve, v) >= r * (1.0 - 1e-9)
        breaks = np.flatnonzero(np.diff(keep.astype(np.int8)))
        runs = np.split(np.arange(len(curve)), breaks + 1)
        if len(runs) > 1 and keep[0] and keep[-1]:  # the curve is closed: join the run across its start
            runs = [np.concatenate([runs[-1], runs[0][1:]])] + runs[1:-1]
        return [curve[run] for run in runs if keep[run[0]] and len(run) > 1]


def _require_comparable_sizes(a: Array, b: Array, fields: tuple[str, str]) -> None:
    """Refuse two polygons whose sizes differ too much for one float64 sum to hold both.

    The sum's vertices a[i] + b[j] carry about 16 digits at the larger polygon's size, so the
    smaller's shape is lost in rounding once it is below ``MIN_RELATIVE_SIZE`` of that size (a
    1e-8 square on a 1e6 triangle came out not convex).

    Raises
    ------
    InputError
        Naming the smaller polygon's field, the smallest accepted diagonal and the larger's field.
    """
    sizes = (bounding_diagonal(a), bounding_diagonal(b))
    small = 0 if sizes[0] <= sizes[1] else 1
    meaningful_polygon((a, b)[small], fields[small], sizes[1 - small], f"{fields[1 - small]}'s bounding-box diagonal")


def _bottom_index(vertices: Array) -> int:
    order = np.lexsort((vertices[:, 0], vertices[:, 1]))
    return int(order[0])


def _merge_by_angle(a: Array, b: Array) -> Array:
    """The vertices a[i] + b[j] met while walking both counter-clockwise rings by edge angle, (m + n, 2).

    Both rings start at their lowest (then leftmost) vertex, so every edge
    angle lies in [0, 2 pi) and the two edges compared always differ by less
    than pi: the sign of their cross product says which comes first. Equal
    angles take ``a``'s edge first; the collinear vertex that leaves is
    dropped by ``_without_flat_vertices``.
    """
    m, n = len(a), len(b)
    ea, eb = np.roll(a, -1, axis=0) - a, np.roll(b, -1, axis=0) - b
    ring = np.empty((m + n, 2))
    i = j = 0
    for k in range(m + n):
        ring[k] = a[i % m] + b[j % n]
        if j == n or (i < m and float(cross2(ea[i], eb[j])) >= 0.0):
            i += 1
        else:
            j += 1
    return ring


def _without_flat_vertices(ring: Array) -> Array:
    """``ring`` without the vertices where it turns by at most ``FLAT_TURN`` x its squared size (repeated until none)."""
    while True:
        turns = cross2(ring - np.roll(ring, 1, axis=0), np.roll(ring, -1, axis=0) - ring)
        flat = turns <= FLAT_TURN * squared_size(ring)
        if not flat.any() or flat.all():  # all flat: no area, which ConvexPolygon reports
            return ring
        ring = ring[~flat]


def convex_minkowski_sum(p: ConvexPolygon, q: ConvexPolygon) -> ConvexPolygon:
    """The Minkowski sum of two convex polygons by merging their edges by angle, O(m + n).

    Walking both vertex rings and always taking the edge of smaller angle
    traces the sum's boundary counter-clockwise (``_merge_by_angle``); each
    vertex is computed as a[i] + b[j], not accumulated. Vertices where the sum
    turns by at most ``FLAT_TURN`` of its squared size are dropped: those of
    parallel edges, and any that ``ConvexPolygon`` would reject as collinear.
    Every test is relative to the polygons' own size, so the result is the
    same shape at any scale (checked from 1e-6 to 1e6).

    Parameters
    ----------
    p, q
        Convex polygons; their world-frame vertices are summed. The smaller's bounding-box diagonal
        must be at least ``MIN_RELATIVE_SIZE`` of the larger's (``_require_comparable_sizes``).

    Returns
    -------
    ConvexPolygon
        The sum, at most m + n vertices, with world-frame vertices (identity pose).

    Raises
    ------
    InputError
        Naming ``p`` or ``q`` if it is not a ``ConvexPolygon`` or too small next to the other.
    """
    require_type(p, ConvexPolygon, "p", "a ConvexPolygon")
    require_type(q, ConvexPolygon, "q", "a ConvexPolygon")
    a, b = p.vertices(), q.vertices()
    _require_comparable_sizes(a, b, ("p", "q"))
    a = np.roll(a, -_bottom_index(a), axis=0)
    b = np.roll(b, -_bottom_index(b), axis=0)
    return ConvexPolygon(_without_flat_vertices(_merge_by_angle(a, b)))


def translating_cobstacle(obstacle: ConvexPolygon, robot: ConvexPolygon) -> ConvexPolygon:
    """C-obstacle ``O ⊕ (−A)`` of a translating convex robot against a convex obstacle, O(m + n).

    Parameters
    ----------
    obstacle
        Convex obstacle ``O`` (world frame).
    robot
        Convex robot ``A``; its ``local_vertices`` are taken relative to its
        reference point (its pose is ignored: the pose is what we solve for).

    Returns
    -------
    ConvexPolygon
        The set of reference-point positions at which ``A`` touches or
        overlaps ``O`` (closed set), world frame.

    Raises
    ------
    InputError
        Naming ``obstacle`` or ``robot`` if it is not a ``ConvexPolygon`` or too small next to the
        other (as ``convex_minkowski_sum``).
    """
    require_type(obstacle, ConvexPolygon, "obstacle", "a ConvexPolygon")
    require_type(robot, ConvexPolygon, "robot", "a ConvexPolygon")
    _require_comparable_sizes(obstacle.vertices(), robot.local_vertices, ("obstacle", "robot"))
    return convex_minkowski_sum(obstacle, ConvexPolygon(-robot.local_vertices))
