"""Vehicle footprints (simple polygons of at most 10 vertices) and fleets of them at poses.

A vehicle's polygon is given in its own frame around its *reference point*
(the origin), heading along +x. Two radii about the reference point bound
it: every vehicle point lies within the circumradius ``R`` (the bounding
circle), and the disk of the inradius ``r`` lies inside the vehicle. The
broadphase uses ``R`` to choose its neighbourhood and ``r`` for its
occupancy and packing bounds. Lengths are in metres, angles in radians.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.disk_kernels import point_segment_distance
from motionlab.geometry.polygons import points_in_padded_polygons, validate_simple_polygon
from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import finite_array, positive_float

MAX_VEHICLE_VERTICES = 10
"""Largest vertex count of a vehicle polygon."""


@dataclass(frozen=True, eq=False)
class VehicleShape:
    """A vehicle footprint: a simple polygon (convex or not) around its reference point.

    Parameters
    ----------
    local_vertices
        (k, 2) vertices in the vehicle frame, 3 <= k <= 10, either orientation
        (stored counter-clockwise). The origin (reference point) must lie
        strictly inside.
    name
        Label used in error messages and pictures.

    Attributes
    ----------
    circumradius
        R: the largest vertex distance from the reference point (m).
    inradius
        r: the distance from the reference point to the nearest edge (m), so
        the disk of radius r about it lies inside the vehicle.
    """

    local_vertices: NDArray[np.float64]
    name: str = "vehicle"
    circumradius: float = field(init=False)
    inradius: float = field(init=False)

    def __post_init__(self) -> None:
        vertices = validate_simple_polygon(self.local_vertices, f"{self.name}.vertices")
        if len(vertices) > MAX_VEHICLE_VERTICES:
            raise InputError(
                f"{self.name}.vertices: expected at most {MAX_VEHICLE_VERTICES} vertices, got {len(vertices)}"
            )
        origin = np.zeros(2)
        inradius = float(point_segment_distance(origin, vertices, np.roll(vertices, -1, axis=0)).min())
        if not points_in_padded_polygons(origin, vertices, np.asarray(len(vertices))) or inradius == 0.0:
            raise InputError(
                f"{self.name}.vertices: the reference point (0, 0) must lie strictly inside the polygon"
            )
        vertices.setflags(write=False)
        object.__setattr__(self, "local_vertices", vertices)
        object.__setattr__(self, "circumradius", float(np.hypot(vertices[:, 0], vertices[:, 1]).max()))
        object.__setattr__(self, "inradius", inradius)

    @classmethod
    def rectangle(cls, length: float, width: float, name: str = "car") -> VehicleShape:
        """A ``length`` x ``width`` rectangle (m) centred on its reference point, long side along +x."""
        half_x = 0.5 * positive_float(length, f"{name}.length")
        half_y = 0.5 * positive_float(width, f"{name}.width")
        return cls(np.array([[-half_x, -half_y], [half_x, -half_y], [half_x, half_y], [-half_x, half_y]]), name)


@dataclass(frozen=True, eq=False)
class Fleet:
    """N vehicles, each one of a few ``shapes``; vehicle n has shape ``shapes[kinds[n]]``.

    Attributes
    ----------
    local_vertices
        (N, K, 2) padded vehicle-frame polygons, K = the largest vertex count;
        padding rows repeat the last vertex.
    counts
        (N,) vertex counts.
    radii
        (N,) circumradius R of each vehicle (m).
    circumradius, inradius
        Largest R and smallest r over the fleet (m).
    """

    shapes: tuple[VehicleShape, ...]
    kinds: NDArray[np.int64]
    local_vertices: NDArray[np.float64] = field(init=False)
    counts: NDArray[np.int64] = field(init=False)
    radii: NDArray[np.float64] = field(init=False)
    circumradius: float = field(init=False)
    inradius: float = field(init=False)

    def __post_init__(self) -> None:
        shapes = tuple(self.shapes)
        if not shapes or not all(isinstance(shape, VehicleShape) for shape in shapes):
            raise InputError("fleet.shapes: expected a non-empty sequence of VehicleShape")
        kinds = np.asarray(self.kinds)
        if kinds.ndim != 1 or not np.issubdtype(kinds.dtype, np.integer) or (
            len(kinds) and (kinds.min() < 0 or kinds.max() >= len(shapes))
        ):
            raise InputError(
                f"fleet.kinds: expected a 1-D array of integers in [0, {len(shapes)}), got {self.kinds!r}"
            )
        k = max(len(shape.local_vertices) for shape in shapes)
        table = np.array(
            [np.pad(s.local_vertices, ((0, k - len(s.local_vertices)), (0, 0)), mode="edge") for s in shapes]
        )
        for name, value in (
            ("shapes", shapes),
            ("kinds", kinds.astype(np.int64)),
            ("local_vertices", table[kinds]),
            ("counts", np.array([len(s.local_vertices) for s in shapes], dtype=np.int64)[kinds]),
            ("radii", np.array([s.circumradius for s in shapes])[kinds]),
            ("circumradius", max(s.circumradius for s in shapes)),
            ("inradius", min(s.inradius for s in shapes)),
        ):
            object.__setattr__(self, name, value)

    @classmethod
    def of(cls, shapes: Sequence[VehicleShape], kinds: Any) -> Fleet:
        """A fleet from a sequence of shapes and per-vehicle kind indices."""
        return cls(tuple(shapes), np.asarray(kinds))

    def __len__(self) -> int:
        return len(self.kinds)

    def check_poses(self, poses: Any) -> NDArray[np.float64]:
        """``poses`` as a finite (N, 3) array of (x, y, theta) rows, or InputError."""
        return finite_array(poses, "poses", (len(self), 3))

    def polygons(self, poses: Any) -> NDArray[np.float64]:
        """World-frame vehicle polygons (N, K, 2) at ``poses`` (N, 3) of (x [m], y [m], theta [rad])."""
        pose_array = self.check_poses(poses)
        cos, sin = np.cos(pose_array[:, 2:3]), np.sin(pose_array[:, 2:3])
        x, y = self.local_vertices[..., 0], self.local_vertices[..., 1]
        return np.stack([cos * x - sin * y + pose_array[:, 0:1], sin * x + cos * y + pose_array[:, 1:2]], axis=-1)
