"""Vectorized oriented-box (OBB) kernels: separating-axis overlap, point distance and box distance.

A box is a row ``(cx, cy, half_x, half_y, angle)``: centre, half-extents along
its own axes, and heading in radians counter-clockwise from the world x axis.
Every function broadcasts over leading dimensions, so one call tests many box
pairs (for example every grid configuration against every obstacle).

Two convex polygons are disjoint exactly when some edge normal of one of them
separates their projections (the separating-axis theorem, Gottschalk, Lin &
Manocha 1996, "OBBTree: a hierarchical structure for rapid interference
detection", SIGGRAPH). Two planar boxes have four candidate axes. Boxes are
closed sets: touching boxes overlap. The distance between two disjoint convex
polygons is attained at a vertex of one of them, so the distance between
boxes is the least of their eight corner-to-box distances.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.shapes import OrientedBox, Pose2
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array
from motionlab.geometry.validation import finite_points

BOX_FIELDS = ("cx", "cy", "half_x", "half_y", "angle")
"""Column meaning of a box row."""


def as_boxes(boxes: Array | Sequence[Sequence[float]], field: str = "boxes") -> Array:
    """Validate a box array (..., 5) and return it as floats.

    Raises
    ------
    InputError
        If the last axis is not 5 long, a value is NaN/inf, or a half-extent is not positive.
    """
    array = finite_points(boxes, field, 5)
    if np.any(array[..., 2:4] <= 0.0):
        raise InputError(f"{field}: expected positive half-extents (columns half_x, half_y)")
    return array


def boxes_from_shapes(shapes: Sequence[OrientedBox]) -> Array:
    """Pack ``OrientedBox`` shapes into a (n, 5) box array."""
    rows = [(b.pose.x, b.pose.y, b.half_x, b.half_y, b.pose.theta) for b in shapes]
    return np.array(rows, dtype=float).reshape(-1, 5)


def shapes_from_boxes(boxes: Array) -> list[OrientedBox]:
    """Unpack a (n, 5) box array into ``OrientedBox`` shapes."""
    rows = as_boxes(boxes).reshape(-1, 5)
    return [OrientedBox(float(r[2]), float(r[3]), Pose2(float(r[0]), float(r[1]), float(r[4]))) for r in rows]


def obb_overlap(a: Array, b: Array) -> NDArray[np.bool_]:
    """Whether boxes ``a`` and ``b`` overlap, by the separating-axis theorem.

    Parameters
    ----------
    a, b : ndarray (..., 5)
        Box rows ``(cx, cy, half_x, half_y, angle)``, lengths in workspace
        units, angles in radians; leading dimensions broadcast together.

    Returns
    -------
    ndarray of bool, the broadcast leading shape
        True where the closed boxes intersect (touching counts as overlap).
    """
    a = as_boxes(a, "a")
    b = as_boxes(b, "b")
    return overlap_unchecked(a, b)


def overlap_unchecked(a: Array, b: Array) -> NDArray[np.bool_]:
    """``obb_overlap`` without input validation, for hot loops on arrays already checked."""
    ca, sa = np.cos(a[..., 4]), np.sin(a[..., 4])
    cb, sb = np.cos(b[..., 4]), np.sin(b[..., 4])
    dx = b[..., 0] - a[..., 0]
    dy = b[..., 1] - a[..., 1]
    ahx, ahy = a[..., 2], a[..., 3]
    bhx, bhy = b[..., 2], b[..., 3]
    # relative rotation of b in a's frame: |cos| and |sin| of (angle_b - angle_a)
    abs_c = np.abs(ca * cb + sa * sb)
    abs_s = np.abs(ca * sb - sa * cb)
    overlap = np.abs(dx * ca + dy * sa) <= ahx + bhx * abs_c + bhy * abs_s
    overlap &= np.abs(-dx * sa + dy * ca) <= ahy + bhx * abs_s + bhy * abs_c
    overlap &= np.abs(dx * cb + dy * sb) <= bhx + ahx * abs_c + ahy * abs_s
    overlap &= np.abs(-dx * sb + dy * cb) <= bhy + ahx * abs_s + ahy * abs_c
    return overlap


def point_box_distance(points: Array, boxes: Array) -> Array:
    """Euclidean distance from points to closed boxes (0 inside), broadcasting.

    Parameters
    ----------
    points : ndarray (..., 2)
        Points in workspace units.
    boxes : ndarray (..., 5)
        Box rows; leading dimensions broadcast with those of ``points``.

    Returns
    -------
    ndarray
        Distances in workspace units, the broadcast leading shape.
    """
    p = np.asarray(points, dtype=float)
    if p.ndim == 0 or p.shape[-1] != 2 or not np.all(np.isfinite(p)):
        raise InputError(f"points: expected finite numbers of shape (..., 2), got shape {p.shape}")
    boxes = as_boxes(boxes)
    c, s = np.cos(boxes[..., 4]), np.sin(boxes[..., 4])
    dx = p[..., 0] - boxes[..., 0]
    dy = p[..., 1] - boxes[..., 1]
    outside_x = np.maximum(np.abs(dx * c + dy * s) - boxes[..., 2], 0.0)
    outside_y = np.maximum(np.abs(-dx * s + dy * c) - boxes[..., 3], 0.0)
    return np.hypot(outside_x, outside_y)


def box_corners(boxes: Array) -> Array:
    """The four corners (..., 4, 2) of boxes (..., 5), counter-clockwise, workspace units (inputs not validated)."""
    c, s = np.cos(boxes[..., 4, None]), np.sin(boxes[..., 4, None])
    local_x = boxes[..., 2, None] * np.array([-1.0, 1.0, 1.0, -1.0])
    local_y = boxes[..., 3, None] * np.array([-1.0, -1.0, 1.0, 1.0])
    return np.stack([boxes[..., 0, None] + c * local_x - s * local_y, boxes[..., 1, None] + s * local_x + c * local_y], axis=-1)


def box_distance(a: Array, b: Array) -> Array:
    """Exact Euclidean distance between closed boxes ``a`` and ``b`` (0 where they overlap), broadcasting.

    Parameters
    ----------
    a, b : ndarray (..., 5)
        Box rows; leading dimensions broadcast together.

    Returns
    -------
    ndarray
        Distances in workspace units, the broadcast leading shape.
    """
    a = as_boxes(a, "a")
    b = as_boxes(b, "b")
    a_to_b = point_box_distance(box_corners(a), b[..., None, :]).min(axis=-1)
    b_to_a = point_box_distance(box_corners(b), a[..., None, :]).min(axis=-1)
    return np.where(overlap_unchecked(a, b), 0.0, np.minimum(a_to_b, b_to_a))


def place_boxes(local: Array, origin: Array, heading: Array) -> Array:
    """Map boxes given in a moving frame into the world frame.

    Parameters
    ----------
    local : ndarray (B, 5)
        Box rows in the frame's coordinates.
    origin : ndarray (..., 2)
        World position of the frame's origin.
    heading : ndarray (...)
        World heading of the frame's x axis, radians; broadcasts with ``origin[..., 0]``.

    Returns
    -------
    ndarray (..., B, 5)
        The boxes in world coordinates.
    """
    origin = np.asarray(origin, dtype=float)
    heading = np.asarray(heading, dtype=float)
    lead = np.broadcast_shapes(origin.shape[:-1], heading.shape)
    c = np.cos(heading)[..., None]
    s = np.sin(heading)[..., None]
    out = np.empty((*lead, len(local), 5))
    out[..., 0] = origin[..., 0, None] + c * local[:, 0] - s * local[:, 1]
    out[..., 1] = origin[..., 1, None] + s * local[:, 0] + c * local[:, 1]
    out[..., 2] = local[:, 2]
    out[..., 3] = local[:, 3]
    out[..., 4] = heading[..., None] + local[:, 4]
    return out
