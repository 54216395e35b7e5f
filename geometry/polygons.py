"""Simple polygons, convex or not: validation, point in polygon, polygon-polygon collision.

A polygon is its vertex list around the perimeter, (k, 2), in either
orientation; its edges join vertex i to vertex i + 1 and the last vertex back
to the first. Polygons are *closed* sets: boundary points are inside, and
polygons that only touch collide.

Batches of polygons with different vertex counts are padded to a common
``K``: ``vertices`` (N, K, 2) with ``counts`` (N,), where only the first
``counts[n]`` rows of polygon n are used (the rest may hold anything finite).

Point in polygon is ray-casting parity (Shimrat 1962, "Algorithm 112:
position of point relative to polygon"; Haines 1994, "Point in polygon
strategies", Graphics Gems IV) with the half-open crossing rule: an edge
crosses the ray y = p_y, x > p_x only if exactly one endpoint has y > p_y.
A ray through a vertex then counts the two edges meeting there once or
twice as the polygon passes or only touches the ray, so the parity stays
right, and horizontal edges never count.

The public functions rescale each polygon (each pair, for collision) whose
largest used coordinate lies beyond 2**+-400 by an exact power of two, as
``segments`` does: the answers are the ones at unit scale, with no overflow
of cross products near 1e160 and no underflow near 1e-170.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.budget import Cost
from motionlab.geometry.segments import cross2, dot2, scale_exponent, segments_collide_kernel
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array, IntArray
from motionlab.geometry.validation import bounded_array, finite_array, finite_points

AREA_TOLERANCE = 1e-12
"""|area| below this times the squared bounding-box diagonal counts as zero area."""


def _scale_exponents(vertices: Array, counts: IntArray) -> NDArray[np.int32]:
    """Per padded polygon (N, K, 2), ``segments.scale_exponent`` of its largest used coordinate magnitude."""
    used = np.arange(vertices.shape[1]) < counts[:, None]
    magnitude = np.where(used, np.abs(vertices).max(axis=-1, initial=0.0), 0.0).max(axis=1, initial=0.0)
    return scale_exponent(magnitude)


def _unit_scaled(vertices: Array, exponents: NDArray[np.int32]) -> Array:
    """``vertices`` (N, K, 2) with polygon n divided by 2**exponents[n] (exact)."""
    return np.ldexp(vertices, -exponents[:, None, None])


def padded_edges(vertices: Array, counts: IntArray) -> tuple[Array, Array, NDArray[np.bool_]]:
    """Edge starts (..., K, 2), ends (..., K, 2) and a validity mask (..., K) of padded polygons."""
    k = vertices.shape[-2]
    index = np.arange(k)
    valid = index < counts[..., None]
    following = np.where(index + 1 < counts[..., None], index + 1, 0)
    ends = np.take_along_axis(vertices, following[..., None], axis=-2)
    return vertices, ends, valid


def _signed_areas(starts: Array, ends: Array, valid: NDArray[np.bool_]) -> Array:
    return 0.5 * np.sum(np.where(valid, cross2(starts, ends), 0.0), axis=-1)


PAIR_BLOCK = 1 << 18
"""Edge pairs tested at once per polygon (the pair tests take ~230 bytes each, so ~60 MB per block)."""

PAIR_TEST_S = 5e-7
"""Time of one edge-pair test of the simple-polygon check, seconds (measured ~0.45 us, rounded up)."""


def _edge_pair_blocks(k: int, batch: int = 1) -> Iterator[tuple[IntArray, IntArray]]:
    """Index pairs (i, j), i + 2 <= j < k, of the edges of a k-gon, in order, about ``PAIR_BLOCK / batch`` at a time.

    Generated block by block, so the O(k^2) pairs of a large polygon never sit in memory at once.
    """
    rows = max(1, PAIR_BLOCK // max(batch, 1) // max(k, 1))
    for start in range(0, max(k - 2, 0), rows):
        i_rows = np.arange(start, min(start + rows, k - 2))
        lengths = k - i_rows - 2
        i = np.repeat(i_rows, lengths)
        offsets = np.arange(len(i)) - np.repeat(np.cumsum(lengths) - lengths, lengths)
        yield i, i + 2 + offsets


def simple_polygon_cost(vertex_counts: Sequence[int], field: str, what: str = "polygons") -> Cost:
    """Cost of checking polygons with ``vertex_counts`` vertices for simplicity: O(k^2) edge pairs each.

    Memory is bounded by ``PAIR_BLOCK``; the work is what grows.
    """
    pairs = sum(k * max(k - 3, 0) / 2.0 for k in vertex_counts)
    largest = max(vertex_counts, default=0)
    return Cost(field, f"checking {what} of up to {largest:,} vertices ({pairs:,.0f} edge pairs)", 230.0 * PAIR_BLOCK, pairs * PAIR_TEST_S)


def _first_problem(vertices: Array, counts: IntArray) -> tuple[int, str] | None:
    """(polygon index, reason) of the first non-simple polygon in a padded batch, or None."""
    n, k = vertices.shape[:2]
    few = np.flatnonzero(counts < 3)
    if len(few):
        return int(few[0]), f"expected at least 3 vertices, got {int(counts[few[0]])}"
    starts, ends, valid = padded_edges(vertices, counts)
    repeated = np.argwhere(valid & np.all(starts == ends, axis=-1))
    if len(repeated):
        p, i = repeated[0]
        if int(i) == int(counts[p]) - 1:  # the ring closed by hand: the first vertex given again at the end
            return int(p), f"the last vertex repeats the first, {starts[p, i].tolist()}; expected each vertex once (rings close themselves)"
        return int(p), f"vertex {int(i)} repeats the next vertex {starts[p, i].tolist()} (zero-length edge)"
    last = counts[:, None] - 1
    first: tuple[int, int, int] | None = None  # (polygon, edge, edge) of the lowest polygon with a crossing
    for i, j in _edge_pair_blocks(k, n):
        pair_ok = valid[:, i] & valid[:, j] & ~((i == 0) & (j == last))
        hits = pair_ok & segments_collide_kernel(starts[:, i], ends[:, i], starts[:, j], ends[:, j])
        crossing = np.argwhere(hits)
        if len(crossing) and (first is None or crossing[0][0] < first[0]):
            p, q = crossing[0]
            first = (int(p), int(i[q]), int(j[q]))
            if first[0] == 0:
                break
    if first is not None:
        return first[0], f"not simple: edges {first[1]} and {first[2]} intersect"
    extent = np.ptp(np.where(valid[..., None], starts, starts[:, :1]), axis=1)
    scale = np.einsum("nk,nk->n", extent, extent)
    flat = np.flatnonzero(np.abs(_signed_areas(starts, ends, valid)) <= AREA_TOLERANCE * scale)
    if len(flat):
        return int(flat[0]), "vertices enclose zero area (all collinear)"
    _, following, _ = padded_edges(ends, counts)  # end of the next edge
    turn = cross2(ends - starts, following - ends)
    back = dot2(ends - starts, following - ends) < 0.0
    folded = np.argwhere(valid & (turn == 0.0) & back)
    if len(folded):
        p, e = folded[0]
        return int(p), f"not simple: edge {int(e)} folds back onto the next edge"
    return None


def _counter_clockwise(vertices: Array, counts: IntArray) -> Array:
    """Reverse the used rows of every clockwise polygon so all are counter-clockwise."""
    starts, ends, valid = padded_edges(vertices, counts)
    clockwise = _signed_areas(starts, ends, valid) < 0.0
    index = np.arange(vertices.shape[1])
    reversed_index = np.where(index < counts[:, None], counts[:, None] - 1 - index, index)
    order = np.where(clockwise[:, None], reversed_index, index)
    return np.take_along_axis(vertices, order[..., None], axis=1)


def validate_simple_polygons(vertices: Any, counts: Any = None, field: str = "polygons") -> tuple[Array, IntArray]:
    """Check a padded batch of simple polygons; return them counter-clockwise with their counts.

    Parameters
    ----------
    vertices
        (N, K, 2) finite coordinates.
    counts
        (N,) vertex counts, 3 <= counts[n] <= K; None means every polygon uses all K rows.
    field
        Name used in error messages, e.g. ``"vehicles"``.

    Returns
    -------
    (vertices, counts)
        A float copy with the used rows of clockwise polygons reversed, and
        the counts as int64.

    Raises
    ------
    InputError
        Naming ``field[n]`` for the first polygon with fewer than 3 vertices,
        a zero-length edge, two intersecting edges (self-intersection), zero
        area, or NaN/inf. Checking is O(N K^2).
    """
    array = finite_array(vertices, field, (None, None, 2))
    n, k = array.shape[:2]
    if counts is None:
        count_array = np.full(n, k, dtype=np.int64)
    else:
        count_array = np.asarray(counts)
        if count_array.shape != (n,) or not np.issubdtype(count_array.dtype, np.integer):
            raise InputError(f"{field} counts: expected {n} integers, got {counts!r}")
        if np.any(count_array > k):
            raise InputError(
                f"{field} counts: expected at most {k} vertices per polygon, got {count_array.max()}"
            )
        count_array = count_array.astype(np.int64)
    exponents = _scale_exponents(array, count_array)
    scaled = _unit_scaled(array, exponents)
    problem = _first_problem(scaled, count_array)
    if problem is not None:
        index, reason = problem
        raise InputError(f"{field}[{index}]: {reason}")
    return _unit_scaled(_counter_clockwise(scaled, count_array), -exponents), count_array  # back to the given scale, exactly


def validate_simple_polygon(vertices: Any, field: str = "polygon") -> Array:
    """Check that ``vertices`` (k, 2) form a simple polygon; return them counter-clockwise.

    Raises
    ------
    InputError
        Naming ``field``, if there are fewer than 3 vertices, a repeated
        consecutive vertex, two intersecting edges, zero area, or NaN/inf.
    """
    array = finite_array(vertices, field, (None, 2))
    try:
        checked, _ = validate_simple_polygons(array[None], None, field)
    except InputError as error:
        raise InputError(str(error).replace(f"{field}[0]", field, 1)) from None
    return checked[0]


def bounded_polygon(vertices: Any, field: str = "polygon") -> Array:
    """``validate_simple_polygon`` for vertices within +-``MAX_COORDINATE`` (workspace units).

    The collision kernels square and cross-multiply raw coordinates: beyond the bound those
    products overflow (a robot of 1e200 came back touching nothing).

    Raises
    ------
    InputError
        Naming ``field``, as ``validate_simple_polygon``, or for a coordinate beyond the bound.
    """
    return validate_simple_polygon(bounded_array(vertices, field, (None, 2)), field)


def points_in_padded_polygons(points: Array, vertices: Array, counts: IntArray) -> NDArray[np.bool_]:
    """Closed point-in-polygon for broadcast points (..., 2) and padded polygons (..., K, 2), no checks.

    Ray-casting parity with the half-open rule (module docstring), OR a
    boundary test, so boundary points count as inside. Exact when the cross
    products are exactly representable (e.g. small integer coordinates).
    """
    starts, ends, valid = padded_edges(vertices, counts)
    p = points[..., None, :]
    side = cross2(ends - starts, p - starts)  # > 0: p left of the edge
    above_start, above_end = starts[..., 1] > p[..., 1], ends[..., 1] > p[..., 1]
    rising = ends[..., 1] > starts[..., 1]
    crosses = valid & (above_start != above_end) & np.where(rising, side > 0.0, side < 0.0)
    low, high = np.minimum(starts, ends), np.maximum(starts, ends)
    on_edge = valid & (side == 0.0) & np.all((low <= p) & (p <= high), axis=-1)
    return (np.count_nonzero(crosses, axis=-1) % 2 == 1) | np.any(on_edge, axis=-1)


def point_in_polygon(points: Any, vertices: Any) -> NDArray[np.bool_]:
    """Whether each point lies in the closed simple polygon ``vertices``.

    Parameters
    ----------
    points
        (2,) or (M, 2) finite coordinates.
    vertices
        (k, 2) simple polygon, convex or not, either orientation.

    Returns
    -------
    ndarray of bool
        Shape ``points.shape[:-1]``. Points on the boundary count as inside;
        rays through vertices are handled by the half-open crossing rule.

    Raises
    ------
    InputError
        If the points are malformed or the polygon is not simple.
    """
    polygon = validate_simple_polygon(vertices, "vertices")
    point_array = finite_points(points, "points", 2)
    if point_array.ndim > 2:
        raise InputError(f"points: expected shape (2,) or (M, 2), got {point_array.shape}")
    return points_in_padded_polygons(point_array, polygon, np.asarray(len(polygon)))


@dataclass(frozen=True)
class PolygonCollision:
    """Result of ``polygons_collide``.

    Attributes
    ----------
    collides
        Whether the closed polygons share a point.
    segment_tests
        Edge-pair tests made: always m * n (one vectorized pass).
    containment_tests
        Point-in-polygon tests made: 0 when an edge pair intersects, else 1 or 2.
    """

    collides: bool
    segment_tests: int
    containment_tests: int


def polygons_collide(p: Any, q: Any, *, check_input: bool = True) -> PolygonCollision:
    """Whether two simple polygons (convex or not) collide, and how many tests it took.

    Two closed simple polygons intersect iff some edge of P meets some edge
    of Q, or one lies entirely inside the other. So: test all m * n edge
    pairs (``segments_collide``); if none meet, test one vertex of P in Q and,
    if that fails, one vertex of Q in P (ray-casting parity). The work is
    bounded by **m * n segment tests plus at most 2 containment tests**
    (each containment test is O(m) or O(n)).

    Parameters
    ----------
    p
        (m, 2) vertices of P around its perimeter.
    q
        (n, 2) vertices of Q around its perimeter.
    check_input
        Validate both polygons first (O(m^2 + n^2)); pass False for polygons
        already validated as simple, float arrays.

    Raises
    ------
    InputError
        If either polygon is not a finite simple polygon.
    """
    p_array = validate_simple_polygon(p, "p") if check_input else p
    q_array = validate_simple_polygon(q, "q") if check_input else q
    m, n = len(p_array), len(q_array)
    exponent = np.maximum(_scale_exponents(p_array[None], np.array([m])), _scale_exponents(q_array[None], np.array([n])))
    p_array, q_array = _unit_scaled(p_array[None], exponent)[0], _unit_scaled(q_array[None], exponent)[0]
    p_starts, p_ends = p_array[:, None], np.roll(p_array, -1, axis=0)[:, None]
    q_starts, q_ends = q_array[None], np.roll(q_array, -1, axis=0)[None]
    rows = max(1, PAIR_BLOCK // n)  # edge pairs in blocks, so two large polygons never need m * n at once
    for r in range(0, m, rows):
        if np.any(segments_collide_kernel(p_starts[r : r + rows], p_ends[r : r + rows], q_starts, q_ends)):
            return PolygonCollision(True, m * n, 0)
    if points_in_padded_polygons(p_array[0], q_array, np.asarray(n)):
        return PolygonCollision(True, m * n, 1)
    return PolygonCollision(bool(points_in_padded_polygons(q_array[0], p_array, np.asarray(m))), m * n, 2)


def padded_polygons_collide(p: Array, p_counts: IntArray, q: Array, q_counts: IntArray) -> NDArray[np.bool_]:
    """Pairwise collision of padded polygon batches (N, K, 2) and (N, L, 2), no input checks.

    The kernel behind ``polygons_collide_batch`` for polygons already known
    simple (for example rigid motions of validated shapes).
    """
    p_starts, p_ends, p_valid = padded_edges(p, p_counts)
    q_starts, q_ends, q_valid = padded_edges(q, q_counts)
    edge_hits = segments_collide_kernel(
        p_starts[:, :, None], p_ends[:, :, None], q_starts[:, None], q_ends[:, None]
    )
    edge_hits &= p_valid[:, :, None] & q_valid[:, None]
    p_in_q = points_in_padded_polygons(p[:, 0], q, q_counts)
    q_in_p = points_in_padded_polygons(q[:, 0], p, p_counts)
    return np.any(edge_hits, axis=(1, 2)) | p_in_q | q_in_p


def polygons_collide_batch(
    p: Any, q: Any, p_counts: Any = None, q_counts: Any = None, *, check_input: bool = True
) -> NDArray[np.bool_]:
    """Whether polygon ``p[n]`` collides with ``q[n]``, for N pairs at once.

    Same test as ``polygons_collide`` (m * n edge pairs plus containment),
    vectorized over the batch; polygons are padded (module docstring).

    Parameters
    ----------
    p, q
        (N, K, 2) and (N, L, 2) padded vertex arrays.
    p_counts, q_counts
        (N,) vertex counts; None means all rows are used.
    check_input
        Validate that every polygon is finite and simple (O(N K^2)). Pass
        False only for polygons already validated, such as rigid motions of
        checked shapes.

    Returns
    -------
    ndarray of bool, shape (N,)

    Raises
    ------
    InputError
        If ``check_input`` and a polygon is malformed, or the batch sizes differ.
    """
    if check_input:
        p_array, p_count_array = validate_simple_polygons(p, p_counts, "p")
        q_array, q_count_array = validate_simple_polygons(q, q_counts, "q")
    else:
        p_array, q_array = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
        p_count_array = np.full(len(p_array), p_array.shape[1]) if p_counts is None else np.asarray(p_counts)
        q_count_array = np.full(len(q_array), q_array.shape[1]) if q_counts is None else np.asarray(q_counts)
    if len(p_array) != len(q_array):
        raise InputError(f"p, q: expected the same number of polygons, got {len(p_array)} and {len(q_array)}")
    exponent = np.maximum(_scale_exponents(p_array, p_count_array), _scale_exponents(q_array, q_count_array))
    return padded_polygons_collide(_unit_scaled(p_array, exponent), p_count_array, _unit_scaled(q_array, exponent), q_count_array)
