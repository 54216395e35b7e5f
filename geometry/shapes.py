"""Planar shapes with a pose.

Every shape is immutable and lives in the plane; lengths are in metres (or any
consistent unit) and angles in radians, counter-clockwise from the world x axis.
``Rectangle`` is axis-aligned, ``OrientedBox`` is rotated by its pose angle, and
``ConvexPolygon`` holds its vertices in its own frame, counter-clockwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Union

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.errors import InputError

from motionlab.geometry.validation import above_floor, finite_array, finite_float, positive_float, require_type


@dataclass(frozen=True)
class Pose2:
    """A planar pose: position (x, y) and heading ``theta`` in radians."""

    x: float = 0.0
    y: float = 0.0
    theta: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "x", finite_float(self.x, "pose.x"))
        object.__setattr__(self, "y", finite_float(self.y, "pose.y"))
        object.__setattr__(self, "theta", finite_float(self.theta, "pose.theta"))

    @property
    def position(self) -> NDArray[np.float64]:
        """Position as a (2,) array."""
        return np.array([self.x, self.y])

    def rotation(self) -> NDArray[np.float64]:
        """The 2x2 rotation matrix of ``theta``."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        return np.array([[c, -s], [s, c]])

    def apply(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """Map (k, 2) points from this pose's frame into the world frame."""
        return np.asarray(points) @ self.rotation().T + self.position


@dataclass(frozen=True)
class Disk:
    """A disk of ``radius`` centred on its pose's position."""

    radius: float
    pose: Pose2 = field(default_factory=Pose2)

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", positive_float(self.radius, "disk.radius"))
        require_type(self.pose, Pose2, "disk.pose", "a Pose2")

    @property
    def center(self) -> NDArray[np.float64]:
        """Centre as a (2,) array."""
        return self.pose.position


def _box_corners(half_x: float, half_y: float) -> NDArray[np.float64]:
    return np.array([[-half_x, -half_y], [half_x, -half_y], [half_x, half_y], [-half_x, half_y]])


@dataclass(frozen=True)
class OrientedBox:
    """A box with half-extents (``half_x``, ``half_y``) centred on its pose, rotated by its angle."""

    half_x: float
    half_y: float
    pose: Pose2 = field(default_factory=Pose2)

    def __post_init__(self) -> None:
        object.__setattr__(self, "half_x", positive_float(self.half_x, "box.half_x"))
        object.__setattr__(self, "half_y", positive_float(self.half_y, "box.half_y"))
        require_type(self.pose, Pose2, "box.pose", "a Pose2")

    def vertices(self) -> NDArray[np.float64]:
        """World-frame corners, (4, 2), counter-clockwise."""
        return self.pose.apply(_box_corners(self.half_x, self.half_y))


@dataclass(frozen=True)
class Rectangle:
    """An axis-aligned rectangle [xmin, xmax] x [ymin, ymax]."""

    xmin: float
    ymin: float
    xmax: float
    ymax: float

    def __post_init__(self) -> None:
        for name in ("xmin", "ymin", "xmax", "ymax"):
            object.__setattr__(self, name, finite_float(getattr(self, name), f"rect.{name}"))
        if not (self.xmin < self.xmax and self.ymin < self.ymax):
            raise InputError(
                f"rect: expected xmin < xmax and ymin < ymax, got "
                f"[{self.xmin}, {self.ymin}, {self.xmax}, {self.ymax}]"
            )

    @property
    def pose(self) -> Pose2:
        """The pose of the centre (heading always 0)."""
        return Pose2(0.5 * (self.xmin + self.xmax), 0.5 * (self.ymin + self.ymax), 0.0)

    @property
    def half_x(self) -> float:
        return 0.5 * (self.xmax - self.xmin)

    @property
    def half_y(self) -> float:
        return 0.5 * (self.ymax - self.ymin)

    def vertices(self) -> NDArray[np.float64]:
        """World-frame corners, (4, 2), counter-clockwise."""
        return np.array(
            [[self.xmin, self.ymin], [self.xmax, self.ymin], [self.xmax, self.ymax], [self.xmin, self.ymax]]
        )

    def contains(self, points: NDArray[np.float64], margin: float = 0.0) -> NDArray[np.bool_]:
        """Whether (k, 2) points lie inside the rectangle shrunk by ``margin`` (closed set)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        return (
            (p[:, 0] >= self.xmin + margin)
            & (p[:, 0] <= self.xmax - margin)
            & (p[:, 1] >= self.ymin + margin)
            & (p[:, 1] <= self.ymax - margin)
        )


def squared_size(vertices: NDArray[np.float64]) -> float:
    """Squared diagonal of the bounding box of (k, 2) ``vertices``: the scale that area and turn tolerances multiply.

    Tolerances relative to it hold at any size, from a 1e-6 footprint to a 1e6 room.
    """
    extent = np.ptp(vertices, axis=0)
    return float(extent @ extent)


def bounding_diagonal(vertices: NDArray[np.float64]) -> float:
    """Diagonal of the bounding box of (k, 2) ``vertices`` (workspace units), without the overflow or underflow of
    its square (``math.hypot``: a polygon of 1e-200 has a diagonal, though its ``squared_size`` is 0)."""
    return math.hypot(*(float(e) for e in np.ptp(vertices, axis=0)))


def meaningful_polygon(vertices: NDArray[np.float64], field: str, extent: float | None = None, of: str = "") -> float:
    """The bounding-box diagonal of (k, 2) ``vertices`` (workspace units), refused below ``smallest_size(extent)``.

    ``field``, ``extent`` and ``of`` are ``meaningful_length``'s: the polygon's name in messages, the size of the
    world it lives in (None: the absolute floor ``MIN_SIZE``) and what that size measures. The diagonal itself may
    exceed ``MAX_COORDINATE`` (a triangle with legs of 1e6), so only the floor applies.

    Raises
    ------
    InputError
        Naming ``field``, if all vertices are one point or the diagonal is below the smallest meaningful length.
    """
    diagonal = bounding_diagonal(vertices)
    if diagonal == 0.0:
        raise InputError(f"{field}: expected a polygon, got all its vertices at one point")
    return above_floor(diagonal, field, extent, of, "a bounding-box diagonal")


def _cross(o: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    return (a[..., 0] - o[..., 0]) * (b[..., 1] - o[..., 1]) - (a[..., 1] - o[..., 1]) * (b[..., 0] - o[..., 0])


@dataclass(frozen=True, eq=False)
class ConvexPolygon:
    """A convex polygon with ``local_vertices`` (k, 2) in its own frame, placed at ``pose``.

    Vertices may be given clockwise or counter-clockwise; they are stored
    counter-clockwise. Collinear or repeated vertices, zero area and
    non-convex input are rejected, with tolerances relative to the polygon's
    size (``squared_size``).
    """

    local_vertices: NDArray[np.float64]
    pose: Pose2 = field(default_factory=Pose2)

    def __post_init__(self) -> None:
        require_type(self.pose, Pose2, "polygon.pose", "a Pose2")
        v = finite_array(self.local_vertices, "polygon", (None, 2))
        if len(v) < 3:
            raise InputError(f"polygon: expected at least 3 vertices, got {len(v)}")
        size2 = squared_size(v)
        signed_area = 0.5 * float(np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1]))
        if abs(signed_area) <= 1e-12 * size2:
            raise InputError("polygon: vertices enclose zero area")
        if signed_area < 0:
            v = v[::-1].copy()
        turns = _cross(v, np.roll(v, -1, axis=0), np.roll(v, -2, axis=0))
        if np.any(turns <= 1e-15 * size2):
            raise InputError(
                "polygon: expected a strictly convex polygon (no reflex or collinear vertices)"
            )
        v.setflags(write=False)
        object.__setattr__(self, "local_vertices", v)

    def vertices(self) -> NDArray[np.float64]:
        """World-frame vertices, (k, 2), counter-clockwise."""
        return self.pose.apply(self.local_vertices)


Shape = Union[Disk, Rectangle, OrientedBox, ConvexPolygon]
"""Any planar shape."""


def require_shape(value: object, field: str) -> Shape:
    """``value`` if it is a ``Shape`` (a Disk, Rectangle, OrientedBox or ConvexPolygon), else raise naming ``field``."""
    if not isinstance(value, (Disk, Rectangle, OrientedBox, ConvexPolygon)):
        raise InputError(f"{field}: expected a Disk, Rectangle, OrientedBox or ConvexPolygon, got {type(value).__name__}")
    return value


def polygon_vertices(shape: Shape) -> NDArray[np.float64]:
    """World-frame vertices of a polygonal shape (rectangle, box or convex polygon)."""
    if isinstance(shape, Disk):
        raise TypeError("a disk has no vertices")
    return shape.vertices()
