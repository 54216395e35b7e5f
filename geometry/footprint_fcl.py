"""A convex footprint among named obstacles, checked by python-fcl (the general path and the oracle).

One fcl object holds the footprint prism and is moved with ``setTransform``
per query; the obstacles sit in a ``DynamicAABBTreeCollisionManager``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import fcl
import numpy as np
from numpy.typing import NDArray
from scipy.spatial import ConvexHull

from motionlab.geometry.fcl_shapes import collision_request, prism_from_polygon, to_fcl
from motionlab.geometry.shapes import Shape
from motionlab.geometry.errors import InputError
from motionlab.geometry.types import Array


def _transform(pose: Array) -> fcl.Transform:
    c, s = math.cos(float(pose[2])), math.sin(float(pose[2]))
    return fcl.Transform(np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]), [float(pose[0]), float(pose[1]), 0.0])


class FclFootprint:
    """fcl collision, distance and blame queries for one footprint among obstacles.

    Parameters
    ----------
    footprint
        (k, 2) convex polygon in the robot frame, counter-clockwise.
    obstacles, names
        Obstacle shapes and one unique name each.
    """

    def __init__(self, footprint: Array, obstacles: Sequence[Shape], names: Sequence[str]) -> None:
        if len(names) != len(obstacles):
            raise InputError("names: expected one name per obstacle")
        self._robot = fcl.CollisionObject(prism_from_polygon(np.asarray(footprint, dtype=float)), fcl.Transform())
        self._objects = [to_fcl(shape) for shape in obstacles]
        self._names = tuple(names)
        self._manager = fcl.DynamicAABBTreeCollisionManager()
        self._manager.registerObjects(self._objects)
        self._manager.setup()

    def _place(self, pose: Array) -> fcl.CollisionObject:
        self._robot.setTransform(_transform(pose))
        return self._robot

    def collides(self, pose: Array) -> bool:
        """Whether the footprint at ``pose`` (x, y, theta) overlaps any obstacle."""
        if not self._objects:
            return False
        data = fcl.CollisionData(request=collision_request())
        self._manager.collide(self._place(pose), data, fcl.defaultCollisionCallback)
        return bool(data.result.is_collision)

    def colliding_names(self, pose: Array) -> list[str]:
        """Names of every obstacle the footprint at ``pose`` overlaps, in order."""
        robot = self._place(pose)
        return [
            name
            for name, obj in zip(self._names, self._objects)
            if fcl.collide(robot, obj, collision_request(), fcl.CollisionResult())
        ]

    def names_within(self, pose: Array, clearance: float) -> list[str]:
        """Names of every obstacle at most ``clearance`` (workspace units) from the footprint at ``pose``, in order; overlap counts."""
        robot = self._place(pose)
        return [
            name
            for name, obj in zip(self._names, self._objects)
            if fcl.distance(robot, obj, fcl.DistanceRequest(), fcl.DistanceResult()) <= clearance
        ]

    def collision_matrix(self, poses: Array) -> NDArray[np.bool_]:
        """(N, M) whether the footprint at each pose overlaps each obstacle (one fcl call per pair)."""
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        out = np.zeros((len(poses), len(self._objects)), dtype=bool)
        for n, pose in enumerate(poses):
            robot = self._place(pose)
            for m, obj in enumerate(self._objects):
                out[n, m] = fcl.collide(robot, obj, collision_request(), fcl.CollisionResult())
        return out

    def distance(self, pose: Array) -> float:
        """Clearance of the footprint at ``pose`` to the nearest obstacle; fcl reports -1 on overlap, inf if none."""
        if not self._objects:
            return math.inf
        data = fcl.DistanceData(request=fcl.DistanceRequest())
        self._manager.distance(self._place(pose), data, fcl.defaultDistanceCallback)
        return float(data.result.min_distance)

    def hull_distance(self, points: Array) -> float:
        """Clearance of the convex hull of world points (k, 2) to the nearest obstacle (-1 on overlap)."""
        if not self._objects:
            return math.inf
        hull = np.asarray(points, dtype=float)
        hull = hull[ConvexHull(hull).vertices]  # counter-clockwise in 2-D
        query = fcl.CollisionObject(prism_from_polygon(hull), fcl.Transform())
        data = fcl.DistanceData(request=fcl.DistanceRequest())
        self._manager.distance(query, data, fcl.defaultDistanceCallback)
        return float(data.result.min_distance)
