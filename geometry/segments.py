"""Line-line intersection and closed segment-segment collision in the plane.

Both lines are written parametrically, ``x = a + u (b - a) = c + v (d - c)``.
Crossing the equation with ``s = d - c`` and with ``r = b - a`` gives

    u = ((c - a) x s) / (r x s),        v = ((c - a) x r) / (r x s),

where ``p x q = p_x q_y - p_y q_x`` is the planar cross product. When
``r x s = 0`` the lines are parallel; they are coincident when, in addition,
``(c - a) x r = 0`` (c lies on line 1).

Segments ``[a, b]`` and ``[c, d]`` collide when the lines cross with both
``u`` and ``v`` in the closed interval [0, 1]. The plain ``u, v`` test has no
answer for collinear segments (``r x s = 0``), so that case is handled
separately: the segments collide when the parameter intervals of ``c`` and
``d`` along ``[a, b]`` overlap [0, 1]. Segments are *closed*: touching at an
endpoint, an endpoint lying on the other segment, and collinear segments
sharing only an endpoint all count as a collision.

The collision test multiplies through by ``|r x s|`` instead of dividing, so
it decides with the signs of exact cross products whenever those are exactly
representable in float64 (for instance integer coordinates below 2**26).
Lengths are in any consistent unit: the public functions divide a pair's
four points whose largest coordinate lies beyond 2**+-400 by the power of two
nearest it (exact in binary), so cross products neither overflow
(coordinates near 1e160) nor underflow (near 1e-170), and the answer is the
one at unit scale.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.errors import InputError

from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_array, finite_points

PARALLEL_TOLERANCE = 1e-12
"""|sin| of the angle between two lines below which ``line_intersection`` calls them parallel."""
DIRECTION_FLOOR = 1e-12
"""Least distance between the two points of a line in ``line_intersection``, relative to the largest coordinate
magnitude: closer, rounding (about 1e-16 of it) decides the direction, and a line's parameter could overflow
(c and d 2e-313 apart gave v = inf)."""


def cross2(p: Array, q: Array) -> Array:
    """Planar cross product ``p_x q_y - p_y q_x`` of (..., 2) arrays, broadcast."""
    return p[..., 0] * q[..., 1] - p[..., 1] * q[..., 0]


def dot2(p: Array, q: Array) -> Array:
    """Planar dot product of (..., 2) arrays, broadcast."""
    return p[..., 0] * q[..., 0] + p[..., 1] * q[..., 1]


@dataclass(frozen=True)
class LineIntersection:
    """Where two lines meet.

    Attributes
    ----------
    kind
        ``"point"`` (one intersection), ``"parallel"`` (no intersection) or
        ``"coincident"`` (the same line: every point is shared).
    point
        The intersection point, shape (2,), or None unless ``kind == "point"``.
    u, v
        Line parameters of the point, ``point = a + u (b - a) = c + v (d - c)``;
        None unless ``kind == "point"``.
    """

    kind: Literal["point", "parallel", "coincident"]
    point: Array | None
    u: float | None
    v: float | None


SAFE_EXPONENTS = 400
"""Coordinates whose largest magnitude is within 2**+-SAFE_EXPONENTS are used as given; products of their
differences neither overflow nor reach the subnormal range that a rescaling could lose."""


def scale_exponent(magnitude: Array) -> NDArray[np.int32]:
    """e such that ``magnitude / 2**e`` lies in [0.5, 1) where it lies outside 2**+-``SAFE_EXPONENTS``, else 0."""
    _, exponent = np.frexp(magnitude)
    return np.where(np.abs(exponent) > SAFE_EXPONENTS, exponent, 0).astype(np.int32)


def _unit_scaled(*points: Array) -> tuple[list[Array], NDArray[np.int32]]:
    """The (..., 2) points, broadcast, each pair's four divided by 2**e (``scale_exponent`` of their largest
    coordinate magnitude, exact in binary), and e (...)."""
    stacked = np.broadcast_arrays(*points)
    exponent = scale_exponent(np.max([np.abs(p).max(axis=-1) for p in stacked], axis=0))
    return [np.ldexp(p, -exponent[..., None]) for p in stacked], exponent


def _point(value: Any, field: str) -> Array:
    return finite_array(value, field, (2,))


def line_intersection(a: Any, b: Any, c: Any, d: Any) -> LineIntersection:
    """Intersect the line through ``a, b`` with the line through ``c, d``.

    Parameters
    ----------
    a, b
        Two distinct points (2,) on line 1.
    c, d
        Two distinct points (2,) on line 2.

    Returns
    -------
    LineIntersection
        ``kind == "point"`` with the point and its parameters ``u``, ``v``;
        ``"parallel"`` when the lines never meet; ``"coincident"`` when they are
        the same line. Lines whose angle has ``|sin| <= PARALLEL_TOLERANCE``
        count as parallel, and as coincident when ``c`` is within
        ``PARALLEL_TOLERANCE`` times the points' spread of line 1.

    Raises
    ------
    InputError
        If a point is not a finite (2,) array, or ``a == b`` or ``c == d``, or the two points of a line are
        closer than ``DIRECTION_FLOOR`` of the largest coordinate's magnitude.
    """
    given = [_point(p, name) for p, name in ((a, "a"), (b, "b"), (c, "c"), (d, "d"))]
    (a, b, c, d), exponent = _unit_scaled(*given)
    r, s, w = b - a, d - c, c - a
    if not np.any(r):
        raise InputError(f"b: expected a point different from a to define line 1, got a = b = {given[0].tolist()}")
    if not np.any(s):
        raise InputError(f"d: expected a point different from c to define line 2, got c = d = {given[2].tolist()}")
    norm_r, norm_s = float(np.hypot(*r)), float(np.hypot(*s))
    magnitude = float(np.abs(np.array([a, b, c, d])).max())
    for norm, (first, second), line in ((norm_r, "ab", 1), (norm_s, "cd", 2)):
        if norm < DIRECTION_FLOOR * magnitude:
            raise InputError(
                f"{second}: expected a point farther from {first} to define line {line}: they are {norm / magnitude:.3g} of"
                f" the largest coordinate apart, below {DIRECTION_FLOOR:g}, so rounding decides the line's direction"
            )
    denom = float(cross2(r, s))
    if abs(denom) <= PARALLEL_TOLERANCE * norm_r * norm_s:
        offset = abs(float(cross2(w, r))) / norm_r  # distance from c to line 1
        spread = norm_r + float(np.hypot(*w))
        kind: Literal["parallel", "coincident"] = "coincident" if offset <= PARALLEL_TOLERANCE * spread else "parallel"
        return LineIntersection(kind, None, None, None)
    u = float(cross2(w, s)) / denom
    v = float(cross2(w, r)) / denom
    return LineIntersection("point", np.ldexp(a + u * r, exponent), u, v)


def segments_collide_kernel(a: Array, b: Array, c: Array, d: Array) -> NDArray[np.bool_]:
    """Closed-segment collision of (..., 2) float arrays, broadcast, with no input checks.

    The fast path behind ``segments_collide_batch`` for callers whose
    segments are already known finite and of non-zero length.
    """
    r, s, w = b - a, d - c, c - a
    denom = cross2(r, s)
    num_u = cross2(w, s)  # u * denom
    num_v = cross2(w, r)  # v * denom
    sign = np.sign(denom)
    scaled_u, scaled_v, size = num_u * sign, num_v * sign, np.abs(denom)
    crossing = (denom != 0.0) & (scaled_u >= 0.0) & (scaled_u <= size) & (scaled_v >= 0.0) & (scaled_v <= size)
    along_c, along_d = dot2(w, r), dot2(d - a, r)  # parameters of c and d along [a, b], times |r|^2
    overlapping = (
        (denom == 0.0)
        & (num_v == 0.0)
        & (np.maximum(along_c, along_d) >= 0.0)
        & (np.minimum(along_c, along_d) <= dot2(r, r))
    )
    return crossing | overlapping


def segments_collide_batch(a: Any, b: Any, c: Any, d: Any) -> NDArray[np.bool_]:
    """Whether closed segments ``[a, b]`` and ``[c, d]`` collide, for broadcast (..., 2) arrays.

    Parameters
    ----------
    a, b
        Endpoints of the first segments, (..., 2).
    c, d
        Endpoints of the second segments, (..., 2); all four broadcast together.

    Returns
    -------
    ndarray of bool
        The broadcast shape without the last axis. Touching endpoints and
        collinear overlap count as a collision (see the module docstring).

    Raises
    ------
    InputError
        If an input is not a finite (..., 2) array, the shapes do not
        broadcast, or a segment has zero length.
    """
    a, b = finite_points(a, "a", 2), finite_points(b, "b", 2)
    c, d = finite_points(c, "c", 2), finite_points(d, "d", 2)
    try:
        a, b, c, d = np.broadcast_arrays(a, b, c, d)
    except ValueError:
        raise InputError(
            f"a, b, c, d: shapes {a.shape}, {b.shape}, {c.shape}, {d.shape} do not broadcast together"
        ) from None
    for start, end, (first, second) in ((a, b, "ab"), (c, d, "cd")):
        degenerate = np.all(start == end, axis=-1)
        if np.any(degenerate):
            index = tuple(int(i) for i in np.argwhere(degenerate)[0])
            where = "".join(f"[{i}]" for i in index)
            raise InputError(
                f"{second}{where}: expected an endpoint different from {first}{where} (a segment of non-zero length), "
                f"got {first}{where} = {second}{where} = {start[index].tolist()}"
            )
    scaled, _ = _unit_scaled(a, b, c, d)
    return segments_collide_kernel(*scaled)


def segments_collide(a: Any, b: Any, c: Any, d: Any) -> bool:
    """Whether the closed segments ``[a, b]`` and ``[c, d]`` share a point.

    Decided from the line parameters ``u, v`` in [0, 1], plus the collinear
    case that the ``u, v`` test misses (overlapping intervals on the common
    line). Touching endpoints and collinear overlap count as a collision.

    Parameters
    ----------
    a, b, c, d
        Finite points (2,); ``a != b`` and ``c != d``.

    Raises
    ------
    InputError
        If a point is malformed or a segment has zero length.
    """
    points = [_point(p, name) for p, name in ((a, "a"), (b, "b"), (c, "c"), (d, "d"))]
    return bool(segments_collide_batch(*points))
