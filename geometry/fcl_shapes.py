"""Planar shapes as python-fcl collision objects: thin extrusions along z.

fcl is 3-D, so every polygonal shape becomes a prism of height ``THICKNESS``
centred on z = 0. A disk becomes a sphere centred on z = 0 rather than a
cylinder: fcl answers cylinder distances by GJK, which was measured off by up
to 0.01 against the closed form here, while sphere queries are exact. Every
such solid is convex and symmetric about z = 0, so two of them overlap exactly
when their z = 0 sections (the planar shapes) do, and their distance is the
planar distance: a closest pair and its mirror image average to a closest
pair in the plane.
"""

from __future__ import annotations

import math

import fcl
import numpy as np
from numpy.typing import NDArray

from motionlab.geometry.shapes import ConvexPolygon, Disk, OrientedBox, Rectangle, Shape

THICKNESS = 1.0
"""Height of every extruded polygon prism (same units as the plane)."""


def collision_request(**options: object) -> fcl.CollisionRequest:
    """An fcl ``CollisionRequest`` (``options`` as python-fcl takes them) that uses fcl's own GJK solver.

    fcl's default solver, libccd's GJK, reports some separated convex prisms
    as colliding: a footprint 1.4 cm from a pentagonal counter in the
    diff-drive room (pose (3.6192, 1.9498, 2.0787)), and 9 of 20,000 random
    poses near it, all confirmed free by shapely (fcl issue #366 describes
    ``__ccdGJK`` conflating its iteration limit with an intersection).
    ``GST_INDEP`` agreed with shapely on all of them, as fcl's distance
    query, which does not use libccd, already did.
    """
    return fcl.CollisionRequest(gjk_solver_type=fcl.GJKSolverType.GST_INDEP, **options)


def _rotation_z(theta: float) -> NDArray[np.float64]:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def prism_from_polygon(vertices: NDArray[np.float64]) -> fcl.Convex:
    """An fcl ``Convex`` prism over a counter-clockwise convex polygon (k, 2)."""
    k = len(vertices)
    half = 0.5 * THICKNESS
    points = np.vstack(
        [np.column_stack([vertices, np.full(k, -half)]), np.column_stack([vertices, np.full(k, half)])]
    )
    faces: list[int] = [k, *range(k - 1, -1, -1)]  # bottom, facing -z
    faces += [k, *range(k, 2 * k)]  # top, facing +z
    for i in range(k):
        j = (i + 1) % k
        faces += [4, i, j, k + j, k + i]
    return fcl.Convex(points, k + 2, np.array(faces, dtype=np.int64))


def fcl_geometry(shape: Shape) -> tuple[fcl.CollisionGeometry, fcl.Transform]:
    """The fcl geometry of ``shape`` and the transform that places it in the world."""
    if isinstance(shape, Disk):
        return fcl.Sphere(shape.radius), fcl.Transform(np.eye(3), [shape.pose.x, shape.pose.y, 0.0])
    if isinstance(shape, (Rectangle, OrientedBox)):
        pose = shape.pose
        box = fcl.Box(2.0 * shape.half_x, 2.0 * shape.half_y, THICKNESS)
        return box, fcl.Transform(_rotation_z(pose.theta), [pose.x, pose.y, 0.0])
    if isinstance(shape, ConvexPolygon):
        pose = shape.pose
        return prism_from_polygon(shape.local_vertices), fcl.Transform(_rotation_z(pose.theta), [pose.x, pose.y, 0.0])
    raise TypeError(f"unsupported shape type {type(shape).__name__}")


def to_fcl(shape: Shape) -> fcl.CollisionObject:
    """A python-fcl ``CollisionObject`` for ``shape``, extruded along z."""
    geometry, transform = fcl_geometry(shape)
    return fcl.CollisionObject(geometry, transform)


def fcl_distance(a: Shape, b: Shape) -> float:
    """Planar distance between two shapes by fcl; 0 or negative when they overlap."""
    result = fcl.DistanceResult()
    return float(fcl.distance(to_fcl(a), to_fcl(b), fcl.DistanceRequest(), result))


def fcl_collide(a: Shape, b: Shape) -> bool:
    """Whether two shapes overlap, by fcl."""
    result = fcl.CollisionResult()
    return bool(fcl.collide(to_fcl(a), to_fcl(b), collision_request(), result))
